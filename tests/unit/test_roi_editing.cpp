#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/roi_editing.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

RoiEditingOptions options_for(RoiHandleMode mode, Weights w = Weights::Cotangent) {
    RoiEditingOptions options;
    options.handle_mode = mode;
    options.weights.weights = w;
    return options;
}

MatrixXd roi_editing_rows_of(const MatrixXd& V, const std::vector<int>& ids) {
    MatrixXd R(ids.size(), V.cols());
    for (size_t i = 0; i < ids.size(); ++i)
        R.row(i) = V.row(ids[i]);
    return R;
}

// The document's least-squares problem written out densely over all #V unknowns, sharing
// nothing with the reduced local system under test: rows L_i V′ = δ_i for the rows that are
// kept, w·v′_h = w·t_h for soft handles, and v′ = v_rest (outside) or v′_h = t_h (hard
// handles) as heavily weighted rows would be, here exact: those unknowns are substituted.
MatrixXd dense_roi_solution(const Mesh& mesh, const std::vector<int>& roi,
                            const std::vector<int>& handles, const MatrixXd& T,
                            const RoiEditingOptions& options) {
    const int n = mesh.num_vertices();
    const bool keep = options.handle_mode == RoiHandleMode::KeepLaplacianRow;
    const Eigen::MatrixXd L = Eigen::MatrixXd(normalized_laplacian(mesh, options.weights));
    const Eigen::MatrixXd delta = L * mesh.positions();
    // Known positions: the outside at rest, hard handles at their targets.
    std::vector<char> in_roi(n, 0);
    for (const int v : roi)
        in_roi[v] = 1;
    Eigen::MatrixXd X = mesh.positions();
    std::vector<char> known(n, 0);
    for (int v = 0; v < n; ++v)
        known[v] = !in_roi[v];
    if (!keep) {
        for (size_t k = 0; k < handles.size(); ++k) {
            known[handles[k]] = 1;
            X.row(handles[k]) = T.row(k);
        }
    }
    std::vector<int> unknown, rows;
    for (int v = 0; v < n; ++v) {
        if (!known[v])
            unknown.push_back(v);
    }
    for (const int v : roi) {
        const bool is_handle = std::find(handles.begin(), handles.end(), v) != handles.end();
        if (keep || !is_handle)
            rows.push_back(v);
    }
    const int soft = keep ? static_cast<int>(handles.size()) : 0;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows.size() + soft, unknown.size());
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(rows.size() + soft, 3);
    for (size_t r = 0; r < rows.size(); ++r) {
        b.row(r) = delta.row(rows[r]);
        for (int v = 0; v < n; ++v) {
            if (known[v])
                b.row(r) -= L(rows[r], v) * X.row(v);
        }
        for (size_t u = 0; u < unknown.size(); ++u)
            A(r, u) = L(rows[r], unknown[u]);
    }
    for (int k = 0; k < soft; ++k) {
        const auto u = std::find(unknown.begin(), unknown.end(), handles[k]) - unknown.begin();
        A(rows.size() + k, u) = options.handle_weight;
        b.row(rows.size() + k) = options.handle_weight * T.row(k);
    }
    const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
    for (size_t u = 0; u < unknown.size(); ++u)
        X.row(unknown[u]) = x.row(u);
    return X;
}

MatrixXd shifted(const MatrixXd& V, const std::vector<int>& ids, const Eigen::RowVector3d& s) {
    return roi_editing_rows_of(V, ids).rowwise() + s;
}

std::vector<int> all_vertices(const Mesh& mesh) {
    std::vector<int> ids(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v)
        ids[v] = v;
    return ids;
}

