// What the editor reports about its state: the ROI check that counts groups, one problem per
// kind of work, a group made on a deformed shape, the signed mean curvature field.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/editor.h"
#include "engine/edit/groups.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/spectral.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

nlohmann::json edit_status_point(const Vector3d& p) {
    return nlohmann::json::array({p.x(), p.y(), p.z()});
}

std::vector<int> range(int from, int to) {
    std::vector<int> ids;
    for (int v = from; v < to; ++v)
        ids.push_back(v);
    return ids;
}

// ---- the ROI status counts the groups' vertices ----

TEST(RoiStatus, a_group_outside_the_region_counts_as_its_vertices) {
    Document doc;
    doc.roi = range(0, 10);
    Group g;
    g.id = 0;
    g.vertices = {40, 41, 42, 43, 44, 45};
    doc.groups.push_back(g);
    const AnchorsOutsideRoi out = anchors_outside_roi(doc);
    EXPECT_EQ(out.outside, 6);
    EXPECT_EQ(out.total, 6);
    EXPECT_EQ(out.first, 40);
    doc.anchors.push_back({5, Vector3d::Zero(), AnchorKind::Fixed});  // inside
    EXPECT_EQ(anchors_outside_roi(doc).outside, 6);
    EXPECT_EQ(anchors_outside_roi(doc).total, 7);
    doc.roi.clear();  // the whole mesh: nothing is outside
    EXPECT_EQ(anchors_outside_roi(doc).outside, 0);
}

