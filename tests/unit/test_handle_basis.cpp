#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/handle_basis.h"
#include "engine/geometry/mesh/shapes.h"

using namespace lapedit;

namespace {

// A sphere with irregular triangles, so cotangent weights differ from vertex to vertex.
Mesh jittered_sphere(int subdivisions) {
    const Mesh sphere = icosphere(subdivisions);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MatrixXd V = sphere.positions();
    const double h = 0.2 * sphere.mean_edge_length();
    for (int i = 0; i < V.rows(); ++i)
        V.row(i) += h * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    return Mesh(V, sphere.faces());
}

MatrixXd rows_of(const MatrixXd& V, const std::vector<int>& ids) {
    MatrixXd R(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        R.row(i) = V.row(ids[i]);
    return R;
}

double relative_difference(const MatrixXd& a, const MatrixXd& b) {
    return (a - b).norm() / b.norm();
}

// A 3×4 affine map: a rotation about an oblique axis, a non-uniform scale and a shift.
Matrix34d some_affine_map() {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    Matrix34d M;
    M.leftCols<3>() = R * Eigen::Vector3d(1.1, 0.9, 1.2).asDiagonal();
    M.col(3) = Eigen::Vector3d(0.2, -0.1, 0.3);
    return M;
}

// Targets of a frame: the anchors of the single blocks moved at random, those of the affine
// blocks where their maps send them, all others (fixed anchors) at `fixed`.
MatrixXd frame_targets(const MatrixXd& fixed, const std::vector<BasisBlock>& blocks,
                       const std::vector<Matrix34d>& maps, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    MatrixXd T = fixed;
    for (size_t b = 0; b < blocks.size(); ++b) {
        const BasisBlock& block = blocks[b];
        if (!block.affine()) {
            T.row(block.anchors[0]) += Eigen::RowVector3d(u(rng), u(rng), u(rng));
            continue;
        }
        for (size_t j = 0; j < block.anchors.size(); ++j) {
            const Eigen::Vector3d p = block.rest.row(j).transpose();
            T.row(block.anchors[j]) = (maps[b] * p.homogeneous()).transpose();
        }
    }
    return T;
}

// The anchors of every test: 6 spread over the sphere; 0 and 1 stay fixed, 2 and 3 are single
// handles, 4 and 5 one affine region with their rest positions.
struct HandleBasisControls {
    std::vector<int> ids;
    std::vector<BasisBlock> blocks;
    std::vector<Matrix34d> maps;
};

HandleBasisControls controls(const Mesh& mesh, const std::vector<int>& ids) {
    HandleBasisControls c;
    c.ids = ids;
    c.blocks = {single_handle_block(2), single_handle_block(3),
                affine_region_block({4, 5}, rows_of(mesh.positions(), {ids[4], ids[5]}))};
    c.maps = {Matrix34d::Zero(), Matrix34d::Zero(), some_affine_map()};
    return c;
}

template <class Data, class Solve>
void expect_basis_matches_solve(const Data& data, const Mesh& mesh, const HandleBasisControls& c,
                                Solve solve) {
    HandleBasis basis;
    ASSERT_TRUE(handle_basis_precompute(data, c.blocks, basis));
    EXPECT_EQ(basis.columns(), 1 + 1 + 4);
    const MatrixXd rest = rows_of(mesh.positions(), c.ids);
    handle_basis_set_offset(basis, solve(handle_basis_masked_targets(basis, rest)), rest);
    for (unsigned seed = 1; seed <= 3; ++seed) {
        const MatrixXd T = frame_targets(rest, c.blocks, c.maps, seed);
        ASSERT_TRUE(handle_basis_offset_current(basis, T));
        const MatrixXd X = handle_basis_solve(basis, handle_basis_coefficients(basis, T, c.maps));
        const MatrixXd direct = solve(T);
        EXPECT_LE(relative_difference(X, direct), 1e-10) << "seed " << seed;
        // The frame actually moved the surface (not a test of the rest pose against itself).
        EXPECT_GT((direct - mesh.positions()).norm(), 1e-3);
    }
}

const std::vector<int> kAnchors = {0, 40, 100, 250, 300, 301};

}  // namespace

TEST(HandleBasis, least_squares_matches_the_solve) {
    const Mesh mesh = jittered_sphere(3);
    const HandleBasisControls c = controls(mesh, kAnchors);
    for (const bool restore : {true, false}) {
        EditingOptions o;
        o.restore_anchors = restore;
        o.anchor_weight = 2.0;
        LeastSquaresEditingData data;
        least_squares_editing_precompute(mesh, c.ids, o, data);
        expect_basis_matches_solve(
            data, mesh, c, [&](const MatrixXd& T) { return least_squares_editing_solve(data, T); });
    }
}

TEST(HandleBasis, hard_constraints_match_the_solve) {
    const Mesh mesh = jittered_sphere(3);
    const HandleBasisControls c = controls(mesh, kAnchors);
    HardEditingData data;
    hard_editing_precompute(mesh, c.ids, {}, data);
    expect_basis_matches_solve(data, mesh, c,
                               [&](const MatrixXd& T) { return hard_editing_solve(data, T); });
}

TEST(HandleBasis, bilaplacian_matches_the_solve_with_and_without_roi) {
    const Mesh mesh = jittered_sphere(3);
    const HandleBasisControls c = controls(mesh, kAnchors);
    BilaplacianData whole;
    bilaplacian_precompute(mesh, c.ids, {}, {}, whole);
    expect_basis_matches_solve(whole, mesh, c,
                               [&](const MatrixXd& T) { return bilaplacian_solve(whole, T); });
    // A ROI: all but a cap around +z, every anchor inside it.
    std::vector<int> roi;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (mesh.positions()(v, 2) < 0.9)
            roi.push_back(v);
    }
    for (const int id : c.ids)
        ASSERT_LT(mesh.positions()(id, 2), 0.9) << "anchor " << id << " inside the ROI";
    BilaplacianData local;
    bilaplacian_precompute(mesh, c.ids, roi, {}, local);
    expect_basis_matches_solve(local, mesh, c,
                               [&](const MatrixXd& T) { return bilaplacian_solve(local, T); });
}

