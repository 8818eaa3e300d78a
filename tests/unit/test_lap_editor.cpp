// `lap mesh [options]` without -batch: the options become the editor's settings and starting
// commands, and an Editor given them computes what `lap -batch` computes.

#include <gtest/gtest.h>

#include "app/lap/lap_editor.h"
#include "app/lap/lap_options.h"
#include "engine/edit/editor.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/support.h"

namespace lapedit::lap {
namespace {

TEST(LapEditor, anchors_and_weights_become_settings_and_commands) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = bar(8);
    write_mesh(mesh, dir + "/bar.off");
    const LapOptions o =
        parse_lap_options({dir + "/bar.off", "-umbrella", "-anchor", "0", "0", "0", "0", "-anchor",
                           "5", "1", "2", "3", "-anchor_weight", "10"});
    const DeformSettings s = editor_settings(o);
    EXPECT_EQ(s.weights, Weights::Uniform);
    EXPECT_EQ(s.anchor_weight, 10.0);
    const std::vector<Command> commands = editor_commands(o, mesh);
    ASSERT_EQ(commands.size(), 2u);
    // The session form of what `lap` asks for (a recorded session holds these bytes).
    EXPECT_EQ(command_to_json(commands[1]).dump(),
              R"({"kind":"handle","position":[1.0,2.0,3.0],"type":"add_anchor","vertex":5})");
    Editor editor(mesh, s);
    for (const Command& c : commands)
        editor.execute(c);
    editor.finish();
    ASSERT_EQ(editor.document().anchors.size(), 2u);
    EXPECT_EQ(editor.document().anchors[1].target, Vector3d(1, 2, 3));
    // The editor's least-squares solve is the batch program's.
    EditingOptions opts;
    opts.weights.weights = Weights::Uniform;
    opts.anchor_weight = 10.0;
    MatrixXd targets(2, 3);
    targets << 0, 0, 0, 1, 2, 3;
    const MatrixXd expected = least_squares_editing(mesh, {0, 5}, targets, opts);
    EXPECT_LE((editor.display_positions() - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LapEditor, roi_function_and_display_options_become_commands_the_editor_accepts) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = grid(6, 6);
    write_mesh(mesh, dir + "/grid.off");
    VectorXd f = VectorXd::Constant(mesh.num_vertices(), std::nan(""));
    f[0] = 1;
    f[7] = 1;
    f[20] = -2;
    write_vertex_function(dir + "/f.txt", f);
    const LapOptions o = parse_lap_options(
        {dir + "/grid.off", "-input_function", dir + "/f.txt", "-drawReds", "-roi", "14", "0.3"});
    const std::vector<Command> commands = editor_commands(o, mesh);
    ASSERT_EQ(commands.size(), 4u);  // roi_set, paint_function -2 and 1, show_field
    EXPECT_EQ(command_to_json(commands[2]).dump(),
              R"({"type":"paint_function","value":1.0,"vertices":[0,7]})");
    EXPECT_EQ(command_to_json(commands.back()).dump(),
              R"({"colormap":"reds","field":"function","interpolate":true,"type":"show_field"})");
    Editor editor(mesh, editor_settings(o));
    for (const Command& c : commands)
        editor.execute(c);
    editor.finish();
    const Document& d = editor.document();
    EXPECT_EQ(d.roi, vertices_within(mesh, 14, 0.3));
    ASSERT_TRUE(d.function_values);
    EXPECT_EQ((*d.function_values)[7], 1.0);
    EXPECT_EQ((*d.function_values)[20], -2.0);
    EXPECT_TRUE(std::isnan((*d.function_values)[3]));
    EXPECT_EQ(d.field.kind, FieldKind::Function);
    EXPECT_EQ(d.field.colormap, Colormap::Reds);
    ASSERT_TRUE(d.field_values);  // the harmonic interpolation was computed
    EXPECT_NEAR((*d.field_values)[7], 1.0, 1e-9);
}

TEST(LapEditor, a_bad_function_file_is_an_error_naming_it) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = grid(3, 3);
    const std::string bad = test::write_temp_file("f.txt", "1\nabc\n");
    const LapOptions o = parse_lap_options({"m.off", "-input_function", bad});
    try {
        editor_commands(o, mesh);
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("f.txt"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace lapedit::lap
