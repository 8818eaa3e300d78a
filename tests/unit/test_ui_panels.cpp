// The Weights, Deformation, Membrane, Parameterization, Function and Fields panels: the
// commands they build (accepted by apply_command on a real mesh, values round-tripping into the
// document), the histogram and plot maths, sliders that commit once on release, and the panels
// drawn headlessly over documents in many states (Dear ImGui aborts on a misuse: its asserts
// are compiled in Debian's libimgui).

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "engine/edit/editor.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/scene/document_scene.h"
#include "tests/unit/imgui_support.h"
#include "tests/unit/support.h"
#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

using namespace lapedit;
using namespace lapedit::ui;
using nlohmann::json;

namespace {

const Mesh& elephant() {
    static const Mesh mesh = read_mesh(test::cgal_mesh_path("elephant.off"));
    return mesh;
}

// A command as its session writes it: what the assertions below read.
json ui_panels_json_of(const Command& c) {
    return command_to_json(c);
}

// Applies `command` to `doc` (which must accept it) and returns the effects.
CommandEffects accept(const Command& command, Document& doc, const Mesh& mesh = elephant()) {
    CommandEffects effects;
    EXPECT_NO_THROW(effects = apply_command(mesh, command, doc))
        << ui_panels_json_of(command).dump();
    return effects;
}

Command add_anchor(int vertex, AnchorKind kind) {
    return AddAnchorCommand{.vertex = vertex, .kind = kind};
}

}  // namespace

// ---- commands ---------------------------------------------------------------------------------

TEST(PanelCommands, weights_and_anchor_weight_reach_the_document) {
    Document doc;
    accept(option_command({.weights = Weights::Uniform}, DeformOptionId::Weights), doc);
    EXPECT_EQ(doc.deform.weights, Weights::Uniform);
    accept(option_command({.weights = Weights::Cotangent}, DeformOptionId::Weights), doc);
    EXPECT_EQ(doc.deform.weights, Weights::Cotangent);
    accept(option_command({.anchor_weight = 12.5}, DeformOptionId::AnchorWeight), doc);
    EXPECT_EQ(doc.deform.anchor_weight, 12.5);
}

TEST(PanelCommands, method_and_iterations_round_trip) {
    for (const auto m :
         {DeformationMethod::Laplacian, DeformationMethod::Bilaplacian, DeformationMethod::Arap}) {
        Document doc;
        accept(option_command({.method = m, .iterations = 37}, DeformOptionId::Method), doc);
        EXPECT_EQ(doc.deform.method, m);
        EXPECT_EQ(doc.deform.iterations, 37);
    }
}

TEST(PanelCommands, every_combination_of_constraint_flags_round_trips) {
    for (int bits = 0; bits < 8; ++bits) {
        DeformSettings s;
        s.hard = bits & 1;
        s.handle_as_boundary = bits & 2;
        s.live = bits & 4;
        Document doc;
        doc.deform.hard = !s.hard;  // each flag must be set, not left as it was
        doc.deform.handle_as_boundary = !s.handle_as_boundary;
        doc.deform.live = !s.live;
        accept(option_command(s, DeformOptionId::Live), doc);
        EXPECT_EQ(doc.deform.hard, s.hard);
        EXPECT_EQ(doc.deform.handle_as_boundary, s.handle_as_boundary);
        EXPECT_EQ(doc.deform.live, s.live);
    }
}

TEST(PanelCommands, update_reset_and_clear_anchors) {
    Document doc;
    accept(add_anchor(10, AnchorKind::Fixed), doc);
    accept(add_anchor(20, AnchorKind::Handle), doc);
    EXPECT_TRUE(accept(update_command(), doc).solve);
    accept(clear_anchors_command(), doc);
    EXPECT_TRUE(doc.anchors.empty());
    accept(add_anchor(20, AnchorKind::Handle), doc);
    doc.positions = std::make_shared<MatrixXd>(elephant().positions());
    EXPECT_TRUE(accept(reset_command(), doc).reset_positions);
    EXPECT_TRUE(doc.anchors.empty());
    EXPECT_FALSE(doc.positions);
}

TEST(PanelCommands, roi_set_holds_exactly_the_vertices_and_clear_roi_empties_it) {
    Document doc;
    accept(roi_set_command({900, 3, 57}), doc);
    EXPECT_EQ(doc.roi, (std::vector<int>{3, 57, 900}));
    accept(roi_set_command({4}), doc);
    EXPECT_EQ(doc.roi, (std::vector<int>{4}));
    accept(clear_roi_command(), doc);
    EXPECT_TRUE(doc.roi.empty());
}