std::string roi_editing_error_of(const Mesh& mesh, const std::vector<int>& roi,
                                 const std::vector<int>& handles,
                                 const RoiEditingOptions& options = {}) {
    RoiEditingData data;
    try {
        roi_editing_precompute(mesh, roi, handles, options, data);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

constexpr RoiHandleMode kModes[] = {RoiHandleMode::KeepLaplacianRow,
                                    RoiHandleMode::BoundaryCondition};

}  // namespace

TEST(RoiEditing, handles_at_their_rest_positions_leave_the_mesh_unchanged) {
    const Mesh mesh = icosphere(3);
    const std::vector<int> roi = vertices_within(mesh, 0, 0.9);
    const std::vector<int> handles{0, roi[roi.size() / 2]};
    for (const RoiHandleMode mode : kModes) {
        for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
            const MatrixXd X =
                roi_editing(mesh, roi, handles, roi_editing_rows_of(mesh.positions(), handles),
                            options_for(mode, w));
            EXPECT_LT((X - mesh.positions()).cwiseAbs().maxCoeff(), 1e-10)
                << to_string(mode) << " " << to_string(w);
        }
    }
}

TEST(RoiEditing, vertices_outside_the_roi_never_move) {
    const Mesh mesh = torus(40, 16);
    const std::vector<int> roi = vertices_within(mesh, 5, 0.8);
    ASSERT_LT(roi.size(), static_cast<size_t>(mesh.num_vertices()) / 2);
    std::vector<char> in(mesh.num_vertices(), 0);
    for (const int v : roi)
        in[v] = 1;
    for (const RoiHandleMode mode : kModes) {
        const MatrixXd X = roi_editing(mesh, roi, {5}, shifted(mesh.positions(), {5}, {0, 0, 0.5}),
                                       options_for(mode));
        int moved = 0;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (!in[v])
                ASSERT_EQ(X.row(v), mesh.positions().row(v)) << to_string(mode) << " " << v;
            else
                moved += (X.row(v) - mesh.positions().row(v)).norm() > 1e-3;
        }
        EXPECT_GT(moved, static_cast<int>(roi.size()) / 3) << to_string(mode);
    }
}

TEST(RoiEditing, both_modes_equal_a_dense_solution_of_the_same_least_squares_problem) {
    const Mesh mesh = icosphere(2);
    const std::vector<int> roi = vertices_within(mesh, 7, 0.9);
    ASSERT_GT(roi.size(), 20u);
    ASSERT_LT(roi.size(), 100u);
    const std::vector<int> handles{7, roi[3]};
    MatrixXd T = shifted(mesh.positions(), handles, {0.1, -0.2, 0.3});
    T.row(1) += Eigen::RowVector3d(0, 0.1, 0);
    for (const RoiHandleMode mode : kModes) {
        for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
            for (const double weight : {1.0, 1000.0}) {
                RoiEditingOptions options = options_for(mode, w);
                options.handle_weight = weight;
                const MatrixXd X = roi_editing(mesh, roi, handles, T, options);
                const MatrixXd Y = dense_roi_solution(mesh, roi, handles, T, options);
                EXPECT_LT((X - Y).cwiseAbs().maxCoeff(), 1e-9)
                    << to_string(mode) << " " << to_string(w) << " w = " << weight;
            }
        }
    }
}

TEST(RoiEditing, a_boundary_condition_handle_makes_a_spike_a_kept_row_a_smooth_bump) {
    // The second document's comparison. With the handle's row kept, the surface stays smooth
    // across the handle: its Laplacian coordinate is (nearly) preserved and its one-ring follows
    // it. As a bare boundary condition the handle is met exactly but pokes out of its one-ring.
    const Mesh mesh = icosphere(4);
    const int h = 0;
    const std::vector<int> roi = vertices_within(mesh, h, 0.7);
    const Eigen::RowVector3d shift = 0.3 * mesh.positions().row(h);  // outwards
    const MatrixXd T = shifted(mesh.positions(), {h}, shift);
    const MatrixXd A = roi_editing(mesh, roi, {h}, T, options_for(RoiHandleMode::KeepLaplacianRow));
    const MatrixXd B =
        roi_editing(mesh, roi, {h}, T, options_for(RoiHandleMode::BoundaryCondition));
    EXPECT_EQ(B.row(h), T.row(0));
    EXPECT_LT((A.row(h) - T.row(0)).norm(), 1e-3 * shift.norm());
    EXPECT_GT((A.row(h) - T.row(0)).norm(), 0.0);  // soft, not snapped

    const SparseMatrix L = normalized_laplacian(mesh);
    const MatrixXd delta = L * mesh.positions();
    const double change_a = (L * A - delta).row(h).norm();
    const double change_b = (L * B - delta).row(h).norm();
    EXPECT_LT(change_a, 0.2 * change_b) << change_a << " vs " << change_b;

    // How far the one-ring follows the handle, along the shift.
    auto follow = [&](const MatrixXd& X) {
        double sum = 0;
        for (const int u : mesh.topology().neighbors(h))
            sum += (X.row(u) - mesh.positions().row(u)).dot(shift) / shift.squaredNorm();
        return sum / mesh.topology().valence(h);
    };
    EXPECT_GT(follow(A), 0.9);
    EXPECT_LT(follow(B), follow(A) - 0.1) << follow(B) << " vs " << follow(A);
    // The two answers really differ over the ROI, not only at the handle.
    EXPECT_GT((A - B).rowwise().norm().maxCoeff(), 0.1 * shift.norm());
}

