// The one table of editing methods (engine/edit/editing_methods.h) and the equivalence of the
// front ends: every method and option combination the table declares, run through `lap -batch`
// (in-process) and through a session replayed by the Editor, gives bitwise-equal positions; the
// same for the membrane, each parameterization and each field. The combinations come from the
// table itself, so a new method is covered without touching this file.

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "app/lap/lap_options.h"
#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/editor.h"
#include "engine/edit/operations.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

// A value of every option a method may read: the method's default (unset) and one other.
struct Choice {
    std::string option;
    std::optional<double> value;  // nullopt: leave the setting at its default
};

// The lap flags and session settings of one option value. Per option, not per method: a new
// method with the existing options needs nothing here.
void apply_option(const Choice& c, std::vector<std::string>& args, json& settings) {
    if (!c.value)
        return;
    const double v = *c.value;
    if (c.option == "weights") {
        args.push_back(v == 0 ? "-umbrella" : "-cotangent");
        settings["weights"] = v == 0 ? "uniform" : "cotangent";
    } else if (c.option == "polygons") {
        args.insert(args.end(), {"-polygons", v == 0 ? "polygon" : "fan"});
        settings["polygons"] = v == 0 ? "polygon" : "fan";
    } else if (c.option == "handle_as_boundary") {
        if (v != 0)
            args.push_back("-roi_handle_boundary");
        settings["handle_as_boundary"] = v != 0;
    } else if (c.option == "iterations") {
        args.insert(args.end(), {"-iterations", std::to_string(int(v))});
        settings["iterations"] = int(v);
    } else {
        std::ostringstream text;
        text.precision(17);
        text << v;
        args.insert(args.end(), {"-" + c.option, text.str()});
        settings[c.option] = v;
    }
}

// Alternative values per option kind: flags and choices 0/1, numbers one value inside the range.
std::vector<Choice> alternatives(const MethodOption& o) {
    std::vector<Choice> out = {{o.name, std::nullopt}};
    if (std::isnan(o.min)) {
        out.push_back({o.name, 0.0});
        out.push_back({o.name, 1.0});
    } else {
        const double other = o.default_value == o.min || (o.above_min && o.default_value < 1)
                                 ? std::min(o.max, o.default_value + 3.0)
                                 : std::max(o.min + (o.above_min ? 0.5 : 0.0), o.default_value / 4);
        out.push_back({o.name, other == o.default_value ? o.max : other});
    }
    return out;
}

// Every combination of the alternatives of `options`.
std::vector<std::vector<Choice>> combinations(const std::vector<MethodOption>& options) {
    std::vector<std::vector<Choice>> out = {{}};
    for (const MethodOption& o : options) {
        std::vector<std::vector<Choice>> next;
        for (const auto& partial : out) {
            for (const Choice& c : alternatives(o)) {
                auto extended = partial;
                extended.push_back(c);
                next.push_back(extended);
            }
        }
        out = std::move(next);
    }
    return out;
}

struct Fixture {
    std::string dir = test::temp_dir();
    Mesh mesh = grid(13, 13);
    std::string mesh_path = dir + "/grid.off";
    int center = 0;
    double radius = 0.3;
    Fixture() {
        // A curved sheet, so curvatures and the methods' differences show.
        MatrixXd V = mesh.positions();
        for (int v = 0; v < V.rows(); ++v) {
            const double x = V(v, 0) - 0.5, y = V(v, 1) - 0.5;
            V(v, 2) = 0.3 * x * x - 0.2 * y * y + 0.05 * x * y;
        }
        mesh.set_positions(V);
        write_mesh(mesh, mesh_path);
        mesh = read_mesh(mesh_path);  // what both front ends read
        double best = 1e300;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const double d =
                (mesh.positions().row(v).head<2>() - Eigen::RowVector2d(0.5, 0.5)).norm();
            if (d < best) {
                best = d;
                center = v;
            }
        }
    }
    // Two anchors inside the disk: the centre lifted, a neighbour pulled sideways.
    std::vector<std::pair<int, Vector3d>> anchors() const {
        const int neighbour = mesh.topology().neighbors(center)[0];
        return {{center, mesh.positions().row(center).transpose() + Vector3d(0, 0, 0.2)},
                {neighbour, mesh.positions().row(neighbour).transpose() + Vector3d(0.03, 0, 0)}};
    }
};