TEST(PanelCommands, membrane_samples_without_anchors_and_fixes_the_anchors_otherwise) {
    PanelState p;
    p.membrane_count = 37;
    p.membrane_seed = 4;
    const json sampled = ui_panels_json_of(membrane_command(p, false));
    EXPECT_EQ(sampled["count"], 37);
    EXPECT_EQ(sampled["seed"], 4);
    Document doc;
    EXPECT_TRUE(accept(command_from_json(sampled), doc).membrane);

    const MembraneCommand over_anchors = membrane_command(p, true);
    EXPECT_EQ(ui_panels_json_of(over_anchors), (json{{"type", "membrane"}}));
    accept(add_anchor(5, AnchorKind::Fixed), doc);
    // Over one anchor the engine refuses (the panel greys its button out with this reason).
    EXPECT_NE(membrane_command_refusal(elephant(), doc, over_anchors).find("only one fixed vertex"),
              std::string::npos);
    EXPECT_THROW(apply_command(elephant(), over_anchors, doc), InvalidInputException);
    accept(add_anchor(9, AnchorKind::Fixed), doc);
    EXPECT_EQ(membrane_command_refusal(elephant(), doc, over_anchors), "");
    EXPECT_TRUE(accept(over_anchors, doc).membrane);

    const json region = ui_panels_json_of(membrane_region_command(100, world_radius(0.1, 2.0)));
    EXPECT_EQ(region["center"], 100);
    EXPECT_DOUBLE_EQ(region["radius"].get<double>(), 0.2);
    EXPECT_EQ(region.size(), 3u);  // type, center, radius
    EXPECT_TRUE(accept(command_from_json(region), doc).membrane);
}

TEST(PanelCommands, parameterize_names_method_vertex_and_the_harmonic_boundary) {
    const char* methods[] = {"square_cut", "harmonic", "lscm"};
    for (int m = 0; m < 3; ++m) {
        for (int b = 0; b < 2; ++b) {
            PanelState p;
            p.parameterize_method = static_cast<ParameterizationMethod>(m);
            p.parameterize_boundary = static_cast<BoundaryShape>(b);
            const json c = ui_panels_json_of(parameterize_command(p, 321));
            Document doc;
            EXPECT_TRUE(accept(command_from_json(c), doc).parameterize);
            EXPECT_EQ(c["method"], methods[m]);
            EXPECT_EQ(c["vertex"], 321);
            if (m == 1)
                EXPECT_EQ(c["boundary"], b == 1 ? "circle" : "square");
            else
                EXPECT_FALSE(c.contains("boundary"));
        }
    }
}

TEST(PanelCommands, set_view_round_trips_mode_and_checker) {
    for (int bits = 0; bits < 4; ++bits) {
        Document doc;
        doc.view.uv_view = !(bits & 1);
        doc.view.checker = !(bits & 2);
        accept(set_view_command(bits & 1, bits & 2), doc);
        EXPECT_EQ(doc.view.uv_view, static_cast<bool>(bits & 1));
        EXPECT_EQ(doc.view.checker, static_cast<bool>(bits & 2));
    }
}

TEST(PanelCommands, show_field_round_trips_every_kind_range_and_colormap) {
    const FieldKind kinds[] = {FieldKind::None,           FieldKind::MeanCurvature,
                               FieldKind::NaiveCurvature, FieldKind::Function,
                               FieldKind::Eigenvector,    FieldKind::Distortion};
    const RangeMode ranges[] = {RangeMode::Auto, RangeMode::Percentile, RangeMode::Manual};
    for (const FieldKind kind : kinds) {
        for (const RangeMode range : ranges) {
            for (const auto& [colormap, _] : colormap_names()) {
                FieldSettings f;
                f.kind = kind;
                f.range = range;
                f.colormap = colormap;
                f.eigen_index = 7;
                f.percentile = 4.5;
                f.min = -0.25;
                f.max = 3.0;
                f.interpolate = false;
                ASSERT_TRUE(valid_field_settings(f));
                Document doc;
                // Only a change of what the values depend on recomputes: from the default (no
                // field) every other kind does.
                EXPECT_EQ(accept(show_field_command(f), doc).field, kind != FieldKind::None);
                EXPECT_EQ(doc.field.kind, kind);
                EXPECT_EQ(doc.field.range, range);
                EXPECT_EQ(doc.field.colormap, colormap);
                if (kind == FieldKind::Eigenvector)
                    EXPECT_EQ(doc.field.eigen_index, 7);
                if (kind == FieldKind::Function)
                    EXPECT_FALSE(doc.field.interpolate);
                if (range == RangeMode::Percentile)
                    EXPECT_EQ(doc.field.percentile, 4.5);
                if (range == RangeMode::Manual) {
                    EXPECT_EQ(doc.field.min, -0.25);
                    EXPECT_EQ(doc.field.max, 3.0);
                }
            }
        }
    }
}

