#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "app/lap/lap_batch.h"
#include "app/lap/lap_options.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
using namespace lapedit::lap;

namespace {

using test::lap_cli;
using test::LapRun;

std::string parse_error(const std::vector<std::string>& args) {
    try {
        parse_lap_options(args);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(LapOptions, parses_the_seed_command_lines) {
    const LapOptions o = parse_lap_options(
        {"-batch", "-input_mesh", "cheetah.off", "-output_mesh", "out.off", "-anchor", "0", "0",
         "0", "0", "-anchor", "542", "1.02685", "3.40965", "-1e-005", "-v", "-umbrella"});
    EXPECT_TRUE(o.batch);
    EXPECT_TRUE(o.verbose);
    EXPECT_TRUE(o.umbrella);
    EXPECT_EQ(o.input_mesh, "cheetah.off");
    ASSERT_EQ(o.anchors.size(), 2u);
    EXPECT_EQ(o.anchors[1].vertex, 542);
    EXPECT_DOUBLE_EQ(o.anchors[1].z, -1e-5);

    const LapOptions p = parse_lap_options({"bird.off", "-input_function", "f.txt", "-noInterp",
                                            "-drawReds", "parameterize", "uv.txt"});
    EXPECT_EQ(p.input_mesh, "bird.off");
    EXPECT_TRUE(p.no_interp && p.draw_reds);
    EXPECT_EQ(p.parameterize, "uv.txt");
    EXPECT_FALSE(p.batch);
}

TEST(LapOptions, names_the_flag_and_what_it_expects) {
    EXPECT_NE(
        parse_error({"-anchor", "1", "2"}).find("-anchor expects 4 values (vertexID x y z), got 2"),
        std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1", "2", "x", "3"}).find("'x' is not a finite number"),
              std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1.5", "2", "2", "3"}).find("'1.5' is not an integer"),
              std::string::npos);
    EXPECT_NE(parse_error({"-output_mesh", "-v"}).find("-output_mesh expects 1 value"),
              std::string::npos);
    EXPECT_NE(parse_error({"-frobnicate"}).find("unknown option -frobnicate"), std::string::npos);
    EXPECT_NE(parse_error({"-anchor_weight", "0"}).find("\"anchor_weight\" must be in (0, "),
              std::string::npos);
    EXPECT_NE(parse_error({"-method", "fem"}).find("expected laplacian|bilaplacian|arap"),
              std::string::npos);
    EXPECT_NE(parse_error({"a.off", "b.off"}).find("unexpected argument 'b.off'"),
              std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1", "nan", "0", "0"}).find("not a finite number"),
              std::string::npos);
}

TEST(LapBatch, reconstructs_translated_with_one_anchor_and_deforms_with_several) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(3);
    write_mesh(mesh, dir + "/in.off");
    const LapRun one = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh",
                                dir + "/out.off", "-anchor", "0", "1", "2", "3"});
    ASSERT_EQ(one.code, 0) << one.err;
    const Mesh out = read_mesh(dir + "/out.off");
    const Eigen::RowVector3d shift = Eigen::RowVector3d(1, 2, 3) - mesh.positions().row(0);
    EXPECT_LT((out.positions() - (mesh.positions().rowwise() + shift)).cwiseAbs().maxCoeff(),
              1e-9 * mesh.bounding_box_diagonal());

    const LapRun many =
        lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh", dir + "/deformed.off",
                 "-anchor", "0", "0", "0", "1.5", "-anchor", "3", "0", "0", "-1", "-v"});
    ASSERT_EQ(many.code, 0) << many.err;
    EXPECT_NE(many.out.find("solve"), std::string::npos) << many.out;
    const Mesh deformed = read_mesh(dir + "/deformed.off");
    EXPECT_EQ(deformed.positions().row(0), Eigen::RowVector3d(0, 0, 1.5));
    EXPECT_GT((deformed.positions() - mesh.positions()).norm(), 0.1);
}

TEST(LapBatch, a_wrong_anchor_id_fails_cleanly_and_writes_nothing) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(1), dir + "/in.off");
    const LapRun r = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh",
                              dir + "/out.off", "-anchor", "999", "0", "0", "0"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("vertex id 999 is out of range"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.off"));
}

TEST(LapBatch, unreadable_mesh_and_missing_values_fail_with_messages) {
    const std::string dir = test::temp_dir();
    const LapRun missing =
        lap_cli({"-batch", "-input_mesh", dir + "/nope.off", "-output_mesh", dir + "/out.off"});
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.err.find("nope.off"), std::string::npos) << missing.err;
    const LapRun usage = lap_cli({"-batch", "-input_mesh"});
    EXPECT_EQ(usage.code, 2);
    EXPECT_NE(usage.err.find("-input_mesh expects 1 value"), std::string::npos) << usage.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.off"));
}

namespace {

std::vector<double> read_numbers(const std::string& path) {
    std::ifstream in(path);
    std::vector<double> v;
    for (std::string line; std::getline(in, line);)
        v.push_back(std::stod(line));
    return v;
}

}  // namespace