TEST(RoiEditing, the_whole_mesh_as_roi_is_least_squares_editing) {
    // Cross-method: with no outside vertex and the handles kept, the ROI problem is the seed's
    // least-squares editing with anchor weight w (anchors not snapped).
    const Mesh mesh = torus(30, 12);
    const std::vector<int> roi = all_vertices(mesh);
    for (const std::vector<int>& handles : {std::vector<int>{17}, std::vector<int>{0, 100, 250}}) {
        MatrixXd T = shifted(mesh.positions(), handles, {0.3, -0.1, 0.4});
        T.row(0) += Eigen::RowVector3d(0.2, 0, 0);
        const MatrixXd X = roi_editing(mesh, roi, handles, T);
        EditingOptions editing;
        editing.anchor_weight = 1000.0;
        editing.restore_anchors = false;
        const MatrixXd Y = least_squares_editing(mesh, handles, T, editing);
        EXPECT_LT((X - Y).cwiseAbs().maxCoeff(), 1e-8 * mesh.bounding_box_diagonal())
            << handles.size() << " handles";
        if (handles.size() == 1) {
            // One handle: the whole mesh translates (the seed's reconstruction).
            const MatrixXd moved =
                mesh.positions().rowwise() + (X.row(17) - mesh.positions().row(17));
            EXPECT_LT((X - moved).cwiseAbs().maxCoeff(), 1e-9);
        }
    }
    // The Poisson mode on the whole mesh: hard handles, every other row met exactly.
    const std::vector<int> handles{0, 100, 250};
    const MatrixXd T = shifted(mesh.positions(), handles, {0.3, -0.1, 0.4});
    const MatrixXd X =
        roi_editing(mesh, roi, handles, T, options_for(RoiHandleMode::BoundaryCondition));
    const MatrixXd residual = normalized_laplacian(mesh) * (X - mesh.positions());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (std::find(handles.begin(), handles.end(), v) == handles.end())
            EXPECT_LT(residual.row(v).norm(), 1e-10) << "vertex " << v;
    }
}

TEST(RoiEditing, precompute_then_many_solves_equals_one_shot) {
    const Mesh mesh = icosphere(3);
    const std::vector<int> roi = vertices_within(mesh, 40, 0.8);
    const std::vector<int> handles{40};
    for (const RoiHandleMode mode : kModes) {
        RoiEditingData data;
        roi_editing_precompute(mesh, roi, handles, options_for(mode), data);
        for (int k = 1; k <= 3; ++k) {
            const MatrixXd T = shifted(mesh.positions(), handles, {0.1 * k, 0, -0.05 * k});
            const MatrixXd once = roi_editing(mesh, roi, handles, T, options_for(mode));
            EXPECT_LT((roi_editing_solve(data, T) - once).cwiseAbs().maxCoeff(), 1e-14)
                << to_string(mode);
        }
    }
}