TEST(PanelCommands, valid_field_settings_agrees_with_apply_command) {
    FieldSettings empty_range;
    empty_range.range = RangeMode::Manual;
    empty_range.min = empty_range.max = 2.0;
    FieldSettings half_clipped;
    half_clipped.range = RangeMode::Percentile;
    half_clipped.percentile = 50;
    FieldSettings unknown_map;
    unknown_map.colormap = static_cast<Colormap>(99);
    FieldSettings negative_index;
    negative_index.kind = FieldKind::Eigenvector;
    negative_index.eigen_index = -1;
    for (const FieldSettings& f : {empty_range, half_clipped, unknown_map, negative_index}) {
        EXPECT_FALSE(valid_field_settings(f));
        Document doc;
        EXPECT_THROW(apply_command(elephant(), show_field_command(f), doc), InvalidInputException);
    }
}

TEST(PanelCommands, pick_vertex_prefers_a_typed_id_then_the_selection) {
    EXPECT_EQ(pick_vertex(5, 7, 10), 5);
    EXPECT_EQ(pick_vertex(-1, 7, 10), 7);
    EXPECT_EQ(pick_vertex(12, 7, 10), 7);  // a typed id past the mesh is ignored
    EXPECT_EQ(pick_vertex(-1, -1, 10), -1);
    EXPECT_EQ(pick_vertex(-1, 10, 10, 0), 0);
    EXPECT_DOUBLE_EQ(world_radius(0.25, 8.0), 2.0);
}

// ---- histograms and plots ---------------------------------------------------------------------

TEST(Plots, histogram_bins_values_and_counts_the_rest) {
    VectorXd v(9);
    v << 1.0, 1.5, 2.0, 2.5, 3.0, std::nan(""), INFINITY, 0.5, 3.5;
    const Histogram h = histogram(v, 4, 1.0, 3.0);
    EXPECT_EQ(h.counts, (std::vector<float>{1, 1, 1, 2}));  // 3.0 (= hi) in the last bin
    EXPECT_EQ(h.below, 1);
    EXPECT_EQ(h.above, 1);
    EXPECT_EQ(h.skipped, 2);
    EXPECT_EQ(h.total(), 5);
    EXPECT_EQ(h.max_count(), 2.0f);
}

TEST(Plots, distortion_histograms_use_the_reports_percentiles) {
    DistortionReport d;
    d.angle_distortion.resize(5);
    d.angle_distortion << 1.0, 1.2, 2.0, INFINITY, std::nan("");
    d.angle.p99 = 2.0;
    d.area_distortion.resize(5);
    d.area_distortion << 1.0, 2.0, 0.5, 0.0, std::nan("");
    d.area_symmetric.p99 = 2.0;

    const Histogram angle = angle_distortion_histogram(d, 2);
    EXPECT_EQ(angle.lo, 1.0);
    EXPECT_EQ(angle.hi, 2.0);
    EXPECT_EQ(angle.counts, (std::vector<float>{2, 1}));
    EXPECT_EQ(angle.skipped, 2);

    const Histogram area = area_distortion_histogram(d, 2);  // log2: 0, 1, -1 over [-1, 1]
    EXPECT_DOUBLE_EQ(area.lo, -1.0);
    EXPECT_DOUBLE_EQ(area.hi, 1.0);
    EXPECT_EQ(area.counts, (std::vector<float>{1, 2}));
    EXPECT_EQ(area.skipped, 2);  // the degenerate uv triangle (0) and the NaN
}

TEST(Plots, a_conformal_map_fills_the_first_angle_bin) {
    // A flat grid mapped by its own x, y is an isometry: every σ1/σ2 is 1.
    const Mesh g = grid(6, 6);
    const DistortionReport d = parameterization_distortion(g, g.positions().leftCols(2));
    const Histogram h = angle_distortion_histogram(d, 10);
    EXPECT_EQ(h.counts[0], static_cast<float>(g.num_faces()));
    EXPECT_EQ(h.total(), g.num_faces());
}

TEST(Plots, distortion_histograms_account_for_every_face_of_a_real_map) {
    const Mesh& mesh = elephant();
    MatrixXd uv(mesh.num_vertices(), 2);  // a projection: distorted, some faces folded over
    uv.col(0) = mesh.positions().col(0);
    uv.col(1) = mesh.positions().col(1);
    const DistortionReport d = parameterization_distortion(mesh, uv);
    for (const Histogram& h :
         {angle_distortion_histogram(d, 30), area_distortion_histogram(d, 30)}) {
        EXPECT_EQ(h.total() + h.below + h.above + h.skipped, d.num_faces);
        EXPECT_GT(h.total(), d.num_faces * 9 / 10);  // p99 cuts off about 1%
    }
}