std::string number(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

json session_json(const Fixture& f, const json& settings, const std::vector<json>& commands) {
    return {{"format", kSessionFormat},
            {"version", kSessionVersion},
            {"mesh",
             {{"path", f.mesh_path},
              {"vertices", f.mesh.num_vertices()},
              {"faces", f.mesh.num_faces()}}},
            {"settings", settings},
            {"commands", commands}};
}

// Replays a session through the Editor, as `lapedit replay` does (load, validate, execute,
// wait).
std::unique_ptr<Editor> replay(const Fixture& f, const json& j) {
    const Session s = session_from_json(j);
    validate_session_commands(s, f.mesh);
    auto editor = std::make_unique<Editor>(f.mesh, s.settings);
    for (const CommandJson& c : s.commands) {
        editor->execute(c);
        editor->finish();  // replay waits for each command's work
    }
    return editor;
}

MatrixXd read_matrix(const std::string& path, int rows) {
    std::ifstream in(path);
    std::vector<std::vector<double>> data;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::vector<double> row;
        double x;
        while (s >> x)
            row.push_back(x);
        if (!row.empty())
            data.push_back(row);
    }
    EXPECT_EQ(static_cast<int>(data.size()), rows) << path;
    MatrixXd M(data.size(), data.empty() ? 0 : data[0].size());
    for (size_t i = 0; i < data.size(); ++i) {
        for (size_t k = 0; k < data[i].size(); ++k)
            M(i, k) = data[i][k];
    }
    return M;
}

std::string describe(const std::vector<std::string>& args) {
    std::string s = "lap";
    for (const auto& a : args)
        s += " " + a;
    return s;
}

}  // namespace

TEST(MethodRegistry, every_method_has_one_entry_and_every_family_resolves) {
    std::set<EditingMethod> seen;
    for (const auto& [method, name] : editing_method_names()) {
        const EditingMethodDef& def = editing_method(method);
        EXPECT_EQ(def.method, method) << name;
        EXPECT_NE(def.prepare, nullptr) << name;
        seen.insert(method);
    }
    EXPECT_EQ(seen.size(), editing_methods().size());
    for (const MethodFamily& f : method_families()) {
        DeformSettings s;
        s.method = f.family;
        for (const bool roi : {false, true}) {
            const EditingMethod m = resolve_editing_method(s, roi);
            EXPECT_EQ(editing_method(m).family, f.family) << f.name;
        }
    }
    // An option shared by several methods has one range (one check for sessions and `lap`).
    std::map<std::string, std::pair<double, double>> ranges;
    for (const EditingMethodDef& def : editing_methods()) {
        for (const MethodOption& o : def.options) {
            if (std::isnan(o.min))
                continue;
            const auto [it, inserted] = ranges.emplace(o.name, std::pair{o.min, o.max});
            EXPECT_EQ(it->second, std::pair(o.min, o.max)) << o.name;
        }
    }
    // A family outside the table is a named error, never another method.
    DeformSettings bad;
    bad.method = static_cast<DeformationMethod>(42);
    EXPECT_THROW(resolve_editing_method(bad, false), InvalidInputException);
    EXPECT_THROW(editing_method(static_cast<EditingMethod>(42)), InvalidInputException);
}

// The basis blocks: canonical, so equal structures compare equal; all single handles is no list
// (the key `lap` makes); ARAP has no basis; only they differ, the factorization is shared.
TEST(MethodRegistry, the_keys_basis_blocks_are_canonical) {
    DeformSettings l;
    EXPECT_TRUE(make_structure_key(l, {1, 2, 3}, {}, {7, 3, 9}).anchor_blocks.empty());
    const StructureKey a = make_structure_key(l, {1, 2, 3, 4}, {}, {-5, 8, 8, 2});
    EXPECT_EQ(a.anchor_blocks, std::vector<int>({-1, 0, 0, 1}));
    const StructureKey b = make_structure_key(l, {1, 2, 3, 4}, {}, {-1, 0, 0, 1});
    EXPECT_EQ(a, b);
    EXPECT_EQ(StructureKeyHash()(a), StructureKeyHash()(b));
    const StructureKey singles = make_structure_key(l, {1, 2, 3, 4}, {});
    EXPECT_FALSE(singles == a);
    EXPECT_TRUE(same_factorization(singles, a));
    EXPECT_FALSE(same_factorization(make_structure_key(l, {1, 2, 3, 5}, {}), a));
    DeformSettings arap;
    arap.method = DeformationMethod::Arap;
    EXPECT_TRUE(make_structure_key(arap, {1, 2}, {}, {-1, 0}).anchor_blocks.empty());
    EXPECT_THROW(make_structure_key(l, {1, 2}, {}, {0}), InvalidInputException);
}