TEST(RoiEditing, factors_only_the_roi_of_a_large_mesh) {
    const Mesh mesh = icosphere(8);  // 655,362 vertices
    const int h = 1000;
    const std::vector<int> roi = vertices_within(mesh, h, 0.05);
    ASSERT_GT(roi.size(), 200u);
    const Region region = region_from_vertices(mesh, roi);
    for (const RoiHandleMode mode : kModes) {
        // Timed on the second round: the first one also pays for page faults of fresh buffers.
        for (int round = 0; round < 2; ++round) {
            RoiEditingData data;
            const auto t0 = std::chrono::steady_clock::now();
            roi_editing_precompute(mesh, roi, {h}, options_for(mode), data);
            const auto t1 = std::chrono::steady_clock::now();
            const MatrixXd X = roi_editing_solve(
                data, shifted(mesh.positions(), {h}, 0.02 * mesh.positions().row(h)));
            const auto t2 = std::chrono::steady_clock::now();
            const bool keep = mode == RoiHandleMode::KeepLaplacianRow;
            EXPECT_EQ(data.system.unknown.size(), keep ? roi.size() : roi.size() - 1);
            EXPECT_EQ(data.num_solved, static_cast<int>(data.system.unknown.size()));
            EXPECT_EQ(data.local_to_global.size(), roi.size() + region.ring.size());
            EXPECT_GT((X.row(h) - mesh.positions().row(h)).norm(), 0.01);
            if (round == 1) {
                std::printf(
                    "[ info ] %s: #V %d, ROI %zu, ring %zu: precompute %.1f ms, solve "
                    "%.2f ms\n",
                    to_string(mode), mesh.num_vertices(), roi.size(), region.ring.size(),
                    std::chrono::duration<double, std::milli>(t1 - t0).count(),
                    std::chrono::duration<double, std::milli>(t2 - t1).count());
            }
        }
    }
}

TEST(RoiEditing, moves_a_limb_of_a_real_mesh) {
    // The second document's use: drag a handle, only the ROI follows, smoothly.
    const Mesh mesh = read_mesh(test::cgal_mesh_path("armadillo.off"));
    const int h = 0;
    const double radius = 0.15 * mesh.bounding_box_diagonal();
    const std::vector<int> roi = vertices_within(mesh, h, radius);
    const Eigen::RowVector3d shift(0, 0, 0.05 * mesh.bounding_box_diagonal());
    const MatrixXd X = roi_editing(mesh, roi, {h}, shifted(mesh.positions(), {h}, shift));
    EXPECT_LT((X.row(h) - mesh.positions().row(h) - shift).norm(), 1e-3 * shift.norm());
    // Displacement fades from the handle: vertices near the ROI border move little.
    const VectorXd dist = dijkstra_distances(mesh, {h});
    for (const int v : roi) {
        const double moved = (X.row(v) - mesh.positions().row(v)).norm();
        EXPECT_LT(moved, 2.0 * shift.norm()) << "vertex " << v;
        if (dist[v] > 0.95 * radius)
            EXPECT_LT(moved, 0.3 * shift.norm()) << "vertex " << v;
    }
}

TEST(RoiEditing, rejects_bad_input_with_clear_messages) {
    const Mesh mesh = icosphere(2);
    const std::vector<int> roi = vertices_within(mesh, 0, 0.6);
    const int outside = [&] {
        for (int v = 0;; ++v) {
            if (!std::binary_search(roi.begin(), roi.end(), v))
                return v;
        }
    }();
    EXPECT_NE(roi_editing_error_of(mesh, {}, {}).find("region of interest is empty"),
              std::string::npos);
    EXPECT_NE(roi_editing_error_of(mesh, roi, {outside})
                  .find("handle vertex " + std::to_string(outside) +
                        " is not inside the region of interest"),
              std::string::npos);
    EXPECT_NE(roi_editing_error_of(mesh, roi, {0, 0}).find("vertex 0 is given as a handle twice"),
              std::string::npos);
    EXPECT_NE(roi_editing_error_of(mesh, {0, 999}, {0}).find("999"), std::string::npos);
    RoiEditingOptions bad;
    bad.handle_weight = 0;
    EXPECT_NE(roi_editing_error_of(mesh, roi, {0}, bad).find("handle weight"), std::string::npos);
    // The whole mesh without a handle: nothing fixes the translation.
    const std::string whole = roi_editing_error_of(mesh, all_vertices(mesh), {});
    EXPECT_NE(whole.find("roi_editing_precompute: the region of interest covers all of "
                         "connected component 0"),
              std::string::npos)
        << whole;
    EXPECT_EQ(roi_editing_error_of(mesh, all_vertices(mesh), {3}), "no error");
    EXPECT_EQ(roi_editing_error_of(mesh, roi, {}), "no error");  // held by its ring

    RoiEditingData data;
    roi_editing_precompute(mesh, roi, {0}, {}, data);
    EXPECT_THROW(roi_editing_solve(data, MatrixXd::Zero(2, 3)), InvalidInputException);
    EXPECT_THROW(roi_editing_solve(data, MatrixXd::Constant(1, 3, std::nan(""))),
                 InvalidInputException);
}