TEST(Plots, the_field_range_is_recomputed_only_when_the_field_or_its_range_changes) {
    auto values = std::make_shared<VectorXd>(VectorXd::LinSpaced(101, 0.0, 100.0));
    (*values)[50] = std::nan("");  // not counted, and not in the range
    FieldSettings f;
    f.range = RangeMode::Percentile;
    f.percentile = 2.0;
    FieldRangeCache cache;
    ASSERT_TRUE(update_field_range(cache, values, f));
    // Nearest rank over the 100 finite values 0..49, 51..100: ranks 2 and 97.
    EXPECT_EQ(cache.shown, (std::pair<double, double>{2.0, 98.0}));
    EXPECT_EQ(cache.lo, 0.0);
    EXPECT_EQ(cache.hi, 100.0);
    EXPECT_EQ(cache.finite, 100);
    EXPECT_FALSE(update_field_range(cache, values, f));  // same field, same settings
    f.range = RangeMode::Manual;
    f.min = -1;
    f.max = 5;
    ASSERT_TRUE(update_field_range(cache, values, f));
    EXPECT_EQ(cache.shown, (std::pair<double, double>{-1.0, 5.0}));
    // An equal field in a new array (a recomputation) is a new field.
    EXPECT_TRUE(update_field_range(cache, std::make_shared<VectorXd>(*values), f));
    EXPECT_FALSE(update_field_range(cache, nullptr, f));
}

TEST(Plots, distortion_histograms_are_recomputed_for_a_new_report_or_bin_count) {
    auto report = std::make_shared<DistortionReport>();
    report->angle_distortion = VectorXd::Constant(4, 1.0);
    report->area_distortion = VectorXd::Constant(4, 1.0);
    DistortionHistograms cache;
    ASSERT_TRUE(update_distortion_histograms(cache, report, 10));
    EXPECT_EQ(cache.angle.counts.size(), 10u);
    EXPECT_EQ(cache.angle.total(), 4);
    EXPECT_EQ(cache.area.total(), 4);
    EXPECT_FALSE(update_distortion_histograms(cache, report, 10));
    EXPECT_TRUE(update_distortion_histograms(cache, report, 20));
    EXPECT_EQ(cache.area.counts.size(), 20u);
    EXPECT_TRUE(
        update_distortion_histograms(cache, std::make_shared<DistortionReport>(*report), 20));
}

TEST(Plots, plot_frame_maps_samples_to_the_rectangle_and_back) {
    PlotFrame f;
    f.x0 = 10;
    f.x1 = 110;
    f.y0 = 20;
    f.y1 = 70;
    f.lo = -1;
    f.hi = 4;
    f.n = 11;
    EXPECT_DOUBLE_EQ(f.x(0), 10);
    EXPECT_DOUBLE_EQ(f.x(10), 110);
    EXPECT_DOUBLE_EQ(f.y(-1), 70);  // low values at the bottom
    EXPECT_DOUBLE_EQ(f.y(4), 20);
    for (int i = 0; i < f.n; ++i)
        EXPECT_EQ(f.nearest(f.x(i) + 4.0), i);
    EXPECT_EQ(f.nearest(-50), 0);
    EXPECT_EQ(f.nearest(500), 10);
}

TEST(Plots, log10_and_finite_range) {
    const std::vector<double> logs = log10_values({100, 0.001, 0, -1});
    EXPECT_DOUBLE_EQ(logs[0], 2);
    EXPECT_DOUBLE_EQ(logs[1], -3);
    EXPECT_TRUE(std::isnan(logs[2]));
    EXPECT_TRUE(std::isnan(logs[3]));
    EXPECT_EQ(finite_range(logs), (std::pair<double, double>{-3, 2}));
    EXPECT_EQ(finite_range({}), (std::pair<double, double>{0, 1}));
    EXPECT_EQ(finite_range({2, 2}), (std::pair<double, double>{1.5, 2.5}));
}

// ---- headless ImGui ---------------------------------------------------------------------------

namespace {

// An ImGui context without a backend; each frame() draws `body` in a fixed window like the
// editor's side panel.
class HeadlessImGui {
public:
    HeadlessImGui() { test::create_headless_imgui(1280, 900); }
    ~HeadlessImGui() { ImGui::DestroyContext(); }
    HeadlessImGui(const HeadlessImGui&) = delete;
    HeadlessImGui& operator=(const HeadlessImGui&) = delete;

