// The Info panel's statistics against surfaces whose topology is known by construction (a
// torus has genus 1, a sphere 0, a grid one boundary loop, a Möbius strip is not orientable),
// and the panel drawn in a headless ImGui context for several editor states.
#include <cmath>
#include <cstdarg>
#include <numbers>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "engine/edit/editor.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/imgui_support.h"
#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {
namespace {

// Both meshes' vertices and faces in one mesh (disjoint components), `b` shifted by `offset`.
Mesh combine(const Mesh& a, const Mesh& b, const Vector3d& offset) {
    MatrixXd V(a.num_vertices() + b.num_vertices(), 3);
    V << a.positions(), b.positions().rowwise() + offset.transpose();
    MatrixXi F(a.num_faces() + b.num_faces(), 3);
    F << a.faces(), b.faces().array() + a.num_vertices();
    return Mesh(V, F);
}

// A band of n quads around a circle: a cylinder, or with a half twist a Möbius strip.
Mesh band(int n, bool twist) {
    MatrixXd V(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const double theta = 2 * std::numbers::pi * i / n;
        const double phi = twist ? theta / 2 : 0.0;
        for (int side = 0; side < 2; ++side) {
            const double s = side == 0 ? 0.3 : -0.3;
            V.row(2 * i + side) << (1 + s * std::cos(phi)) * std::cos(theta),
                (1 + s * std::cos(phi)) * std::sin(theta), s * std::sin(phi);
        }
    }
    MatrixXi F(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        int c = 2 * ((i + 1) % n) + 1, d = 2 * ((i + 1) % n);
        if (twist && i == n - 1)
            std::swap(c, d);  // the half turn: the top edge comes back as the bottom one
        F.row(2 * i) << a, b, c;
        F.row(2 * i + 1) << a, c, d;
    }
    return Mesh(V, F);
}

TEST(MeshStatistics, torus_has_genus_one) {
    const MeshStatistics s = mesh_statistics(torus(24, 12));
    EXPECT_EQ(s.vertices, 288);
    EXPECT_EQ(s.faces, 576);
    EXPECT_EQ(s.edges, 864);
    EXPECT_EQ(s.components, 1);
    EXPECT_EQ(s.boundary_loops, 0);
    EXPECT_EQ(s.euler_characteristic, 0);
    EXPECT_TRUE(s.orientable);
    EXPECT_TRUE(s.consistently_oriented);
    ASSERT_TRUE(s.genus);
    EXPECT_EQ(*s.genus, 1);
}

TEST(MeshStatistics, sphere_and_cube_have_genus_zero) {
    const MeshStatistics s = mesh_statistics(icosphere(2));
    EXPECT_EQ(s.vertices, 162);
    EXPECT_EQ(s.edges, 480);
    EXPECT_EQ(s.faces, 320);
    EXPECT_EQ(s.euler_characteristic, 2);
    ASSERT_TRUE(s.genus);
    EXPECT_EQ(*s.genus, 0);
    EXPECT_NEAR(s.bbox_max.maxCoeff(), 1.0, 1e-12);  // unit sphere: a vertex on each axis
    EXPECT_NEAR(s.bbox_min.minCoeff(), -1.0, 1e-12);

    const MeshStatistics c = mesh_statistics(cube(3));
    ASSERT_TRUE(c.genus);
    EXPECT_EQ(*c.genus, 0);
    EXPECT_EQ(c.boundary_loops, 0);
}

TEST(MeshStatistics, grid_is_a_disk_with_one_boundary_loop) {
    const MeshStatistics s = mesh_statistics(grid(4, 3));
    EXPECT_EQ(s.vertices, 20);
    EXPECT_EQ(s.faces, 24);
    EXPECT_EQ(s.edges, 4 * 4 + 3 * 5 + 12);  // horizontal, vertical, diagonals
    EXPECT_EQ(s.boundary_loops, 1);
    EXPECT_EQ(s.euler_characteristic, 1);
    ASSERT_TRUE(s.genus);
    EXPECT_EQ(*s.genus, 0);
}

TEST(MeshStatistics, disjoint_components_are_counted_each_with_its_genus) {
    const Mesh m = combine(torus(24, 12), icosphere(1), Vector3d(5, 0, 0));
    const MeshStatistics s = mesh_statistics(m);
    EXPECT_EQ(s.components, 2);
    EXPECT_EQ(s.euler_characteristic, 0 + 2);
    EXPECT_FALSE(s.genus);  // the formula assumes one connected surface
    ASSERT_EQ(s.per_component.size(), 2u);
    // Largest first: the torus (576 faces), then the sphere (80).
    EXPECT_EQ(s.per_component[0].faces, 576);
    EXPECT_EQ(s.per_component[0].vertices, 288);
    EXPECT_EQ(s.per_component[0].euler_characteristic, 0);
    EXPECT_EQ(s.per_component[0].genus, 1);
    EXPECT_EQ(s.per_component[1].faces, 80);
    EXPECT_EQ(s.per_component[1].vertices, 42);
    EXPECT_EQ(s.per_component[1].edges, 120);
    EXPECT_EQ(s.per_component[1].genus, 0);
}

TEST(MeshStatistics, isolated_vertices_are_counted_apart) {
    const Mesh g = grid(2, 2);
    MatrixXd V(g.num_vertices() + 1, 3);
    V << g.positions(), Eigen::RowVector3d(9, 9, 9);
    const MeshStatistics s = mesh_statistics(Mesh(V, g.faces()));
    EXPECT_EQ(s.vertices, 10);
    EXPECT_EQ(s.isolated_vertices, 1);
    EXPECT_EQ(s.components, 1);
    EXPECT_EQ(s.euler_characteristic, 1);
    EXPECT_EQ(s.genus, 0);
    EXPECT_DOUBLE_EQ(s.bbox_max.x(), 9.0);
}

TEST(MeshStatistics, moebius_strip_is_not_orientable_and_a_cylinder_is) {
    const MeshStatistics cylinder = mesh_statistics(band(12, false));
    EXPECT_EQ(cylinder.boundary_loops, 2);
    EXPECT_EQ(cylinder.euler_characteristic, 0);
    EXPECT_TRUE(cylinder.orientable);
    EXPECT_EQ(cylinder.genus, 0);

    const MeshStatistics moebius = mesh_statistics(band(12, true));
    EXPECT_EQ(moebius.non_manifold_edges, 0);
    EXPECT_EQ(moebius.boundary_loops, 1);  // one loop, twice as long
    EXPECT_EQ(moebius.euler_characteristic, 0);
    EXPECT_FALSE(moebius.orientable);
    EXPECT_FALSE(moebius.consistently_oriented);
    EXPECT_FALSE(moebius.genus);
}

TEST(MeshStatistics, a_flipped_face_is_inconsistent_but_orientable) {
    const Mesh g = grid(3, 3);
    MatrixXi F = g.faces();
    std::swap(F(4, 1), F(4, 2));
    const MeshStatistics s = mesh_statistics(Mesh(g.positions(), F));
    EXPECT_FALSE(s.consistently_oriented);
    EXPECT_TRUE(s.orientable);
    EXPECT_EQ(s.genus, 0);
    EXPECT_TRUE(mesh_statistics(g).consistently_oriented);
}

TEST(MeshStatistics, non_manifold_meshes_have_no_genus) {
    MatrixXd V(5, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    MatrixXi fin(3, 3);  // three triangles on the edge {0, 1}
    fin << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    const MeshStatistics s = mesh_statistics(Mesh(V, fin));
    EXPECT_EQ(s.non_manifold_edges, 1);
    EXPECT_FALSE(s.genus);
    ASSERT_EQ(s.per_component.size(), 1u);
    EXPECT_FALSE(s.per_component[0].manifold);

    MatrixXi bowtie(2, 3);  // two triangles meeting at vertex 0 only
    bowtie << 0, 1, 2, 0, 3, 4;
    const MeshStatistics b = mesh_statistics(Mesh(V, bowtie));
    EXPECT_EQ(b.non_manifold_vertices, 1);
    EXPECT_EQ(b.components, 1);
    EXPECT_FALSE(b.genus);
}

TEST(MeshStatistics, empty_mesh) {
    const MeshStatistics s = mesh_statistics(Mesh());
    EXPECT_EQ(s.vertices, 0);
    EXPECT_EQ(s.components, 0);
    EXPECT_FALSE(s.genus);
}

TEST(MeshStatistics, quick_statistics_agree_with_the_full_ones_on_oriented_meshes) {
    const Mesh meshes[] = {torus(24, 12), icosphere(2),
                           grid(4, 3),    band(12, false),
                           bar(6),        combine(torus(12, 6), icosphere(1), Vector3d(4, 0, 0))};
    for (const Mesh& m : meshes) {
        const MeshStatistics q = quick_statistics(m), f = mesh_statistics(m);
        EXPECT_FALSE(q.detailed);
        EXPECT_TRUE(f.detailed);
        EXPECT_EQ(q.vertices, f.vertices);
        EXPECT_EQ(q.edges, f.edges);
        EXPECT_EQ(q.faces, f.faces);
        EXPECT_EQ(q.components, f.components);
        EXPECT_EQ(q.boundary_loops, f.boundary_loops);
        EXPECT_EQ(q.euler_characteristic, f.euler_characteristic);
        EXPECT_EQ(q.genus, f.genus);
    }
    EXPECT_EQ(quick_statistics(torus(24, 12)).genus, 1);
    EXPECT_FALSE(quick_statistics(meshes[5]).genus);  // two components
}

TEST(MeshStatistics, cache_recomputes_only_for_another_mesh) {
    const Mesh a = torus(12, 6), b = icosphere(1);
    const Mesh a_copy = a;  // copies share the topology: the same mesh
    MeshStatisticsCache cache;
    const MeshStatistics* first = &cache.get(a);
    EXPECT_EQ(first->genus, 1);
    EXPECT_EQ(&cache.get(a_copy), first);
    EXPECT_EQ(cache.get(a_copy).genus, 1);
    EXPECT_EQ(cache.get(b).genus, 0);
    EXPECT_EQ(cache.get(b).vertices, 42);
}

// ---------------------------------------------------------------------------------------------

class InfoPanel : public ::testing::Test {
protected:
    void SetUp() override { test::create_headless_imgui(1280, 800); }
    void TearDown() override { ImGui::DestroyContext(); }

    // Draws the panel (open) a few frames; returns the height it took.
    float draw(const Editor& editor, bool details = false) {
        EditorView view(editor);
        view.mesh_path = "/m/shape.off";
        view.frame_ms = 16.7;
        UiState ui;
        UiActions out;
        float height = 0;
        for (int i = 0; i < 3; ++i) {
            ImGui::NewFrame();
            ImGui::SetNextWindowSize(ImVec2(330, 780));
            ImGui::Begin("Panels");
            if (details) {  // the node's open state, as a click would leave it
                ImGui::GetStateStorage()->SetInt(ImGui::GetID("Orientation and components"), 1);
            }
            const float top = ImGui::GetCursorPosY();
            info_panel(view, ui, out);
            height = ImGui::GetCursorPosY() - top;
            ImGui::End();
            std::vector<std::string> errors;
            ImGui::ErrorCheckEndFrameRecover(test::collect_imgui_error, &errors);
            for (const std::string& e : errors)
                ADD_FAILURE() << "ImGui: " << e;
            ImGui::Render();
        }
        EXPECT_TRUE(out.commands.empty());  // the Info panel only reads
        return height;
    }
};

std::string value_of(const std::vector<InfoRow>& rows, const std::string& name) {
    for (const InfoRow& r : rows) {
        if (r.name == name)
            return r.value;
    }
    return "(no row " + name + ")";
}

TEST(InfoRows, mesh_rows_state_the_genus_assumption_until_orientation_is_checked) {
    const Mesh t = torus(24, 12);
    const std::vector<InfoRow> quick = mesh_rows(quick_statistics(t), "/m/torus.off");
    EXPECT_EQ(quick.front(), (InfoRow{"Mesh", "torus.off"}));
    EXPECT_EQ(value_of(quick, "Vertices"), "288");
    EXPECT_EQ(value_of(quick, "Euler char. V-E+F"), "0");
    EXPECT_EQ(value_of(quick, "Genus"), "1 (if orientable)");
    const MeshStatistics full = mesh_statistics(t);
    EXPECT_EQ(value_of(mesh_rows(full, ""), "Genus"), "1");
    EXPECT_EQ(mesh_rows(full, "").front().name, "Vertices");  // no file, no row
    EXPECT_EQ(value_of(detail_rows(full), "Orientation"), "consistent");

    const MeshStatistics two =
        mesh_statistics(combine(torus(12, 6), icosphere(1), Vector3d(4, 0, 0)));
    EXPECT_EQ(value_of(mesh_rows(two, ""), "Genus"), "- (2 components)");
    const MeshStatistics moebius = mesh_statistics(band(12, true));
    EXPECT_EQ(value_of(detail_rows(moebius), "Genus"), "- (non-orientable)");
    EXPECT_EQ(value_of(detail_rows(moebius), "Orientation"), "non-orientable");
    EXPECT_EQ(value_of(detail_rows(moebius), "Boundary loops"), "1");
}

TEST(InfoRows, detail_rows_count_duplicate_faces) {
    MatrixXi F(3, 3);
    F << 0, 1, 2, 1, 3, 2, 2, 1, 0;  // the last is the first reversed
    const Mesh twice(MatrixXd::Random(4, 3), F);
    EXPECT_EQ(value_of(detail_rows(mesh_statistics(twice)), "Duplicate faces"), "1");
    EXPECT_EQ(value_of(detail_rows(mesh_statistics(torus(12, 6))), "Duplicate faces"), "0");
}

TEST(InfoRows, bounds_rows) {
    MatrixXd V(2, 3);
    V << -1, 0, 2, 3, 0.5, 2;
    const std::vector<InfoRow> rows = bounds_rows(V, 9.0);
    EXPECT_EQ(value_of(rows, "Bounds min"), "-1 0 2");
    EXPECT_EQ(value_of(rows, "Bounds max"), "3 0.5 2");
    EXPECT_EQ(value_of(rows, "Size"), "4 x 0.5 x 0");
    EXPECT_EQ(value_of(rows, "Diagonal"), "4.031 (rest 9)");
}

TEST(InfoRows, editing_rows_count_anchors_and_show_the_solver) {
    Editor editor(bar(8));
    EditorView view(editor);
    view.frame_ms = 20.0;
    const auto now = std::chrono::steady_clock::now();
    std::vector<InfoRow> rows = editing_rows(view, now);
    EXPECT_EQ(value_of(rows, "Anchors"), "0 (0 handles, 0 fixed)");
    EXPECT_EQ(value_of(rows, "Region of interest"), "whole mesh");
    EXPECT_EQ(value_of(rows, "Solver"), "idle");
    EXPECT_EQ(value_of(rows, "Last prepare"), "-");  // nothing solved yet
    EXPECT_EQ(value_of(rows, "Frame"), "20.0 ms (50 fps)");
    EXPECT_EQ(value_of(rows, "ARAP energy"), "(no row ARAP energy)");
    EXPECT_EQ(value_of(rows, "Problem"), "none");

    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 10}, {"kind", "handle"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 11}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", {0, 1, 2, 10, 11}}});
    // Tolerance 0: all three iterations run (the default tolerance stops this small ROI early).
    editor.execute(
        {{"type", "set_method"}, {"method", "arap"}, {"iterations", 3}, {"tolerance", 0}});
    editor.execute({{"type", "set_constraints"}, {"hard", true}});
    editor.execute({{"type", "move_anchor"}, {"vertex", 10}, {"position", {0.2, 0.1, 0.3}}});
    editor.finish();
    rows = editing_rows(view, now);
    EXPECT_EQ(value_of(rows, "Anchors"), "3 (2 handles, 1 fixed)");
    EXPECT_EQ(value_of(rows, "Region of interest"), "5 vertices");
    EXPECT_EQ(value_of(rows, "Method"), "arap, hard constraints");
    EXPECT_NE(value_of(rows, "ARAP energy").find("(3 iterations)"), std::string::npos)
        << value_of(rows, "ARAP energy");
    const std::string prepare = value_of(rows, "Last prepare");
    EXPECT_TRUE(prepare == "cached" || (prepare.ends_with(" ms") && prepare != "0.0 ms"))
        << prepare;
    EXPECT_TRUE(value_of(rows, "Last solve").ends_with(" ms"));
    EXPECT_EQ(value_of(rows, "Problem"), "none");
    // An ROI without the handles: the solve fails and the row says why.
    editor.execute({{"type", "roi_set"}, {"vertices", {3, 4, 5}}});
    editor.finish();
    rows = editing_rows(view, now);
    EXPECT_NE(value_of(rows, "Problem"), "none");
    EXPECT_EQ(value_of(rows, "Problem"), editor.problem());
}

TEST_F(InfoPanel, draws_for_several_editor_states) {
    Editor editor(bar(8));
    const float empty = draw(editor);
    EXPECT_GT(empty, 200.0f);

    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 10}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", {0, 1, 2, 10, 11}}});
    editor.execute({{"type", "set_method"}, {"method", "arap"}, {"iterations", 3}});
    editor.execute({{"type", "move_anchor"}, {"vertex", 10}, {"position", {0.2, 0.1, 0.3}}});
    draw(editor);  // possibly while the solve runs
    editor.finish();
    ASSERT_FALSE(editor.last_energies().empty());
    const float with_energy = draw(editor);
    EXPECT_GT(with_energy, empty);  // one more row: the ARAP energy
}

TEST_F(InfoPanel, lists_components_of_a_multi_component_mesh) {
    Editor editor(combine(torus(12, 6), icosphere(1), Vector3d(4, 0, 0)));
    const float closed = draw(editor);
    const float open = draw(editor, true);
    // Orientation, loops, genus, the caption and a table of two components.
    EXPECT_GT(open, closed + 5 * ImGui::GetTextLineHeight());
}

}  // namespace
}  // namespace lapedit::ui