TEST(HandleBasis, roi_editing_matches_the_solve_in_both_handle_modes) {
    const Mesh mesh = jittered_sphere(3);
    const HandleBasisControls c = controls(mesh, kAnchors);
    std::vector<int> roi;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (mesh.positions()(v, 2) < 0.9)  // all but a cap: the cap's vertices are held
            roi.push_back(v);
    }
    for (const int id : c.ids)
        ASSERT_LT(mesh.positions()(id, 2), 0.9) << "anchor " << id << " inside the ROI";
    for (const RoiHandleMode mode :
         {RoiHandleMode::KeepLaplacianRow, RoiHandleMode::BoundaryCondition}) {
        RoiEditingOptions o;
        o.handle_mode = mode;
        RoiEditingData data;
        roi_editing_precompute(mesh, roi, c.ids, o, data);
        expect_basis_matches_solve(data, mesh, c,
                                   [&](const MatrixXd& T) { return roi_editing_solve(data, T); });
    }
}

TEST(HandleBasis, hard_anchors_land_exactly_and_fixed_ones_stay) {
    const Mesh mesh = jittered_sphere(2);
    const HandleBasisControls c = controls(mesh, {0, 10, 20, 30, 40, 41});
    HardEditingData data;
    hard_editing_precompute(mesh, c.ids, {}, data);
    HandleBasis basis;
    ASSERT_TRUE(handle_basis_precompute(data, c.blocks, basis));
    const MatrixXd rest = rows_of(mesh.positions(), c.ids);
    handle_basis_set_offset(
        basis, hard_editing_solve(data, handle_basis_masked_targets(basis, rest)), rest);
    const MatrixXd T = frame_targets(rest, c.blocks, c.maps, 5);
    const MatrixXd X = handle_basis_solve(basis, handle_basis_coefficients(basis, T, c.maps));
    for (int i = 0; i < 4; ++i)  // fixed and single handles: bitwise
        EXPECT_EQ(X.row(c.ids[i]), T.row(i)) << "anchor " << i;
    for (int i = 4; i < 6; ++i)  // the region's: the map applied in another order
        EXPECT_LE((X.row(c.ids[i]) - T.row(i)).norm(), 1e-14) << "anchor " << i;
}