TEST(MethodRegistry, the_key_holds_only_what_the_precompute_reads) {
    DeformSettings s;
    s.method = DeformationMethod::Arap;
    const StructureKey a = make_structure_key(s, {1, 2}, {});
    s.iterations = 50;
    s.tolerance = 0;
    s.anchor_weight = 99;  // ARAP has no anchor rows
    s.hard = true;
    const StructureKey b = make_structure_key(s, {1, 2}, {});
    EXPECT_EQ(a, b);
    EXPECT_EQ(StructureKeyHash()(a), StructureKeyHash()(b));
    s.weights = Weights::Uniform;
    EXPECT_FALSE(make_structure_key(s, {1, 2}, {}) == a);
    // ROI order and repeats do not matter; anchor order does (targets are in anchor order).
    DeformSettings l;
    EXPECT_EQ(make_structure_key(l, {1}, {5, 3, 3}).roi, std::vector<int>({3, 5}));
    EXPECT_FALSE(make_structure_key(l, {1, 2}, {}) == make_structure_key(l, {2, 1}, {}));
    // The least-squares and ROI methods read the anchor weight, with their own defaults.
    EXPECT_EQ(make_structure_key(l, {1}, {}).anchor_weight, 1.0);
    EXPECT_EQ(make_structure_key(l, {1}, {1, 2}).anchor_weight, 1000.0);
    l.anchor_weight = 7;
    EXPECT_EQ(make_structure_key(l, {1}, {1, 2}).anchor_weight, 7.0);
    // Least squares and hard editing have no region: their keys carry none.
    l.hard = true;
    EXPECT_TRUE(make_structure_key(l, {1}, {}).roi.empty());
}

TEST(MethodRegistry, lap_and_a_replayed_session_give_the_same_bits_for_every_method) {
    const Fixture f;
    const std::vector<int> disk = vertices_within(f.mesh, f.center, f.radius);
    std::set<EditingMethod> covered;
    int runs = 0;
    for (const MethodFamily& family : method_families()) {
        for (const bool hard : {false, true}) {
            for (const bool roi : {false, true}) {
                DeformSettings base;
                base.method = family.family;
                base.hard = hard;
                const EditingMethod method = resolve_editing_method(base, roi);
                const EditingMethodDef& def = editing_method(method);
                // `hard` selects a method of its own or changes nothing: run it once.
                DeformSettings soft;
                soft.method = family.family;
                if (hard && resolve_editing_method(soft, roi) == method)
                    continue;
                for (const std::vector<Choice>& choices : combinations(def.options)) {
                    std::vector<std::string> args = {"-batch",       f.mesh_path,
                                                     "-output_mesh", f.dir + "/out.off",
                                                     "-method",      family.name};
                    json settings = {{"method", family.name}, {"hard", hard}, {"live", false}};
                    if (hard)
                        args.push_back("-hard");
                    for (const Choice& c : choices)
                        apply_option(c, args, settings);
                    std::vector<json> commands;
                    if (roi) {
                        args.insert(args.end(),
                                    {"-roi", std::to_string(f.center), number(f.radius)});
                        commands.push_back({{"type", "roi_set"}, {"vertices", disk}});
                    }
                    for (const auto& [v, p] : f.anchors()) {
                        args.insert(args.end(), {"-anchor", std::to_string(v), number(p.x()),
                                                 number(p.y()), number(p.z())});
                        commands.push_back({{"type", "add_anchor"},
                                            {"vertex", v},
                                            {"kind", "handle"},
                                            {"position", {p.x(), p.y(), p.z()}}});
                    }
                    commands.push_back({{"type", "update"}});

                    const test::LapRun run = test::lap_cli(args);
                    ASSERT_EQ(run.code, 0) << describe(args) << "\n" << run.err;
                    const MatrixXd from_lap = read_mesh(f.dir + "/out.off").positions();
                    const auto editor = replay(f, session_json(f, settings, commands));
                    ASSERT_EQ(editor->take_error(), "") << describe(args);
                    ASSERT_TRUE(editor->document().positions) << describe(args);
                    EXPECT_EQ(structure_key(editor->document()).method, method);
                    const MatrixXd& from_session = *editor->document().positions;
                    EXPECT_TRUE(from_lap == from_session)
                        << describe(args) << ": max difference "
                        << (from_lap - from_session).cwiseAbs().maxCoeff();
                    // And the deformation did something (a test that cannot fail is a defect).
                    EXPECT_GT((from_lap - f.mesh.positions()).norm(), 1e-3) << describe(args);
                    covered.insert(method);
                    ++runs;
                }
            }
        }
    }
    EXPECT_EQ(covered.size(), editing_methods().size()) << "a method no setting reaches";
    EXPECT_GT(runs, 10);
}

