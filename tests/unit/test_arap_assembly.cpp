// ARAP's precompute builds its one-rings, weights and rest edges straight from the faces for
// cotangent weights; these tests hold them to the weight matrix they replace, bit for bit, on
// the cases where the weights take another path (mollified faces, a mesh far from the origin,
// a non-manifold edge, negative weights kept, an ROI, a polygon mesh's fan), and check the
// global step's matrix against W's Laplacian.

#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "engine/geometry/core/huge_pages.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/laplacian.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

bool assembly_same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every rotation vertex's half-edges are column v of W without its zeros, in W's row order,
// with W's values and the rest edges v − u, all bit for bit.
void expect_rings_of_weight_matrix(const Mesh& mesh, const std::vector<int>& handles,
                                   const std::vector<int>& roi, const WeightOptions& weights,
                                   const std::string& what) {
    ArapOptions options;
    options.weights = weights;
    ArapData data;
    arap_precompute(mesh, handles, roi, options, data);
    const SparseMatrix W = weight_matrix(mesh, weights);
    const MatrixXd& V = mesh.positions();
    const DeformationPatch& patch = data.patch;
    const int nrot = patch.whole_mesh ? patch.size() : patch.layer_end[1];
    ASSERT_EQ(data.offsets.size(), static_cast<size_t>(nrot) + 1) << what;
    int checked = 0;
    for (int a = 0; a < nrot; ++a) {
        const int v = patch.vertices[a];
        int h = data.offsets[a];
        for (SparseMatrix::InnerIterator it(W, v); it; ++it) {
            if (it.value() == 0)
                continue;
            ASSERT_LT(h, data.offsets[a + 1]) << what << ": vertex " << v;
            EXPECT_EQ(data.neighbors[h], patch.local[it.row()]) << what << ": vertex " << v;
            EXPECT_TRUE(assembly_same_bits(data.weights[h], it.value()))
                << what << ": w(" << v << ", " << it.row() << ") = " << data.weights[h]
                << " against W's " << it.value();
            for (int c = 0; c < 3; ++c) {
                EXPECT_TRUE(assembly_same_bits(data.rest_edges(c, h), V(v, c) - V(it.row(), c)))
                    << what << ": rest edge " << h;
            }
            ++h;
            ++checked;
        }
        EXPECT_EQ(h, data.offsets[a + 1]) << what << ": vertex " << v;
    }
    EXPECT_GT(checked, 0) << what;
}

// A grid with one vertex moved onto the segment of two of its neighbours: a zero-area face,
// so the cotangents come from the mollified lengths.
Mesh grid_with_a_flat_face() {
    const Mesh g = grid(6, 6);
    MatrixXd V = g.positions();
    const MatrixXi& F = g.faces();
    const int a = F(7, 0), b = F(7, 1), c = F(7, 2);
    V.row(c) = 0.5 * (V.row(a) + V.row(b));
    V(c, 2) = 0;
    return Mesh(V, F);
}

}  // namespace

TEST(ArapAssembly, the_rings_are_the_weight_matrix_on_a_sphere) {
    const Mesh mesh = icosphere(3);
    expect_rings_of_weight_matrix(mesh, {0, 40, 90}, {}, ArapOptions{}.weights, "icosphere");
}

TEST(ArapAssembly, the_rings_are_the_weight_matrix_with_negative_weights_kept) {
    // A bumpy strip has obtuse corners: unclamped, some weights are negative (and kept).
    const Mesh mesh = bumpy_strip(24, 8);
    const SparseMatrix W = weight_matrix(mesh, {Weights::Cotangent, false, 0.0});
    ASSERT_LT(W.coeffs().minCoeff(), 0) << "the strip should have negative cotangent weights";
    expect_rings_of_weight_matrix(mesh, {0, 5, 100}, {}, {Weights::Cotangent, false, 0.0},
                                  "unclamped");
    expect_rings_of_weight_matrix(mesh, {0, 5, 100}, {}, {Weights::Cotangent, true, 0.0},
                                  "clamped at 0");
    expect_rings_of_weight_matrix(mesh, {0, 5, 100}, {}, {Weights::Cotangent, true, 0.05},
                                  "clamped at 0.05");
}

TEST(ArapAssembly, the_rings_are_the_weight_matrix_inside_a_region_of_interest) {
    const Mesh mesh = icosphere(4);
    std::vector<int> roi;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (mesh.positions()(v, 2) > 0.2)
            roi.push_back(v);
    }
    expect_rings_of_weight_matrix(mesh, {roi.front(), roi.back()}, roi, ArapOptions{}.weights,
                                  "roi");
}

TEST(ArapAssembly, the_rings_are_the_weight_matrix_on_mollified_and_distant_meshes) {
    const Mesh flat = grid_with_a_flat_face();
    ASSERT_TRUE(mollification(flat).applied());
    expect_rings_of_weight_matrix(flat, {0, 35}, {}, ArapOptions{}.weights, "mollified");
    expect_rings_of_weight_matrix(flat, {0, 35}, {}, {Weights::Cotangent, false, 0.0},
                                  "mollified, unclamped");

    // Far from the origin the cotangents are computed in the mesh's frame.
    const Mesh sphere = icosphere(2);
    MatrixXd V = sphere.positions();
    V.rowwise() += Eigen::RowVector3d(3e9, -1e9, 5e8);
    const Mesh distant(V, sphere.faces());
    expect_rings_of_weight_matrix(distant, {0, 17}, {}, ArapOptions{}.weights, "distant");
}