TEST(LapBatch, membrane_over_sampled_anchors_writes_mesh_and_fixed_flags) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(3);
    write_mesh(mesh, dir + "/in.off");
    const LapRun r =
        lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh", dir + "/m.off",
                 "-membrane", "-output_function", dir + "/f.txt", "-seed", "7"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<double> flags = read_numbers(dir + "/f.txt");
    ASSERT_EQ(flags.size(), size_t(mesh.num_vertices()));
    EXPECT_EQ(std::count(flags.begin(), flags.end(), 1.0), 100);
    // The membrane shrinks the sphere: every vertex lies inside the unit ball.
    const Mesh m = read_mesh(dir + "/m.off");
    EXPECT_LE(m.positions().rowwise().norm().maxCoeff(), 1.0 + 1e-12);
    EXPECT_LT(m.positions().rowwise().norm().minCoeff(), 0.99);
}

TEST(LapBatch, refuses_a_membrane_over_one_anchor_as_the_editor_does) {
    // The engine's rule (membrane_refusal): one fixed vertex would collapse the mesh onto it.
    // The editor refuses its `membrane` command with the same words (test_editor, test_replay).
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(2), dir + "/in.off");
    const LapRun one = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh",
                                dir + "/m.off", "-membrane", "-anchor", "3", "0", "0", "1"});
    EXPECT_NE(one.code, 0);
    EXPECT_NE(one.err.find("only one fixed vertex (vertex 3) in connected component 0"),
              std::string::npos)
        << one.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/m.off"));
    const LapRun two =
        lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh", dir + "/m.off",
                 "-membrane", "-anchor", "3", "0", "0", "1", "-anchor", "9", "0", "0", "-1"});
    EXPECT_EQ(two.code, 0) << two.err;
}

TEST(LapBatch, interpolates_a_function_file_with_an_empty_value) {
    const std::string dir = test::temp_dir();
    const Mesh strip = grid(10, 1);
    write_mesh(strip, dir + "/strip.off");
    std::ofstream f(dir + "/f.txt");
    for (int v = 0; v < strip.num_vertices(); ++v) {
        const int i = v % 11;
        f << (i == 0 ? "0" : i == 10 ? "1" : "-1") << "\n";
    }
    f.close();
    const LapRun r =
        lap_cli({"-batch", "-input_mesh", dir + "/strip.off", "-input_function", dir + "/f.txt",
                 "-empty_value", "-1", "-output_function", dir + "/out.txt"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<double> out = read_numbers(dir + "/out.txt");
    ASSERT_EQ(out.size(), size_t(strip.num_vertices()));
    for (int v = 0; v < strip.num_vertices(); ++v)
        EXPECT_NEAR(out[v], (v % 11) / 10.0, 1e-10);
}

TEST(LapBatch, roi_editing_moves_only_the_region) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(3);
    write_mesh(mesh, dir + "/in.off");
    const LapRun r =
        lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh", dir + "/out.off", "-roi",
                 "0", "0.6", "-anchor", "0", "0", "1.2", "0.5"});
    ASSERT_EQ(r.code, 0) << r.err;
    const Mesh out = read_mesh(dir + "/out.off");
    int moved = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const double d = (out.positions().row(v) - mesh.positions().row(v)).norm();
        if (d > 0)
            ++moved;
        if ((mesh.positions().row(v) - mesh.positions().row(0)).norm() > 0.7)
            EXPECT_EQ(d, 0.0);
    }
    EXPECT_GT(moved, 5);
}

TEST(LapBatch, parameterize_writes_uvs_in_the_unit_square_and_obj_texture_coordinates) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(2), dir + "/in.off");
    const LapRun r = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "parameterize",
                              dir + "/uv.txt", "-output_mesh", dir + "/out.obj"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("0 flipped"), std::string::npos) << r.out;
    std::ifstream uv(dir + "/uv.txt");
    double u, v;
    int rows = 0;
    while (uv >> u >> v) {
        EXPECT_GE(u, -1e-12);
        EXPECT_LE(v, 1 + 1e-12);
        ++rows;
    }
    EXPECT_EQ(rows, icosphere(2).num_vertices());
    std::ifstream obj(dir + "/out.obj");
    std::string text((std::istreambuf_iterator<char>(obj)), {});
    EXPECT_NE(text.find("\nvt "), std::string::npos);
}