TEST(MethodRegistry, lap_and_a_session_give_the_same_membranes) {
    const Fixture f;
    const auto anchors = f.anchors();
    struct Case {
        std::vector<std::string> args;
        json command;
        bool with_anchors;
    };
    const std::vector<Case> cases = {
        {{"-seed", "3"}, {{"type", "membrane"}, {"seed", 3}}, false},
        {{"-roi", std::to_string(f.center), number(f.radius)},
         {{"type", "membrane"}, {"center", f.center}, {"radius", f.radius}},
         false},
        {{}, {{"type", "membrane"}}, true},
    };
    for (const bool umbrella : {false, true}) {
        for (const Case& c : cases) {
            std::vector<std::string> args = {"-batch", f.mesh_path, "-membrane", "-output_mesh",
                                             f.dir + "/m.off"};
            args.insert(args.end(), c.args.begin(), c.args.end());
            json settings = {{"live", false}, {"weights", umbrella ? "uniform" : "cotangent"}};
            if (umbrella)
                args.push_back("-umbrella");
            std::vector<json> commands;
            if (c.with_anchors) {
                for (const auto& [v, p] : anchors) {
                    args.insert(args.end(), {"-anchor", std::to_string(v), number(p.x()),
                                             number(p.y()), number(p.z())});
                    commands.push_back({{"type", "add_anchor"},
                                        {"vertex", v},
                                        {"kind", "fixed"},
                                        {"position", {p.x(), p.y(), p.z()}}});
                }
            }
            commands.push_back(c.command);
            const test::LapRun run = test::lap_cli(args);
            ASSERT_EQ(run.code, 0) << describe(args) << "\n" << run.err;
            const auto editor = replay(f, session_json(f, settings, commands));
            ASSERT_EQ(editor->take_error(), "");
            ASSERT_TRUE(editor->document().positions);
            EXPECT_TRUE(read_mesh(f.dir + "/m.off").positions() == *editor->document().positions)
                << describe(args);
        }
    }
}

TEST(MethodRegistry, lap_and_a_session_give_the_same_parameterizations_and_distortion) {
    const Fixture f;
    const std::string sphere_path = f.dir + "/sphere.off";
    write_mesh(icosphere(2), sphere_path);
    for (const std::string& path : {f.mesh_path, sphere_path}) {
        Fixture g = f;
        g.mesh_path = path;
        g.mesh = read_mesh(path);
        for (const auto& [method, name] : parameterization_method_names()) {
            if (std::string(name) != to_string(method))
                continue;  // an old spelling: the same method
            for (const bool umbrella : {false, true}) {
                for (const auto& [shape, shape_name] : boundary_shape_names()) {
                    const bool harmonic = method == ParameterizationMethod::Harmonic;
                    if (!harmonic && shape != BoundaryShape::Square)
                        continue;
                    std::vector<std::string> args = {
                        "-batch",        path, "-parameterize", g.dir + "/uv.txt",
                        "-param_method", name, "-distortion",   g.dir + "/d.txt"};
                    if (harmonic)  // the other methods do not read it: lap refuses it there
                        args.insert(args.end(), {"-param_boundary", shape_name});
                    if (umbrella)
                        args.push_back("-umbrella");
                    json p = {{"type", "parameterize"}, {"method", name}, {"vertex", 0}};
                    if (harmonic)
                        p["boundary"] = shape_name;
                    const std::vector<json> commands = {
                        p, {{"type", "show_field"}, {"field", "distortion"}}};
                    const json settings = {{"weights", umbrella ? "uniform" : "cotangent"}};
                    const test::LapRun run = test::lap_cli(args);
                    ASSERT_EQ(run.code, 0) << describe(args) << "\n" << run.err;
                    const auto editor = replay(g, session_json(g, settings, commands));
                    ASSERT_EQ(editor->take_error(), "") << describe(args);
                    ASSERT_TRUE(editor->document().uv);
                    EXPECT_TRUE(read_uv(g.dir + "/uv.txt", g.mesh.num_vertices()) ==
                                *editor->document().uv)
                        << describe(args);
                    ASSERT_TRUE(editor->document().field_values);
                    const VectorXd d = read_matrix(g.dir + "/d.txt", g.mesh.num_vertices());
                    EXPECT_TRUE(d == *editor->document().field_values) << describe(args);
                }
            }
        }
    }
}