TEST(ArapAssembly, a_non_manifold_edge_sums_its_faces_in_face_order) {
    // Edge (0, 1) is shared by three triangles: its weight is a sum of three half-cotangents.
    MatrixXd V(6, 3);
    V << 0, 0, 0, 1, 0, 0, 0.4, 0.9, 0.1, 0.6, -0.8, 0.2, 0.5, 0.1, 0.9, 0.3, 0.5, 1.2;
    MatrixXi F(4, 3);
    F << 0, 1, 2, 1, 0, 3, 0, 1, 4, 2, 4, 5;
    const Mesh mesh(V, F);
    ASSERT_FALSE(mesh.topology().is_manifold());
    expect_rings_of_weight_matrix(mesh, {2, 3, 5}, {}, {Weights::Cotangent, false, 0.0},
                                  "non-manifold");
    expect_rings_of_weight_matrix(mesh, {2, 3, 5}, {}, ArapOptions{}.weights,
                                  "non-manifold, clamped");
}

TEST(ArapAssembly, polygon_meshes_take_their_operator_or_their_fan) {
    const Mesh mesh = quad_grid(8, 6);
    ASSERT_TRUE(mesh.has_polygons());
    WeightOptions fan = ArapOptions{}.weights;
    fan.polygons = PolygonOperator::Fan;
    expect_rings_of_weight_matrix(mesh, {0, 62}, {}, fan, "fan");
    expect_rings_of_weight_matrix(mesh, {0, 62}, {}, ArapOptions{}.weights, "polygon");
    expect_rings_of_weight_matrix(mesh, {0, 62}, {}, {Weights::Uniform, false, 0.0}, "uniform");
}

TEST(ArapAssembly, the_global_matrix_is_the_clamped_laplacian) {
    // Q = D − W over the rotation vertices: bitwise W's off-diagonal entries negated, and the
    // diagonal the sum of the ring's weights.
    const Mesh mesh = bumpy_strip(16, 6);
    const ArapOptions options;
    ArapData data;
    arap_precompute(mesh, {0, 50}, {}, options, data);
    const SparseMatrix W = weight_matrix(mesh, options.weights);
    const SparseMatrix& Q = data.system.Q;
    ASSERT_EQ(Q.rows(), mesh.num_vertices());
    for (int j = 0; j < Q.cols(); ++j) {
        double sum = 0;
        for (SparseMatrix::InnerIterator it(W, j); it; ++it)
            sum += it.value() != 0 ? it.value() : 0.0;
        for (SparseMatrix::InnerIterator it(Q, j); it; ++it) {
            const double expected = it.row() == j ? sum : -W.coeff(it.row(), j);
            EXPECT_TRUE(assembly_same_bits(it.value(), expected))
                << "Q(" << it.row() << ", " << j << ")";
        }
    }
}

TEST(ArapAssembly, the_armadillo_rings_are_the_weight_matrix) {
    const Mesh mesh = read_mesh(test::cgal_mesh_path("armadillo.off"));
    expect_rings_of_weight_matrix(mesh, {0, 1000, 20000}, {}, ArapOptions{}.weights, "armadillo");
}

TEST(HugePages, advised_buffers_hold_what_plain_ones_do) {
    // The advice changes where the pages come from, never the contents.
    const std::size_t count = (kHugePageAdviceMinBytes / sizeof(double)) * 3 + 17;
    std::vector<double> fresh;
    resize_advised(fresh, count);
    ASSERT_EQ(fresh.size(), count);
    for (std::size_t i = 0; i < count; i += 4099)
        ASSERT_EQ(fresh[i], 0.0) << i;
    for (std::size_t i = 0; i < count; ++i)
        fresh[i] = static_cast<double>(i) * 0.5;
    EXPECT_EQ(fresh[count - 1], static_cast<double>(count - 1) * 0.5);
    // A vector with elements keeps them when it grows; a small one is a plain resize.
    std::vector<int> grown(5, 7);
    resize_advised(grown, count);
    EXPECT_EQ(grown[4], 7);
    EXPECT_EQ(grown[5], 0);
    EXPECT_EQ(grown.size(), count);
    std::vector<int> small;
    resize_advised(small, 3);
    EXPECT_EQ(small, std::vector<int>(3, 0));
    advise_huge_pages(nullptr, count);  // nothing to advise: no effect, no crash
    MatrixXd m(3, static_cast<Eigen::Index>(count / 3));
    advise_huge_pages(m.data(), m.size() * sizeof(double));
    m.setConstant(2.0);
    EXPECT_EQ(m.sum(), 2.0 * static_cast<double>(m.size()));
}