TEST(LapBatch, contradictory_or_incomplete_options_are_refused) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(1), dir + "/in.off");
    const std::string in = dir + "/in.off";
    EXPECT_NE(lap_cli({"-batch", in, "-noInterp", "-output_mesh", dir + "/o.off"})
                  .err.find("-noInterp needs -input_function"),
              std::string::npos);
    EXPECT_NE(lap_cli({"-batch", in, "-roi", "0", "1", "-output_mesh", dir + "/o.off"})
                  .err.find("-roi needs a handle"),
              std::string::npos);
    EXPECT_NE(lap_cli({"-batch", in}).err.find("nothing to write"), std::string::npos);
    EXPECT_NE(lap_cli({"-batch", in, "-input_function", dir + "/none.txt", "-output_function",
                       dir + "/o.txt"})
                  .err.find("none.txt"),
              std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(dir + "/o.off"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/o.txt"));
}

TEST(LapBatch, spectral_writes_the_seed_files_with_sphere_eigenvalues) {
    const std::string dir = test::temp_dir();
    const Mesh sphere = icosphere(3);
    write_mesh(sphere, dir + "/s.off");
    const LapRun r = lap_cli(
        {"-batch", "-input_mesh", dir + "/s.off", "-spectral", dir + "/sp", "-eigs", "9", "-mass"});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<double> values = read_numbers(dir + "/spvalues.txt");
    ASSERT_EQ(values.size(), 9u);
    // Unit sphere: l(l+1) with multiplicity 2l+1 -> 0, 2, 2, 2, 6 x 5.
    const double expected[9] = {0, 2, 2, 2, 6, 6, 6, 6, 6};
    for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(values[i], expected[i], 0.02 * expected[i] + 1e-8);
    std::ifstream vectors(dir + "/spvectors.txt");
    int rows = 0;
    for (std::string line; std::getline(vectors, line);) {
        std::istringstream words(line);
        int cols = 0;
        for (double x; words >> x;)
            ++cols;
        EXPECT_EQ(cols, 9);
        ++rows;
    }
    EXPECT_EQ(rows, sphere.num_vertices());
    const LapRun bad = lap_cli(
        {"-batch", "-input_mesh", dir + "/s.off", "-spectral", dir + "/x", "-eigs", "100000"});
    EXPECT_NE(bad.err.find("more than the mesh's"), std::string::npos) << bad.err;
}

TEST(LapBatch, arap_and_bilaplacian_methods) {
    const std::string dir = test::temp_dir();
    const Mesh bar_mesh = bar(8);
    write_mesh(bar_mesh, dir + "/bar.off");
    // Translating every handle rigidly: the rigid motion is the minimum, and ARAP's energy
    // falls towards it monotonically.
    auto exact = [](double x) {
        std::ostringstream out;
        out.precision(17);
        out << x;
        return out.str();
    };
    std::vector<std::string> args = {
        "-batch",  "-input_mesh", dir + "/bar.off", "-output_mesh", dir + "/arap.off",
        "-method", "arap",        "-iterations",    "200",          "-tolerance",
        "0"};
    for (const int v : {0, 20, bar_mesh.num_vertices() - 1}) {
        const Eigen::RowVector3d p = bar_mesh.positions().row(v);
        for (const std::string& s : {std::string("-anchor"), std::to_string(v), exact(p.x() + 1.0),
                                     exact(p.y()), exact(p.z())}) {
            args.push_back(s);
        }
    }
    args.push_back("-v");
    const LapRun r = lap_cli(args);
    ASSERT_EQ(r.code, 0) << r.err;
    // -v prints the ARAP energy per iteration: it never increases and ends near zero.
    const auto at = r.out.find("ARAP energy ");
    ASSERT_NE(at, std::string::npos) << r.out;
    std::istringstream energies(r.out.substr(at + 12, r.out.find('\n', at) - at - 12));
    std::vector<double> e;
    for (std::string word; energies >> word;) {
        if (word != "->")
            e.push_back(std::stod(word));
    }
    ASSERT_EQ(e.size(), 200u);  // -tolerance 0: every iteration runs
    for (size_t i = 1; i < e.size(); ++i)
        EXPECT_LE(e[i], e[i - 1] * (1 + 1e-12));
    EXPECT_LT(e.back(), 1e-3 * e.front());
    const Mesh out = read_mesh(dir + "/arap.off");
    const MatrixXd expected = bar_mesh.positions().rowwise() + Eigen::RowVector3d(1, 0, 0);
    EXPECT_LT((out.positions() - expected).cwiseAbs().maxCoeff(), 0.1);

    write_mesh(icosphere(3), dir + "/s.off");
    const LapRun b =
        lap_cli({"-batch", "-input_mesh", dir + "/s.off", "-output_mesh", dir + "/bl.off",
                 "-method", "bilaplacian", "-roi", "0", "0.5", "-anchor", "0", "0", "1.1", "0.55"});
    ASSERT_EQ(b.code, 0) << b.err;
    const Mesh sphere = icosphere(3), bl = read_mesh(dir + "/bl.off");
    for (int v = 0; v < sphere.num_vertices(); ++v) {
        if ((sphere.positions().row(v) - sphere.positions().row(0)).norm() > 0.9) {
            EXPECT_EQ(bl.positions().row(v), sphere.positions().row(v));
        }
    }
    EXPECT_NE(lap_cli({"-batch", "-input_mesh", dir + "/s.off", "-output_mesh", dir + "/x.off",
                       "-method", "arap", "-iterations", "0", "-anchor", "0", "0", "0", "0"})
                  .err.find("-iterations: \"iterations\" must be in [1, 10000]"),
              std::string::npos);
}