    void frame(const std::function<void()>& body) {
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(330, 880));
        ImGui::Begin("Panels", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
        body();
        ImGui::End();
        ImGui::Render();
    }
    void mouse(float x, float y, bool down) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(x, y);
        io.MouseDown[0] = down;
    }
    //! Centre of the item with `id` (an ID in the window's root scope), found by hovering:
    //! what a person aiming the mouse at it would do.
    std::optional<ImVec2> find_item(ImGuiID id, const std::function<void()>& body) {
        for (float y = 4; y < 880; y += 5) {
            for (float x = 12; x < 330; x += 24) {
                mouse(x, y, false);
                frame(body);
                if (GImGui->HoveredId == id)
                    return ImVec2(x, y);
            }
        }
        return std::nullopt;
    }
    //! Presses and releases the left button at `at` (two frames).
    void click(ImVec2 at, const std::function<void()>& body) {
        mouse(at.x, at.y, true);
        frame(body);
        mouse(at.x, at.y, false);
        frame(body);
    }
};

using PanelFn = void (*)(const EditorView&, UiState&, UiActions&);

struct NamedPanel {
    const char* name;
    PanelFn draw;
};

const NamedPanel kPanels[] = {
    {"weights", weights_panel},   {"deformation", deformation_panel},
    {"membrane", membrane_panel}, {"parameterization", parameterization_panel},
    {"function", function_panel}, {"fields", fields_panel},
};

EditorView ui_panels_view_of(const Editor& editor) {
    EditorView view(editor);
    view.bbox_diagonal = 2.0;
    const Mesh* mesh = &editor.rest();
    view.geodesic_disk = [mesh](int v, double r) { return geodesic_region(*mesh, v, r).inside; };
    return view;
}

Command move_anchor(int vertex, const Vector3d& p) {
    return MoveAnchorCommand{.vertex = vertex, .position = to_point(p)};
}

// Documents in the states the panels must cope with, built by running commands on an Editor.
std::vector<std::pair<std::string, std::vector<Command>>> document_states(const Mesh& mesh) {
    const Vector3d moved = mesh.positions().row(40).transpose() + Vector3d(0.2, 0.1, 0);
    const std::vector<Command> drag = {add_anchor(0, AnchorKind::Fixed),
                                       add_anchor(40, AnchorKind::Handle), move_anchor(40, moved)};
    auto with = [&](std::vector<Command> extra) {
        std::vector<Command> c = drag;
        c.insert(c.end(), extra.begin(), extra.end());
        return c;
    };
    const Command paint = PaintFunctionCommand{.vertices = {1, 2, 3}, .value = 1.0};
    const Command paint0 = PaintFunctionCommand{.vertices = {100}, .value = 0.0};
    return {
        {"empty", {}},
        {"anchors", drag},
        {"arap", with({option_command({.method = DeformationMethod::Arap, .iterations = 5},
                                      DeformOptionId::Method),
                       move_anchor(40, moved * 1.1)})},
        {"roi", with({roi_set_command({0, 1, 2, 3, 40})})},
        {"not live", with({option_command({.live = false}, DeformOptionId::Live)})},
        {"mean curvature", {show_field_command({.kind = FieldKind::MeanCurvature})}},
        {"eigenvector", {show_field_command({.kind = FieldKind::Eigenvector, .eigen_index = 3})}},
        {"function", {paint, paint0, show_field_command({.kind = FieldKind::Function})}},
        {"raw function",
         {paint, show_field_command({.kind = FieldKind::Function, .interpolate = false})}},
        {"uv", {parameterize_command({}, 0), set_view_command(true, true)}},
        {"distortion",
         {parameterize_command({.parameterize_method = ParameterizationMethod::Lscm}, 5),
          show_field_command({.kind = FieldKind::Distortion, .range = RangeMode::Percentile})}},
        {"manual range",
         {show_field_command({.kind = FieldKind::NaiveCurvature,
                              .range = RangeMode::Manual,
                              .min = -1,
                              .max = 1})}},
        {"membrane", {membrane_command({.membrane_count = 20}, false)}},
    };
}

}  // namespace

TEST(UiSliders, a_drag_commits_one_value_on_release) {
    HeadlessImGui imgui;
    SliderDraft draft;
    const double document_value = 5.0;
    int commits = 0;
    double committed = 0;
    ImVec2 lo, hi;
    float width = 0;  // of the slider's frame (the label is to its right)
    auto body = [&] {
        width = ImGui::CalcItemWidth();
        if (slider_on_release("value", draft, document_value, 0.0, 10.0)) {
            ++commits;
            committed = draft.value;
        }
        lo = ImGui::GetItemRectMin();
        hi = ImGui::GetItemRectMax();
    };
    imgui.frame(body);
    const float y = 0.5f * (lo.y + hi.y);
    const float x0 = lo.x + 0.3f * width, x1 = lo.x + 0.8f * width;
    imgui.mouse(x0, y, true);
    imgui.frame(body);
    for (int i = 1; i <= 10; ++i) {
        imgui.mouse(x0 + (x1 - x0) * i / 10.0f, y, true);
        imgui.frame(body);
        EXPECT_TRUE(draft.active);
    }
    const double held = draft.value;
    EXPECT_EQ(commits, 0);  // nothing while the drag goes on
    imgui.mouse(x1, y, false);
    imgui.frame(body);
    imgui.frame(body);
    EXPECT_EQ(commits, 1);
    EXPECT_EQ(committed, held);
    EXPECT_NE(committed, document_value);
    EXPECT_FALSE(draft.active);
}

