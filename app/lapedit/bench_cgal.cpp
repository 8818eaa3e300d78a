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
    Deformation deformation(sm);
    std::vector<char> is_fixed(mesh.num_vertices(), 0);
    for (const int v : fixed)
        is_fixed[v] = 1;
    for (int i = 0; i < mesh.num_vertices(); ++i) {
        if (!is_fixed[i])
            deformation.insert_roi_vertex(vertex[i]);
    }
    for (const int h : handles)
        deformation.insert_control_vertex(vertex[h]);
    CgalArapTimes times;
    times.available = true;
    auto start = std::chrono::steady_clock::now();
    if (!deformation.preprocess()) {
        throw SolverException("cgal_arap_times: CGAL's preprocess failed (singular system)");
    }
    times.preprocess_s = seconds_since(start);
    for (size_t k = 0; k < handles.size(); ++k) {
        deformation.set_target_position(
            vertex[handles[k]], Kernel::Point_3(targets(k, 0), targets(k, 1), targets(k, 2)));
    }
    times.deform_s = 1e300;
    for (int r = 0; r < 3; ++r) {
        start = std::chrono::steady_clock::now();
        deformation.deform(1, 0.0);
        times.deform_s = std::min(times.deform_s, seconds_since(start));
    }
    return times;
}

}  // namespace lapedit