TEST(MethodRegistry, lap_and_a_session_give_the_same_fields) {
    const Fixture f;
    const int nv = f.mesh.num_vertices();
    for (const bool umbrella : {false, true}) {
        const json settings = {{"weights", umbrella ? "uniform" : "cotangent"}};
        std::vector<std::string> weights;
        if (umbrella)
            weights.push_back("-umbrella");
        // Curvatures.
        for (const auto& [kind, flag] : std::vector<std::pair<std::string, std::string>>{
                 {"mean_curvature", "-curvature"}, {"naive_curvature", "-curvature_naive"}}) {
            std::vector<std::string> args = {"-batch", f.mesh_path, flag, f.dir + "/c.txt"};
            args.insert(args.end(), weights.begin(), weights.end());
            ASSERT_EQ(test::lap_cli(args).code, 0) << describe(args);
            const auto editor =
                replay(f, session_json(f, settings, {{{"type", "show_field"}, {"field", kind}}}));
            ASSERT_TRUE(editor->document().field_values) << kind;
            EXPECT_TRUE(read_matrix(f.dir + "/c.txt", nv) == *editor->document().field_values)
                << kind;
        }
        // Eigenvectors: `lap -spectral -mass -eigs 10` computes the spectrum the field does.
        std::vector<std::string> args = {"-batch", f.mesh_path, "-spectral", f.dir + "/s",
                                         "-mass",  "-eigs",     "10"};
        args.insert(args.end(), weights.begin(), weights.end());
        ASSERT_EQ(test::lap_cli(args).code, 0) << describe(args);
        const MatrixXd vectors = read_matrix(f.dir + "/svectors.txt", nv);
        for (const int index : {0, 1, 5, 9}) {
            const auto editor = replay(
                f, session_json(
                       f, settings,
                       {{{"type", "show_field"}, {"field", "eigenvector"}, {"index", index}}}));
            ASSERT_TRUE(editor->document().field_values);
            EXPECT_TRUE(vectors.col(index) == *editor->document().field_values) << index;
        }
        // The painted function: interpolated, and raw.
        VectorXd values = VectorXd::Constant(nv, std::nan(""));
        values[0] = 1;
        values[nv - 1] = -2;
        values[f.center] = 0.5;
        write_vertex_function(f.dir + "/f.txt", values);
        std::vector<json> commands;
        for (const int v : {0, nv - 1, f.center})
            commands.push_back(
                {{"type", "paint_function"}, {"vertices", {v}}, {"value", values[v]}});
        for (const bool interpolate : {true, false}) {
            std::vector<std::string> a = {"-batch",         f.mesh_path,        "-input_function",
                                          f.dir + "/f.txt", "-output_function", f.dir + "/g.txt"};
            if (!interpolate)
                a.push_back("-noInterp");
            a.insert(a.end(), weights.begin(), weights.end());
            ASSERT_EQ(test::lap_cli(a).code, 0) << describe(a);
            std::vector<json> c = commands;
            c.push_back(
                {{"type", "show_field"}, {"field", "function"}, {"interpolate", interpolate}});
            const auto editor = replay(f, session_json(f, settings, c));
            ASSERT_TRUE(editor->document().field_values);
            const VectorXd g = read_vertex_function(f.dir + "/g.txt", nv, std::nullopt);
            const VectorXd& e = *editor->document().field_values;
            for (int v = 0; v < nv; ++v) {
                EXPECT_TRUE(g[v] == e[v] || (std::isnan(g[v]) && std::isnan(e[v])))
                    << describe(a) << " at vertex " << v;
            }
        }
    }
}

// ---- the drifts the registry removed ------------------------------------------------------------