TEST(RoiEditing, a_roi_covering_one_of_two_components_needs_a_handle_there) {
    const Mesh a = icosphere(2), b = icosphere(1);
    MatrixXd V(a.num_vertices() + b.num_vertices(), 3);
    V << a.positions(), b.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(a.num_faces() + b.num_faces(), 3);
    F << a.faces(), b.faces().array() + a.num_vertices();
    const Mesh two(V, F);
    std::vector<int> roi = vertices_within(two, 0, 0.5);
    for (int v = a.num_vertices(); v < two.num_vertices(); ++v)
        roi.push_back(v);
    EXPECT_NE(roi_editing_error_of(two, roi, {0}).find("connected component 1"), std::string::npos);
    const int h = a.num_vertices() + 4;
    for (const RoiHandleMode mode : kModes) {
        const MatrixXd X =
            roi_editing(two, roi, {0, h}, shifted(V, {0, h}, {0, 0, 0.2}), options_for(mode));
        // The second component is held only by its handle: it translates rigidly.
        for (int v = a.num_vertices(); v < two.num_vertices(); ++v) {
            EXPECT_LT((X.row(v) - V.row(v) - Eigen::RowVector3d(0, 0, 0.2)).norm(), 1e-6)
                << to_string(mode) << " vertex " << v;
        }
    }
}

TEST(RoiEditing, isolated_vertices_in_the_roi) {
    const Mesh sphere = icosphere(2);
    MatrixXd V(sphere.num_vertices() + 2, 3);
    V << sphere.positions(), Eigen::RowVector3d(5, 5, 5), Eigen::RowVector3d(6, 6, 6);
    const Mesh mesh(V, sphere.faces());
    const int lonely = sphere.num_vertices(), handle = sphere.num_vertices() + 1;
    std::vector<int> roi = vertices_within(mesh, 0, 0.6);
    roi.push_back(lonely);
    roi.push_back(handle);
    for (const RoiHandleMode mode : kModes) {
        MatrixXd T(2, 3);
        T << mesh.positions().row(0) + Eigen::RowVector3d(0, 0, 0.1), Eigen::RowVector3d(7, 7, 7);
        const MatrixXd X = roi_editing(mesh, roi, {0, handle}, T, options_for(mode));
        EXPECT_EQ(X.row(lonely), V.row(lonely)) << to_string(mode);
        EXPECT_EQ(X.row(handle), T.row(1)) << to_string(mode);
    }
}

TEST(RoiEditing, roi_selection_by_radius_equals_thresholding_the_full_distance_field) {
    // vertices_within stops its Dijkstra at the radius (geodesic.cpp); it must select exactly the
    // vertices the full distance field puts within it.
    const Mesh mesh = read_mesh(test::cgal_mesh_path("armadillo.off"));
    const VectorXd dist = dijkstra_distances(mesh, {321});
    for (const double fraction : {0.01, 0.1, 0.3, 2.0}) {
        const double radius = fraction * mesh.bounding_box_diagonal();
        std::vector<int> expected;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (dist[v] <= radius)
                expected.push_back(v);
        }
        EXPECT_EQ(vertices_within(mesh, 321, radius), expected) << fraction;
    }
    EXPECT_THROW(vertices_within(mesh, -1, 1.0), InvalidInputException);
}