TEST(HandleBasis, a_moved_fixed_anchor_makes_the_offset_stale) {
    const Mesh mesh = jittered_sphere(2);
    const HandleBasisControls c = controls(mesh, {0, 10, 20, 30, 40, 41});
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, c.ids, {}, data);
    HandleBasis basis;
    ASSERT_TRUE(handle_basis_precompute(data, c.blocks, basis));
    MatrixXd T = rows_of(mesh.positions(), c.ids);
    EXPECT_FALSE(handle_basis_offset_current(basis, T)) << "no offset yet";
    handle_basis_set_offset(
        basis, least_squares_editing_solve(data, handle_basis_masked_targets(basis, T)), T);
    EXPECT_TRUE(handle_basis_offset_current(basis, T));
    T(2, 0) += 1;  // a handle: still current
    EXPECT_TRUE(handle_basis_offset_current(basis, T));
    T(1, 1) += 1;  // a fixed anchor
    EXPECT_FALSE(handle_basis_offset_current(basis, T));
}

TEST(HandleBasis, refuses_above_the_byte_cap_and_bad_blocks) {
    const Mesh mesh = jittered_sphere(2);
    const HandleBasisControls c = controls(mesh, {0, 10, 20, 30, 40, 41});
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, c.ids, {}, data);
    HandleBasis basis;
    HandleBasisOptions tight;
    tight.max_bytes = static_cast<std::int64_t>(mesh.num_vertices()) * 6 * 8 - 1;
    EXPECT_FALSE(handle_basis_precompute(data, c.blocks, basis, tight));
    EXPECT_EQ(basis.columns(), 0);
    tight.max_bytes += 1;
    EXPECT_TRUE(handle_basis_precompute(data, c.blocks, basis, tight));

    HandleBasis untouched;
    EXPECT_THROW(handle_basis_precompute(data, {single_handle_block(6)}, untouched),
                 InvalidInputException);
    EXPECT_THROW(
        handle_basis_precompute(data, {single_handle_block(2), single_handle_block(2)}, untouched),
        InvalidInputException);
    EXPECT_THROW(handle_basis_precompute(data, {affine_region_block({2, 3}, MatrixXd::Zero(1, 3))},
                                         untouched),
                 InvalidInputException);
    EXPECT_THROW(handle_basis_precompute(data, {BasisBlock{{2, 3}, MatrixXd()}}, untouched),
                 InvalidInputException);
    EXPECT_EQ(untouched.columns(), 0);
    EXPECT_THROW(handle_basis_coefficients(basis, MatrixXd::Zero(6, 3)), InvalidInputException)
        << "an affine block without its map";
    EXPECT_THROW(handle_basis_solve(basis, MatrixXd::Zero(6, 3)), SolverException) << "no offset";
}