TEST(UiSliders, an_idle_slider_shows_the_document_value_and_commits_nothing) {
    HeadlessImGui imgui;
    SliderDraft draft;
    int commits = 0;
    for (double doc_value : {1.0, 2.0, 3.0}) {
        imgui.frame([&] {
            commits += slider_int_on_release("n", draft, static_cast<int>(doc_value), 1, 10);
            commits += input_on_release("x", draft, doc_value);
        });
    }
    EXPECT_EQ(commits, 0);
    EXPECT_FALSE(draft.active);
}

TEST(UiPanels, panels_draw_every_document_state_without_emitting_on_their_own) {
    const Mesh mesh = icosphere(2);
    for (const auto& [state, commands] : document_states(mesh)) {
        SCOPED_TRACE(state);
        Editor editor(mesh);
        for (const Command& c : commands)
            editor.execute(c);
        editor.finish();
        ASSERT_EQ(editor.take_error(), "");
        HeadlessImGui imgui;
        UiState ui;
        ui.selected_vertex = 40;
        const EditorView view = ui_panels_view_of(editor);
        for (const NamedPanel& p : kPanels) {
            SCOPED_TRACE(p.name);
            UiActions out;
            for (int f = 0; f < 3; ++f)
                imgui.frame([&] { p.draw(view, ui, out); });
            EXPECT_TRUE(out.commands.empty()) << ui_panels_json_of(out.commands.front()).dump();
        }
    }
}

TEST(UiPanels, random_clicks_only_emit_commands_the_editor_accepts) {
    // A monkey: random presses, drags and releases over each panel, every emitted command
    // executed on the editor (execute throws on a command it refuses).
    const Mesh mesh = icosphere(2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> x(0, 330), y(0, 880);
    int emitted = 0;
    std::set<std::string> types;
    for (const auto& [state, commands] : document_states(mesh)) {
        SCOPED_TRACE(state);
        Editor editor(mesh);
        for (const Command& c : commands)
            editor.execute(c);
        editor.finish();
        HeadlessImGui imgui;
        UiState ui;
        ui.selected_vertex = 7;
        const EditorView view = ui_panels_view_of(editor);
        for (const NamedPanel& p : kPanels) {
            SCOPED_TRACE(p.name);
            auto frame = [&](float mx, float my, bool down) {
                imgui.mouse(mx, my, down);
                UiActions out;
                imgui.frame([&] { p.draw(view, ui, out); });
                for (const Command& c : out.commands) {
                    EXPECT_NO_THROW(editor.execute(c)) << ui_panels_json_of(c).dump();
                    ++emitted;
                    types.insert(command_type(c));
                }
                // Waiting (not polling) keeps the run the same on a loaded machine.
                editor.finish();
            };
            for (int gesture = 0; gesture < 150; ++gesture) {
                // A click where the mouse is, or a drag from there to another point.
                const float x0 = x(rng), y0 = y(rng);
                frame(x0, y0, false);
                frame(x0, y0, true);
                if (rng() % 3 == 0) {
                    const float x1 = x(rng), y1 = y0 + y(rng) / 20;
                    for (int k = 1; k <= 4; ++k)
                        frame(x0 + (x1 - x0) * k / 4, y0 + (y1 - y0) * k / 4, true);
                    frame(x1, y1, false);
                } else {
                    frame(x0, y0, false);
                }
            }
            // A region can leave anchors out, which the solver refuses (and the panel warns
            // about), and a membrane over a few anchors can collapse faces, on which the shown
            // field (recomputed after it) is undefined: that is the editor reporting, not a
            // bad command. Nothing else may fail.
            const std::string error = editor.take_error();
            if (error.find("region") == std::string::npos &&
                error.find("zero area") == std::string::npos)
                EXPECT_EQ(error, "");
        }
    }
    EXPECT_GT(emitted, 100);
    EXPECT_GE(types.size(), 12u);  // of the 14 types these panels emit: the clicks reach them
}

TEST(UiPanels, the_dijkstra_roi_is_the_geodesic_disk_at_the_world_radius) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    HeadlessImGui imgui;
    UiState ui;
    ui.selected_vertex = 12;
    ui.panels.dijkstra_radius = 0.25;
    EditorView view = ui_panels_view_of(editor);
    view.bbox_diagonal = 4.0;
    std::vector<std::pair<int, double>> asked;
    view.geodesic_disk = [&](int v, double r) {
        asked.emplace_back(v, r);
        return std::vector<int>{12, 3, 5};
    };
    UiActions out;
    ImGuiID button = 0;
    auto body = [&] {
        deformation_panel(view, ui, out);
        button = ImGui::GetID("Set ROI from disk");
    };
    imgui.frame(body);
    const std::optional<ImVec2> where = imgui.find_item(button, body);
    ASSERT_TRUE(where);
    EXPECT_TRUE(out.commands.empty());
    EXPECT_TRUE(asked.empty());  // hovering computes nothing
    imgui.click(*where, body);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_panels_json_of(out.commands[0]), ui_panels_json_of(roi_set_command({12, 3, 5})));
    ASSERT_EQ(asked.size(), 1u);
    EXPECT_EQ(asked[0].first, 12);
    EXPECT_DOUBLE_EQ(asked[0].second, 1.0);  // 0.25 of a diagonal of 4
    Document doc = editor.document();
    accept(out.commands[0], doc, mesh);
    EXPECT_EQ(doc.roi, (std::vector<int>{3, 5, 12}));
}