TEST(MethodRegistry, roi_editing_reads_the_anchor_weight_in_every_front_end) {
    const Fixture f;
    const std::vector<int> disk = vertices_within(f.mesh, f.center, f.radius);
    Document doc;
    doc.roi = disk;
    for (const auto& [v, p] : f.anchors())
        doc.anchors.push_back({v, p, AnchorKind::Handle});
    const StructureKey k1000 = structure_key(doc);
    doc.deform.anchor_weight = 2.0;
    const StructureKey k2 = structure_key(doc);
    ASSERT_EQ(k2.method, EditingMethod::Roi);
    EXPECT_EQ(k1000.anchor_weight, 1000.0);
    EXPECT_EQ(k2.anchor_weight, 2.0);
    const MatrixXd a = run_editing(f.mesh, k1000, anchor_targets(doc, f.mesh.positions()), {});
    const MatrixXd b = run_editing(f.mesh, k2, anchor_targets(doc, f.mesh.positions()), {});
    // A soft handle of weight 2 lags behind its target much more than one of weight 1000.
    const double lag1000 =
        (a.row(f.center) - anchor_targets(doc, f.mesh.positions()).row(0)).norm();
    const double lag2 = (b.row(f.center) - anchor_targets(doc, f.mesh.positions()).row(0)).norm();
    EXPECT_GT(lag2, 10 * lag1000);
}

TEST(MethodRegistry, an_anchor_outside_the_roi_is_the_same_error_everywhere) {
    const Fixture f;
    const std::vector<int> disk = vertices_within(f.mesh, f.center, f.radius);
    const int outside = 0;  // a corner of the grid
    ASSERT_FALSE(std::binary_search(disk.begin(), disk.end(), outside));
    for (const MethodFamily& family : method_families()) {
        const std::vector<std::string> args = {"-batch",
                                               f.mesh_path,
                                               "-output_mesh",
                                               f.dir + "/o.off",
                                               "-method",
                                               family.name,
                                               "-roi",
                                               std::to_string(f.center),
                                               number(f.radius),
                                               "-anchor",
                                               std::to_string(f.center),
                                               "0.5",
                                               "0.5",
                                               "0.2",
                                               "-anchor",
                                               std::to_string(outside),
                                               "0",
                                               "0",
                                               "0"};
        const test::LapRun run = test::lap_cli(args);
        EXPECT_EQ(run.code, 1);
        EXPECT_NE(run.err.find("the anchor on vertex 0 is outside the region of interest"),
                  std::string::npos)
            << run.err;
        const auto editor = replay(
            f, session_json(f, {{"method", family.name}, {"live", false}},
                            {{{"type", "roi_set"}, {"vertices", disk}},
                             {{"type", "add_anchor"}, {"vertex", f.center}, {"kind", "handle"}},
                             {{"type", "add_anchor"}, {"vertex", outside}, {"kind", "fixed"}},
                             {{"type", "update"}}}));
        const std::string error = editor->take_error();
        EXPECT_NE(error.find("the anchor on vertex 0 is outside the region of interest"),
                  std::string::npos)
            << error;
        EXPECT_FALSE(editor->document().positions);
    }
}

TEST(MethodRegistry, square_cut_keeps_its_old_name_seed) {
    EXPECT_EQ(parameterization_method_from_string("seed"), ParameterizationMethod::SquareCut);
    EXPECT_EQ(parameterization_method_from_string("square_cut"), ParameterizationMethod::SquareCut);
    EXPECT_STREQ(to_string(ParameterizationMethod::SquareCut), "square_cut");
    EXPECT_EQ(lap::parse_lap_options({"m.off", "-param_method", "seed"}).param_method,
              ParameterizationMethod::SquareCut);
    EXPECT_EQ(name_list(parameterization_method_names()), "square_cut, harmonic, lscm");
}

// ---- reliability: aliases, bounds, isolated vertices
// ----------------------------------------------------------------------