// A region of many anchors moved by one map: its 4 columns, the map fitted from the targets
// alone (handle_basis_frame), give the direct solve; targets that are no affine image are
// refused (the caller solves), and a flat region (a map not unique) still matches.
TEST(HandleBasis, a_region_frame_from_targets_alone_matches_the_solve) {
    for (const bool flat : {false, true}) {
        const Mesh mesh = flat ? grid(12, 12) : jittered_sphere(3);
        const MatrixXd& V = mesh.positions();
        // Fixed: 3 vertices with the smallest x; the region: every vertex with x in the top
        // fifth (a cap of the sphere, a strip of the grid, whose z is 0: flat).
        const double lo = V.col(0).minCoeff(), hi = V.col(0).maxCoeff();
        std::vector<int> ids, region;
        for (int v = 0; v < mesh.num_vertices() && ids.size() < 3; ++v) {
            if (V(v, 0) < lo + 0.05 * (hi - lo))
                ids.push_back(v);
        }
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (V(v, 0) > hi - 0.2 * (hi - lo)) {
                region.push_back(static_cast<int>(ids.size()) + static_cast<int>(region.size()));
            }
        }
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (V(v, 0) > hi - 0.2 * (hi - lo))
                ids.push_back(v);
        }
        ASSERT_GT(region.size(), 10u);
        LeastSquaresEditingData data;
        least_squares_editing_precompute(mesh, ids, {}, data);
        // The rest frame about the centroid, as the SolveService's blocks are.
        MatrixXd P = rows_of(V, std::vector<int>(ids.begin() + 3, ids.end()));
        const Eigen::RowVector3d centroid = P.colwise().mean();
        P.rowwise() -= centroid;
        HandleBasis basis;
        ASSERT_TRUE(handle_basis_precompute(data, {affine_region_block(region, P)}, basis));
        EXPECT_EQ(basis.columns(), 4);
        const MatrixXd rest = rows_of(V, ids);
        handle_basis_set_offset(
            basis, least_squares_editing_solve(data, handle_basis_masked_targets(basis, rest)),
            rest);
        const Matrix34d M = some_affine_map();
        MatrixXd T = rest;
        for (size_t j = 0; j < region.size(); ++j) {
            const Eigen::Vector3d p = V.row(ids[region[j]]).transpose();
            T.row(region[j]) = (M * p.homogeneous()).transpose();
        }
        MatrixXd X;
        ASSERT_TRUE(handle_basis_frame(basis, T, X)) << (flat ? "flat" : "curved");
        const MatrixXd direct = least_squares_editing_solve(data, T);
        EXPECT_LE(relative_difference(X, direct), 1e-10) << (flat ? "flat" : "curved");
        EXPECT_GT((direct - V).norm(), 1e-2) << "the frame moved nothing";
        for (const int a : region)  // restored anchors land on their targets, bit for bit
            EXPECT_EQ(X.row(ids[a]), T.row(a));
        // One region vertex off the map: not an affine image, the frame is refused.
        MatrixXd bent = T;
        bent(region[region.size() / 2], 1) += 1e-3;
        MatrixXd untouched = X;
        EXPECT_FALSE(handle_basis_frame(basis, bent, untouched));
        EXPECT_EQ(untouched, X);
        // A moved fixed anchor: the offset is stale, the frame refused.
        MatrixXd moved = T;
        moved(0, 2) += 0.1;
        EXPECT_FALSE(handle_basis_frame(basis, moved, untouched));
        EXPECT_THROW(handle_basis_frame(basis, MatrixXd::Zero(2, 3), untouched),
                     InvalidInputException);
    }
}

TEST(LeastSquaresAnchors, adding_and_removing_by_rank_1_updates_match_a_fresh_precompute) {
    const Mesh mesh = jittered_sphere(3);
    std::vector<int> ids = {0, 40, 100, 250};
    EditingOptions o;
    o.anchor_weight = 1.5;
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, ids, o, data);
    auto targets = [&](const std::vector<int>& a) {
        MatrixXd T = rows_of(mesh.positions(), a);
        T.row(1) += Eigen::RowVector3d(0.3, -0.2, 0.1);
        return T;
    };
    // Add 300, then remove 40 (index 1: the later anchors move up).
    least_squares_editing_add_anchor(data, 300);
    ids.push_back(300);
    ASSERT_EQ(data.anchors, ids);
    LeastSquaresEditingData fresh;
    least_squares_editing_precompute(mesh, ids, o, fresh);
    const MatrixXd T5 = targets(ids);
    EXPECT_LE(relative_difference(least_squares_editing_solve(data, T5),
                                  least_squares_editing_solve(fresh, T5)),
              1e-10);
    least_squares_editing_remove_anchor(mesh, data, 1);
    ids.erase(ids.begin() + 1);
    ASSERT_EQ(data.anchors, ids);
    least_squares_editing_precompute(mesh, ids, o, fresh);
    const MatrixXd T4 = targets(ids);
    const MatrixXd updated = least_squares_editing_solve(data, T4);
    EXPECT_LE(relative_difference(updated, least_squares_editing_solve(fresh, T4)), 1e-10);
    // The anchor set changed the shape: the comparison is not of two rest poses.
    EXPECT_GT((updated - mesh.positions()).norm(), 1e-3);

    // Bad requests change nothing.
    EXPECT_THROW(least_squares_editing_add_anchor(data, 0), InvalidInputException);
    EXPECT_THROW(least_squares_editing_add_anchor(data, mesh.num_vertices()),
                 InvalidInputException);
    EXPECT_THROW(least_squares_editing_remove_anchor(mesh, data, 4), InvalidInputException);
    LeastSquaresEditingData single;
    least_squares_editing_precompute(mesh, {7}, o, single);
    EXPECT_THROW(least_squares_editing_remove_anchor(mesh, single, 0), InvalidInputException);
    EXPECT_EQ(data.anchors, ids);
    EXPECT_LE(relative_difference(least_squares_editing_solve(data, T4), updated), 1e-15);
}