TEST(UiPanels, clicking_the_spectrum_shows_that_eigenvector) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    // Index 1 is none of the samples clicked below (clicking the current one emits nothing).
    editor.execute(show_field_command({.kind = FieldKind::Eigenvector, .eigen_index = 1}));
    editor.finish();
    ASSERT_TRUE(editor.document().eigenvalues);
    const int n = static_cast<int>(editor.document().eigenvalues->size());
    ASSERT_GE(n, 10);
    HeadlessImGui imgui;
    UiState ui;
    const EditorView view = ui_panels_view_of(editor);
    UiActions out;
    ImGuiID plot = 0;
    auto body = [&] {
        fields_panel(view, ui, out);
        ImGui::PushID("spectrum");
        plot = ImGui::GetID("plot");
        ImGui::PopID();
    };
    imgui.frame(body);
    const std::optional<ImVec2> inside = imgui.find_item(plot, body);
    ASSERT_TRUE(inside);
    // The plot's extent along its row, by hovering pixel by pixel.
    float left = inside->x, right = inside->x;
    auto hovers = [&](float x) {
        imgui.mouse(x, inside->y, false);
        imgui.frame(body);
        return GImGui->HoveredId == plot;
    };
    while (hovers(left - 1))
        left -= 1;
    while (hovers(right + 1))
        right += 1;
    ASSERT_GT(right - left, 100);
    ASSERT_TRUE(out.commands.empty());

    const std::pair<float, int> clicks[] = {{left + 1, 0}, {right - 1, n - 1}};
    for (const auto& [x, index] : clicks) {
        out.commands.clear();
        imgui.click(ImVec2(x, inside->y), body);
        ASSERT_EQ(out.commands.size(), 1u);
        EXPECT_EQ(ui_panels_json_of(out.commands[0])["field"], "eigenvector");
        EXPECT_EQ(ui_panels_json_of(out.commands[0])["index"], index);
    }
    out.commands.clear();
    imgui.click(ImVec2(0.5f * (left + right), inside->y), body);
    ASSERT_EQ(out.commands.size(), 1u);
    const int index = ui_panels_json_of(out.commands[0])["index"].get<int>();
    EXPECT_NEAR(index, 0.5 * (n - 1), 1.0);
    editor.execute(out.commands[0]);
    editor.finish();
    EXPECT_EQ(editor.document().field.eigen_index, index);
}

// ---- stable layouts ---------------------------------------------------------------------------

namespace {

//! Where each hoverable item of `body` is: the first point (in scan order) at which ImGui
//! reports it hovered. Two documents whose panels differ only in state must give the same map
//! for the items they share, or a button moved under the cursor.
std::map<ImGuiID, std::pair<float, float>> ui_panels_item_map(HeadlessImGui& imgui,
                                                              const std::function<void()>& body) {
    std::map<ImGuiID, std::pair<float, float>> where;
    for (float y = 4; y < 880; y += 4) {
        for (float x = 12; x < 330; x += 20) {
            imgui.mouse(x, y, false);
            imgui.frame(body);
            if (const ImGuiID id = GImGui->HoveredId; id != 0)
                where.emplace(id, std::pair{x, y});
        }
    }
    return where;
}

}  // namespace