TEST(RoiStatus, the_solve_fails_with_the_count_the_panel_shows) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    editor.execute({{"type", "add_group"}, {"vertices", range(100, 112)}, {"kind", "handle"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    editor.execute({{"type", "roi_set"}, {"vertices", range(0, 50)}});
    editor.finish();
    const AnchorsOutsideRoi out = anchors_outside_roi(editor.document());
    ASSERT_EQ(out.outside, 12);
    ASSERT_EQ(out.total, 13);
    const std::string problem = editor.problem(ProblemKind::Deformation);
    EXPECT_NE(problem.find("(12 of 13 anchors are)"), std::string::npos) << problem;
    EXPECT_NE(problem.find("vertex " + std::to_string(out.first)), std::string::npos) << problem;
}

// ---- one problem per kind of work ----

// Bi-Laplacian with the handle group outside the ROI: the deformation fails.
void fail_the_deformation(Editor& editor) {
    editor.execute({{"type", "set_method"}, {"method", "bilaplacian"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    editor.execute({{"type", "add_group"}, {"vertices", range(100, 106)}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", range(0, 60)}});
}

TEST(Problems, a_membrane_that_works_leaves_the_failed_deformation_standing) {
    const Mesh mesh = icosphere(3);
    for (const bool hurried : {false, true}) {
        Editor editor(mesh);
        fail_the_deformation(editor);
        if (!hurried)
            editor.finish();
        editor.execute({{"type", "membrane"}});  // fixes the anchors
        editor.finish();
        EXPECT_EQ(editor.problem(ProblemKind::Membrane), "") << hurried;
        const std::string problem = editor.problem(ProblemKind::Deformation);
        EXPECT_NE(problem.find("outside the region of interest"), std::string::npos)
            << hurried << ": " << problem;
        EXPECT_EQ(editor.problem(), problem);
        // A parameterization and a field that work leave it too.
        editor.execute({{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 7}});
        editor.execute({{"type", "show_field"}, {"field", "mean_curvature"}});
        editor.finish();
        EXPECT_EQ(editor.problem(ProblemKind::Deformation), problem) << hurried;
        // Its own next success clears it.
        editor.execute({{"type", "clear_roi"}});
        editor.finish();
        EXPECT_EQ(editor.problem(ProblemKind::Deformation), "") << hurried;
        EXPECT_EQ(editor.problem(), "") << hurried;
    }
}

TEST(Problems, a_failed_field_and_a_failed_deformation_are_kept_apart) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    fail_the_deformation(editor);
    SpectralBudget tiny;
    tiny.max_bytes = 1;  // refused before it starts
    editor.set_spectral_budget(tiny);
    editor.execute({{"type", "show_field"}, {"field", "eigenvector"}, {"index", 3}});
    editor.finish();
    const std::string deformation = editor.problem(ProblemKind::Deformation);
    const std::string field = editor.problem(ProblemKind::Field);
    EXPECT_NE(deformation.find("outside the region of interest"), std::string::npos);
    ASSERT_NE(field, "");
    EXPECT_NE(field, deformation);
    EXPECT_EQ(editor.problem(), deformation);  // in ProblemKind order
    editor.execute({{"type", "show_field"}, {"field", "mean_curvature"}});
    editor.finish();
    EXPECT_EQ(editor.problem(ProblemKind::Field), "");
    EXPECT_EQ(editor.problem(ProblemKind::Deformation), deformation);
    // Undo brings the state with both problems back.
    ASSERT_TRUE(editor.undo());
    EXPECT_EQ(editor.problem(ProblemKind::Field), field);
    EXPECT_EQ(editor.problem(ProblemKind::Deformation), deformation);
}

// ---- a group made on a deformed shape keeps the shape still ----

// The bar bent by a fixed group at one end and a handle group moved at the other.
struct EditStatusBentBar {
    Mesh mesh = bar(16);
    std::vector<int> low, high, middle;
    EditStatusBentBar() {
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const double z = mesh.positions()(v, 2);
            if (z < 0.3)
                low.push_back(v);
            else if (z > 3.7)
                high.push_back(v);
            else if (z > 1.8 && z < 2.3)
                middle.push_back(v);
        }
    }
};

MatrixXd shown(const Editor& editor) {
    return editor.display_positions();
}

TEST(GroupOnDeformedShape, fit_affine_is_exact_on_an_affine_image_and_near_identity_otherwise) {
    const Mesh m = icosphere(2);
    const std::vector<int> ids = range(0, 40);
    Affine34d a;
    a << 1.1, 0.2, 0, 0.5, -0.1, 0.9, 0.3, -1, 0, 0.1, 1.2, 2;
    MatrixXd X = m.positions();
    for (int v = 0; v < X.rows(); ++v)
        X.row(v) = apply_affine(a, Vector3d(m.positions().row(v))).transpose();
    EXPECT_LT((fit_affine(m.positions(), X, ids) - a).cwiseAbs().maxCoeff(), 1e-12);
    // Two vertices only translated: the fit is that translation, A stays the identity.
    MatrixXd Y = m.positions();
    Y.row(3) += Eigen::RowVector3d(0.1, 0.2, 0.3);
    Y.row(8) += Eigen::RowVector3d(0.1, 0.2, 0.3);
    const Affine34d t = fit_affine(m.positions(), Y, {3, 8});
    EXPECT_LT((t.leftCols<3>() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((t.col(3) - Vector3d(0.1, 0.2, 0.3)).norm(), 1e-12);
}

TEST(GroupOnDeformedShape, a_translated_shape_does_not_move_when_a_group_is_made) {
    const EditStatusBentBar b;
    Editor editor(b.mesh);
    // Every constraint moved by the same translation: the solution is the translated mesh.
    editor.execute({{"type", "add_group"}, {"vertices", b.low}, {"kind", "fixed"}});
    editor.execute({{"type", "add_group"}, {"vertices", b.high}, {"kind", "handle"}});
    for (const int g : {0, 1}) {
        editor.execute({{"type", "transform_group"},
                        {"group", g},
                        {"translate", edit_status_point({0.4, -0.2, 0.7})}});
    }
    editor.finish();
    const MatrixXd before = shown(editor);
    ASSERT_GT((before - b.mesh.positions()).cwiseAbs().maxCoeff(), 0.5);
    editor.execute({{"type", "add_group"}, {"vertices", b.middle}, {"kind", "handle"}});
    EXPECT_NE(editor.take_message().find("its rest is the rest pose"), std::string::npos);
    editor.finish();
    EXPECT_LT((shown(editor) - before).cwiseAbs().maxCoeff(), 1e-9);
    // The map it started with is recorded, so the session replays to the same bits.
    const std::vector<CommandJson> commands = editor.commands();
    ASSERT_TRUE(commands.back().contains("matrix")) << commands.back();
    Editor replayed(b.mesh);
    for (const CommandJson& c : commands) {
        replayed.execute(c);
        replayed.finish();
    }
    EXPECT_EQ(shown(replayed), shown(editor));
}

TEST(GroupOnDeformedShape, a_bent_shape_barely_moves_where_the_identity_would_snap_it_back) {
    const EditStatusBentBar b;
    Editor editor(b.mesh);
    editor.execute({{"type", "add_group"}, {"vertices", b.low}, {"kind", "fixed"}});
    editor.execute({{"type", "add_group"}, {"vertices", b.high}, {"kind", "handle"}});
    editor.execute({{"type", "transform_group"},
                    {"group", 1},
                    {"translate", edit_status_point({1.0, 0.0, 0.0})}});
    editor.finish();
    const MatrixXd before = shown(editor);
    const double bend = (before - b.mesh.positions()).cwiseAbs().maxCoeff();
    ASSERT_GT(bend, 0.5);
    // The middle of a bent bar is close to, not exactly, an affine image of its rest.
    editor.execute({{"type", "add_group"}, {"vertices", b.middle}, {"kind", "handle"}});
    editor.finish();
    const double moved = (shown(editor) - before).cwiseAbs().maxCoeff();
    // What the identity (the old start) does: the middle pulled back to its rest.
    Editor snapped(b.mesh);
    for (CommandJson c : editor.commands()) {
        if (c["type"] == "add_group" && c.contains("matrix"))
            c["matrix"] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
        snapped.execute(c);
        snapped.finish();
    }
    const double jump = (shown(snapped) - before).cwiseAbs().maxCoeff();
    EXPECT_GT(jump, 0.1 * bend);
    EXPECT_LT(moved, 0.05 * jump) << "moved " << moved << ", the identity " << jump;
    std::printf(
        "bent bar (bend %.3f): a group at the fit moves the mesh %.2e, at the identity "
        "%.3f\n",
        bend, moved, jump);
}

TEST(GroupOnDeformedShape, on_the_rest_pose_the_group_starts_at_the_identity_and_records_none) {
    const EditStatusBentBar b;
    Editor editor(b.mesh);
    editor.execute({{"type", "add_group"}, {"vertices", b.low}, {"kind", "fixed"}});
    editor.finish();
    EXPECT_FALSE(editor.commands().back().contains("matrix"));
    EXPECT_EQ(editor.take_message(), "");
    EXPECT_EQ(editor.document().groups.back().affine, Affine34d::Identity());
}

// ---- the signed mean curvature field ----

VectorXd field_of(const Mesh& mesh, const char* kind, Colormap* colormap = nullptr) {
    Editor editor(mesh);
    editor.execute({{"type", "show_field"}, {"field", kind}});
    editor.finish();
    if (colormap)
        *colormap = editor.document().field.colormap;
    EXPECT_TRUE(editor.document().field_values);
    return editor.document().field_values ? *editor.document().field_values : VectorXd();
}

TEST(SignedCurvatureField, a_sphere_has_one_sign_and_one_over_its_radius) {
    const double r = 2.5;
    Colormap colormap = Colormap::Viridis;
    const VectorXd h = field_of(icosphere(4, r), "signed_mean_curvature", &colormap);
    ASSERT_GT(h.size(), 0);
    EXPECT_GT(h.minCoeff(), 0.0);
    EXPECT_NEAR(h.minCoeff(), 1 / r, 0.02 / r);
    EXPECT_NEAR(h.maxCoeff(), 1 / r, 0.02 / r);
    EXPECT_EQ(colormap, Colormap::Coolwarm);  // diverging by default
    // The unsigned field keeps the colormap it had.
    Colormap unsigned_map = Colormap::Coolwarm;
    field_of(icosphere(2), "mean_curvature", &unsigned_map);
    EXPECT_EQ(unsigned_map, Colormap::Viridis);
}

TEST(SignedCurvatureField, a_torus_has_both_signs_and_the_unsigned_field_is_its_size) {
    const Mesh t = torus(64, 32, 1.0, 0.6);
    const VectorXd h = field_of(t, "signed_mean_curvature");
    const VectorXd u = field_of(t, "mean_curvature");
    ASSERT_EQ(h.size(), u.size());
    EXPECT_GT(h.maxCoeff(), 0.5);   // outside: convex
    EXPECT_LT(h.minCoeff(), -0.2);  // the inner ring: a saddle with negative H
    EXPECT_LT((h.cwiseAbs() - u).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SignedCurvatureField, a_named_colormap_wins_and_the_name_round_trips) {
    const Mesh m = icosphere(2);
    Editor editor(m);
    editor.execute(
        {{"type", "show_field"}, {"field", "signed_mean_curvature"}, {"colormap", "viridis"}});
    EXPECT_EQ(editor.document().field.colormap, Colormap::Viridis);
    EXPECT_EQ(parse_field_kind("signed_mean_curvature"), FieldKind::SignedMeanCurvature);
    EXPECT_STREQ(to_string(FieldKind::SignedMeanCurvature), "signed_mean_curvature");
}

// ---- function-brush strokes show as they are painted ----

TEST(FunctionStrokes, a_stroke_shows_its_values_whatever_field_was_shown) {
    const Mesh mesh = icosphere(2);
    for (const char* before : {"none", "mean_curvature"}) {
        Editor editor(mesh);
        editor.execute({{"type", "show_field"}, {"field", before}});
        editor.execute({{"type", "paint_function"}, {"vertices", {3, 4, 5}}, {"value", 0.75}});
        editor.finish();
        const Document& doc = editor.document();
        EXPECT_EQ(doc.field.kind, FieldKind::Function) << before;
        EXPECT_FALSE(doc.field.interpolate) << before;
        ASSERT_TRUE(doc.field_values) << before;
        EXPECT_EQ((*doc.field_values)[4], 0.75);
        EXPECT_TRUE(std::isnan((*doc.field_values)[20]));  // not painted: shown as unknown
    }
    // The interpolation, once asked for, stays through the next strokes.
    Editor editor(mesh);
    editor.execute({{"type", "paint_function"}, {"vertices", {3}}, {"value", 1.0}});
    editor.execute({{"type", "paint_function"}, {"vertices", {30}}, {"value", 0.0}});
    editor.execute({{"type", "show_field"}, {"field", "function"}, {"interpolate", true}});
    editor.execute({{"type", "paint_function"}, {"vertices", {60}}, {"value", 0.5}});
    editor.finish();
    EXPECT_TRUE(editor.document().field.interpolate);
    ASSERT_TRUE(editor.document().field_values);
    EXPECT_TRUE(editor.document().field_values->allFinite());
}

// ---- PLY vertex colours ----

TEST(PlyColors, vertex_colours_are_read_and_written_back) {
    const std::string path = test::write_temp_file("coloured.ply",
                                                   "ply\nformat ascii 1.0\n"
                                                   "element vertex 4\n"
                                                   "property float x\nproperty float y\n"
                                                   "property float z\n"
                                                   "property uchar red\nproperty uchar green\n"
                                                   "property uchar blue\nproperty uchar alpha\n"
                                                   "element face 2\n"
                                                   "property list uchar int vertex_indices\n"
                                                   "end_header\n"
                                                   "0 0 0 255 0 0 255\n"
                                                   "1 0 0 0 255 0 255\n"
                                                   "1 1 0 0 0 255 255\n"
                                                   "0 1 0 51 102 153 255\n"
                                                   "3 0 1 2\n3 0 2 3\n");
    ReadAttributes read;
    const Mesh mesh = read_mesh(path, read);
    ASSERT_EQ(read.colors.rows(), 4);
    MatrixXd expected(4, 3);
    expected << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2, 0.4, 0.6;
    EXPECT_LT((read.colors - expected).cwiseAbs().maxCoeff(), 1e-15);
    // Written back with the mesh, they read as the same bytes.
    const std::string out = test::temp_dir() + "/back.ply";
    MeshAttributes attributes;
    attributes.colors = &read.colors;
    write_mesh(mesh, out, attributes);
    ReadAttributes again;
    const Mesh back = read_mesh(out, again);
    EXPECT_EQ(back.positions(), mesh.positions());
    EXPECT_EQ(again.colors, read.colors);
    // A file without colours gives none; the plain reader ignores them.
    ReadAttributes none;
    read_mesh(test::write_temp_file("plain.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
              none);
    EXPECT_EQ(none.colors.rows(), 0);
    EXPECT_EQ(read_mesh(path).num_vertices(), 4);
}

}  // namespace
}  // namespace lapedit
