#include "app/lapedit/bench_controls.h"

#include <limits>

#include "app/lapedit/bench_timing.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {

std::vector<int> Controls::anchors() const {
    std::vector<int> a = fixed;
    a.insert(a.end(), handles.begin(), handles.end());
    return a;
}

Controls make_controls(const Mesh& mesh) {
    const MatrixXd& V = mesh.positions();
    const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
    Controls c;
    (hi - lo).maxCoeff(&c.axis);
    std::vector<char> used(mesh.num_vertices(), 0);
    auto nearest = [&](double fraction) {
        Eigen::RowVector3d p = 0.5 * (lo + hi);
        p[c.axis] = lo[c.axis] + fraction * (hi[c.axis] - lo[c.axis]);
        int best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const double d = (V.row(v) - p).squaredNorm();
            if (!used[v] && d < best_d) {
                best_d = d;
                best = v;
            }
        }
        if (best < 0)
            throw InvalidInputException("lapedit bench: the mesh has fewer than 27 vertices");
        used[best] = 1;
        return best;
    };
    for (int k = 0; k < 26; ++k)
        (k < 20 ? c.fixed : c.handles).push_back(nearest((k + 0.5) / 26));
    c.extra = nearest(24.0 / 26);
    return c;
}

MatrixXd rows_of(const MatrixXd& V, const std::vector<int>& ids) {
    MatrixXd R(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        R.row(i) = V.row(ids[i]);
    return R;
}

MatrixXd frame_targets(const Mesh& mesh, const Controls& c, const std::vector<int>& anchors, int f,
                       int frames) {
    MatrixXd T = rows_of(mesh.positions(), anchors);
    Eigen::RowVector3d dir = Eigen::RowVector3d::Zero();
    dir[(c.axis + 1) % 3] = 1;
    T.row(c.fixed.size()) += (0.05 * mesh.bounding_box_diagonal() * (f + 1) / frames) * dir;
    return T;
}

std::vector<BasisBlock> handle_blocks(const Controls& c) {
    std::vector<BasisBlock> blocks;
    for (size_t k = 0; k < c.handles.size(); ++k)
        blocks.push_back(single_handle_block(static_cast<int>(c.fixed.size() + k)));
    return blocks;
}

bool basis_with_offset(const BasisPrecompute& precompute, const MethodSolve& solve,
                       const std::vector<BasisBlock>& blocks, const MatrixXd& targets,
                       HandleBasis& basis) {
    const bool fits = precompute(blocks, basis);
    handle_basis_set_offset(basis, solve(handle_basis_masked_targets(basis, targets)), targets);
    return fits;
}

MatrixXd basis_frame(const HandleBasis& basis, const MatrixXd& targets) {
    return handle_basis_solve(basis, handle_basis_coefficients(basis, targets));
}

double normals_time(VertexNormalsData& normals, const MatrixXd& X, MatrixXd& N) {
    return time_once([&] { N = vertex_normals(normals, X); });
}

double buffer_time(const MatrixXd& X, const MatrixXd& N, std::vector<float>& buffer) {
    return time_once([&] {
        buffer.resize(static_cast<size_t>(X.rows()) * 6);
        for (Eigen::Index i = 0; i < X.rows(); ++i) {
            for (int k = 0; k < 3; ++k) {
                buffer[i * 6 + k] = static_cast<float>(X(i, k));
                buffer[i * 6 + 3 + k] = static_cast<float>(N(i, k));
            }
        }
    });
}

}  // namespace lapedit