TEST(UiPanels, lines_that_depend_on_the_state_keep_their_place) {
    // Two documents a person moves between without touching these panels: Laplacian, no
    // region, the select tool, no field -- and ARAP with its iterations and energies, a region
    // that leaves an anchor out (the warning line), the brushes chosen, the raw function shown.
    // Every item both show must be at the same place.
    const Mesh mesh = icosphere(2);
    const Vector3d moved = mesh.positions().row(40).transpose() + Vector3d(0.2, 0.1, 0);
    Editor plain(mesh), busy(mesh);
    for (Editor* e : {&plain, &busy}) {
        e->execute(add_anchor(0, AnchorKind::Fixed));
        e->execute(add_anchor(40, AnchorKind::Handle));
        e->execute(move_anchor(40, moved));
    }
    busy.execute(option_command({.method = DeformationMethod::Arap, .iterations = 5},
                                DeformOptionId::Method));
    busy.execute(move_anchor(40, moved * 1.05));
    busy.finish();
    ASSERT_FALSE(busy.last_energies().empty());
    busy.execute(roi_set_command({0, 1, 2, 3, 12}));  // vertex 40 outside: the warning line
    busy.execute({{"type", "paint_function"}, {"vertices", {1, 2, 3}}, {"value", 1.0}});
    busy.execute(show_field_command({.kind = FieldKind::Function, .interpolate = false}));
    plain.finish();
    busy.finish();
    busy.take_error();  // the region refuses the handle: that is the state being shown

    struct Case {
        const char* name;
        std::function<void(const EditorView&, UiState&, UiActions&)> draw;
        Tool busy_tool;
    };
    const Case cases[] = {
        {"deformation and weights",
         [](const EditorView& v, UiState& ui, UiActions& out) {
             deformation_panel(v, ui, out);
             weights_panel(v, ui, out);
         },
         Tool::RoiBrush},
        {"function", function_panel, Tool::FunctionBrush},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        std::map<ImGuiID, std::pair<float, float>> maps[2];
        int k = 0;
        for (const Editor* e : {&plain, &busy}) {
            HeadlessImGui imgui;
            UiState ui;
            ui.selected_vertex = 40;
            ui.tools.tool = e == &busy ? c.busy_tool : Tool::Select;
            const EditorView view = ui_panels_view_of(*e);
            UiActions out;
            maps[k++] = ui_panels_item_map(imgui, [&] { c.draw(view, ui, out); });
        }
        int shared = 0;
        for (const auto& [id, at] : maps[0]) {
            const auto other = maps[1].find(id);
            if (other == maps[1].end())
                continue;
            ++shared;
            EXPECT_EQ(at, other->second) << "item " << id << " moved";
        }
        EXPECT_GE(shared, 5) << "the panels should share most of their items";
    }
}

// ---- unknown values ---------------------------------------------------------------------------

TEST(UnknownValues, their_colour_is_in_no_colormap) {
    // Far from every entry of every table (a channel distance a person tells at a glance), so
    // an unpainted vertex never reads as a colormap's end, as yellow did as viridis's maximum.
    const Rgba u = kUnknownValueColor;
    for (const auto& [m, name] : colormap_names()) {  // every colormap there is
        SCOPED_TRACE(std::string(name));
        double nearest = 1e9;
        for (const auto& e : colormap_table(m)) {
            const double d = std::max({std::abs(e[0] / 255.0 - u.r), std::abs(e[1] / 255.0 - u.g),
                                       std::abs(e[2] / 255.0 - u.b)});
            nearest = std::min(nearest, d);
        }
        EXPECT_GT(nearest, 0.35);
    }
}

TEST(UnknownValues, the_raw_function_shows_them_in_that_colour_with_a_legend_swatch) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    editor.execute({{"type", "paint_function"}, {"vertices", {1, 2, 3}}, {"value", 1.0}});
    editor.execute({{"type", "paint_function"}, {"vertices", {4}}, {"value", 0.0}});
    editor.execute(show_field_command({.kind = FieldKind::Function, .interpolate = false}));
    editor.finish();
    const ViewState v = document_view_state(editor.document());
    EXPECT_TRUE(v.legend_unknown);
    EXPECT_EQ(v.missing_color.r, kUnknownValueColor.r);
    EXPECT_EQ(v.missing_color.g, kUnknownValueColor.g);
    EXPECT_EQ(v.missing_color.b, kUnknownValueColor.b);
    // The export colours: the unknown vertices magenta, the painted ones the colormap's ends.
    const MatrixXd colors = shown_field_colors(editor.document());
    ASSERT_EQ(colors.rows(), mesh.num_vertices());
    EXPECT_EQ(colors.row(0), Eigen::RowVector3d(1.0, 0.0, 1.0));
    const Colormap map = editor.document().field.colormap;
    const auto hi = colormap_color(map, 1.0), lo = colormap_color(map, 0.0);
    EXPECT_NEAR(colors(1, 0), hi[0], 1e-6);
    EXPECT_NEAR(colors(4, 2), lo[2], 1e-6);

    editor.execute(show_field_command({.kind = FieldKind::Function, .interpolate = true}));
    editor.finish();
    EXPECT_FALSE(document_view_state(editor.document()).legend_unknown);
}