TEST(MethodRegistry, an_eigenvector_index_beyond_the_mesh_is_refused_where_it_is_read) {
    const Fixture f;
    const int nv = f.mesh.num_vertices();
    for (const long long index :
         {static_cast<long long>(nv), 1000000LL, 2147483646LL, 2147483647LL}) {
        Document doc;
        const CommandJson c = {{"type", "show_field"}, {"field", "eigenvector"}, {"index", index}};
        try {
            apply_command(f.mesh, c, doc);
            ADD_FAILURE() << "index " << index << " accepted";
        } catch (const InvalidInputException& e) {
            EXPECT_NE(std::string(e.what()).find("\"index\" must be in [0, " + std::to_string(nv)),
                      std::string::npos)
                << e.what();
        }
        if (index <= 2147483647LL) {
            FieldRequest r{.kind = FieldKind::Eigenvector, .eigen_index = static_cast<int>(index)};
            EXPECT_THROW(compute_field(f.mesh, r), InvalidInputException);
            EXPECT_THROW(eigenvector_field_count(static_cast<int>(index), nv),
                         InvalidInputException);
        }
    }
    EXPECT_EQ(eigenvector_field_count(nv - 1, nv), nv);
    EXPECT_EQ(eigenvector_field_count(1, nv), 10);
}

TEST(MethodRegistry, arap_iterations_are_bounded_and_the_tolerance_stops_early) {
    const Fixture f;
    // The bound, in sessions and in `lap`.
    DeformSettings s;
    json settings = settings_to_json(s);
    settings["iterations"] = 2147483647;
    EXPECT_THROW(settings_from_json(settings), InvalidInputException);
    settings["iterations"] = kArapMaxIterations;
    EXPECT_EQ(settings_from_json(settings).iterations, kArapMaxIterations);
    EXPECT_THROW(lap::parse_lap_options({"m.off", "-iterations", "2147483647"}),
                 InvalidInputException);
    EXPECT_THROW(lap::parse_lap_options({"m.off", "-tolerance", "-1"}), InvalidInputException);
    Document doc;
    EXPECT_THROW(
        apply_command(
            f.mesh,
            {{"type", "set_method"}, {"method", "arap"}, {"iterations", kArapMaxIterations + 1}},
            doc),
        InvalidInputException);
    // The tolerance: a session's many iterations stop once the energy settles, and the result is
    // the one of running exactly that many iterations without a tolerance.
    Document d;
    for (const auto& [v, p] : f.anchors())
        d.anchors.push_back({v, p, AnchorKind::Handle});
    d.deform.method = DeformationMethod::Arap;
    const StructureKey key = structure_key(d);
    std::vector<double> energies;
    const MatrixXd early = run_editing(f.mesh, key, anchor_targets(d, f.mesh.positions()),
                                       {.iterations = 5000, .tolerance = 1e-4}, &energies);
    ASSERT_GT(energies.size(), 1u);
    EXPECT_LT(energies.size(), 5000u);
    const size_t n = energies.size();
    EXPECT_LE(energies[n - 2] - energies[n - 1], 1e-4 * energies[n - 2]);
    std::vector<double> exact_energies;
    const MatrixXd exact =
        run_editing(f.mesh, key, anchor_targets(d, f.mesh.positions()),
                    {.iterations = static_cast<int>(n), .tolerance = 0}, &exact_energies);
    EXPECT_TRUE(early == exact);
    EXPECT_EQ(exact_energies.size(), n);
}

TEST(MethodRegistry, hard_constraints_on_an_isolated_vertex_work) {
    const Mesh g = grid(5, 5);
    MatrixXd V(g.num_vertices() + 1, 3);
    V << g.positions(), Eigen::RowVector3d(5, 5, 5);
    const Mesh mesh(V, g.faces());
    const int isolated = g.num_vertices();
    const std::string dir = test::temp_dir();
    write_mesh(mesh, dir + "/m.off");
    for (const bool hard : {true, false}) {
        std::vector<std::string> args = {"-batch",
                                         dir + "/m.off",
                                         "-output_mesh",
                                         dir + "/o.off",
                                         "-anchor",
                                         "0",
                                         "0",
                                         "0",
                                         "0.5",
                                         "-anchor",
                                         std::to_string(isolated),
                                         "6",
                                         "6",
                                         "6"};
        if (hard)
            args.push_back("-hard");
        const test::LapRun run = test::lap_cli(args);
        ASSERT_EQ(run.code, 0) << run.err;
        const MatrixXd X = read_mesh(dir + "/o.off").positions();
        // The anchored isolated vertex goes to its target; the anchor on the grid holds it.
        EXPECT_EQ(X.row(isolated), Eigen::RowVector3d(6, 6, 6));
        EXPECT_NEAR(X(0, 2), 0.5, hard ? 0.0 : 1e-12);
    }
}
