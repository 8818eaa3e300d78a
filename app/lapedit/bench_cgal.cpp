#include "app/lapedit/bench_cgal.h"

#include <algorithm>
#include <chrono>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using Deformation =
    CGAL::Surface_mesh_deformation<SurfaceMesh, CGAL::Default, CGAL::Default, CGAL::ORIGINAL_ARAP>;

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// preprocess()'s matrix (Surface_mesh_deformation::assemble_laplacian_and_factorize_arap)
// without the factorization: the same loop over the region of solution (the ROI, then the
// vertices around it) with the constructor's half-edge weights, into the solver's matrix type,
// then its compressed Eigen matrix. Returns the seconds it takes (the weights come untimed).
double cgal_matrix_seconds(const SurfaceMesh& sm, const std::vector<char>& is_fixed,
                           const std::vector<char>& is_handle) {
    using Matrix = Deformation::Sparse_linear_solver::Matrix;
    using Wrapper = CGAL::internal::SC_on_the_fly_pmap<decltype(get(CGAL::vertex_point, sm))>;
    Deformation::Weight_calculator weight_of;
    std::vector<double> hedge_weight;
    hedge_weight.reserve(sm.number_of_halfedges());
    for (const auto h : sm.halfedges())
        hedge_weight.push_back(weight_of(h, sm, Wrapper(get(CGAL::vertex_point, sm))));
    std::vector<VertexIndex> ros;
    for (const auto v : sm.vertices()) {
        if (!is_fixed[v.idx()])
            ros.push_back(v);
    }
    for (const auto v : sm.vertices()) {
        if (is_fixed[v.idx()])
            ros.push_back(v);
    }
    std::vector<std::size_t> ros_id(sm.number_of_vertices());
    for (std::size_t k = 0; k < ros.size(); ++k)
        ros_id[ros[k].idx()] = k;
    const auto start = std::chrono::steady_clock::now();
    Matrix A(ros.size());
    for (std::size_t k = 0; k < ros.size(); ++k) {
        const VertexIndex vi = ros[k];
        if (!is_fixed[vi.idx()] && !is_handle[vi.idx()]) {
            double diagonal = 0;
            for (const auto he : CGAL::halfedges_around_target(vi, sm)) {
                const double total = hedge_weight[he.idx()] + hedge_weight[sm.opposite(he).idx()];
                A.set_coef(k, ros_id[sm.source(he).idx()], -total, true);
                diagonal += total;
            }
            A.set_coef(k, k, diagonal, true);
        } else {
            A.set_coef(k, k, 1.0, true);
        }
    }
    A.eigen_object();  // compresses the triplets, as the factorization's first step does
    return seconds_since(start);
}

}  // namespace

bool cgal_available() {
    return true;
}

CgalArapTimes cgal_arap_times(const Mesh& mesh, const std::vector<int>& fixed,
                              const std::vector<int>& handles, const MatrixXd& targets) {
    SurfaceMesh sm;
    std::vector<VertexIndex> vertex(mesh.num_vertices());
    const MatrixXd& V = mesh.positions();
    for (int i = 0; i < mesh.num_vertices(); ++i)
        vertex[i] = sm.add_vertex(Kernel::Point_3(V(i, 0), V(i, 1), V(i, 2)));
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const auto& F = mesh.faces();
        if (sm.add_face(vertex[F(f, 0)], vertex[F(f, 1)], vertex[F(f, 2)]) ==
            SurfaceMesh::null_face()) {
            throw InvalidInputException("cgal_arap_times: CGAL's Surface_mesh rejects face " +
                                        std::to_string(f) + " (not manifold)");
        }
    }
    auto start = std::chrono::steady_clock::now();
    Deformation deformation(sm);
    const double weights_s = seconds_since(start);
    std::vector<char> is_fixed(mesh.num_vertices(), 0), is_handle(mesh.num_vertices(), 0);
    for (const int v : fixed)
        is_fixed[v] = 1;
    for (const int v : handles)
        is_handle[v] = 1;
    for (int i = 0; i < mesh.num_vertices(); ++i) {
        if (!is_fixed[i])
            deformation.insert_roi_vertex(vertex[i]);
    }
    for (const int h : handles)
        deformation.insert_control_vertex(vertex[h]);
    CgalArapTimes times;
    times.available = true;
    times.weights_s = weights_s;
    start = std::chrono::steady_clock::now();
    if (!deformation.preprocess()) {
        throw SolverException("cgal_arap_times: CGAL's preprocess failed (singular system)");
    }
    times.preprocess_s = seconds_since(start);
    for (size_t k = 0; k < handles.size(); ++k) {
        deformation.set_target_position(
            vertex[handles[k]], Kernel::Point_3(targets(k, 0), targets(k, 1), targets(k, 2)));
    }
    times.matrix_s = cgal_matrix_seconds(sm, is_fixed, is_handle);
    times.deform_s = 1e300;
    for (int r = 0; r < 3; ++r) {
        start = std::chrono::steady_clock::now();
        deformation.deform(1, 0.0);
        times.deform_s = std::min(times.deform_s, seconds_since(start));
    }
    return times;
}

}  // namespace lapedit
