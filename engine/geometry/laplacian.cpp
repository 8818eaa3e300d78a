#include "engine/geometry/laplacian.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/geometry/exceptions.h"
#include "engine/geometry/weights_names.h"

namespace lapedit {
namespace {

// A face is degenerate when |a×b| is zero up to rounding: the cross product of two edges of
// length l carries an error of a few ε·l², so compare against the longest edge squared.
constexpr double kZeroAreaTolerance = 1e-13;

struct Corners {
    Vector3d p[3];
};

Corners corners(const Mesh& mesh, int f) {
    const MatrixXi& F = mesh.faces();
    const MatrixXd& V = mesh.positions();
    return {{row3(V, F(f, 0)), row3(V, F(f, 1)), row3(V, F(f, 2))}};
}

bool has_zero_area(const Corners& c, double twice_area) {
    const double l2 = std::max({(c.p[1] - c.p[0]).squaredNorm(), (c.p[2] - c.p[1]).squaredNorm(),
                                (c.p[0] - c.p[2]).squaredNorm()});
    return !(twice_area > kZeroAreaTolerance * l2);  // also true when l2 == 0
}

[[noreturn]] void throw_zero_area(const Mesh& mesh, int f, const char* who) {
    const MatrixXi& F = mesh.faces();
    throw InvalidInputException(std::string(who) + ": face " + std::to_string(f) +
                                " has zero area (vertices " + std::to_string(F(f, 0)) + ", " +
                                std::to_string(F(f, 1)) + ", " + std::to_string(F(f, 2)) + ")");
}

// Cotangent of the angle at each corner k: cot = (a·b) / |a×b| with a, b the two edges leaving k.
// All three share |a×b| = twice the area.
Vector3d corner_cotangents(const Mesh& mesh, int f, const char* who) {
    const Corners c = corners(mesh, f);
    const double twice_area = (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
    if (has_zero_area(c, twice_area))
        throw_zero_area(mesh, f, who);
    Vector3d cot;
    for (int k = 0; k < 3; ++k) {
        const Vector3d a = c.p[(k + 1) % 3] - c.p[k];
        const Vector3d b = c.p[(k + 2) % 3] - c.p[k];
        cot[k] = a.dot(b) / twice_area;
    }
    return cot;
}

// How the diagonal of the assembled matrix is filled from the weights.
enum class Form { Weights, Symmetric, Normalized };

// One pass over the faces: corner k's cotangent contributes cot/2 to the opposite edge, in both
// (i, j) and (j, i). setFromTriplets sums the up-to-two contributions of each edge. The forms
// with a diagonal reserve one zero slot per non-isolated vertex, filled after the clamp.
SparseMatrix assemble(const Mesh& mesh, const WeightOptions& options, Form form, const char* who) {
    const int n = mesh.num_vertices();
    const Topology& topo = mesh.topology();
    const MatrixXi& F = mesh.faces();
    const bool diagonal = form != Form::Weights;

    std::vector<Triplet> triplets;
    if (options.weights == Weights::Uniform) {
        triplets.reserve(2 * static_cast<size_t>(topo.num_edges()) + (diagonal ? n : 0));
        for (int e = 0; e < topo.num_edges(); ++e) {
            const int i = topo.edges(e, 0), j = topo.edges(e, 1);
            triplets.emplace_back(i, j, 1.0);
            triplets.emplace_back(j, i, 1.0);
        }
    } else {
        triplets.reserve(6 * static_cast<size_t>(mesh.num_faces()) + (diagonal ? n : 0));
        for (int f = 0; f < mesh.num_faces(); ++f) {
            const Vector3d cot = corner_cotangents(mesh, f, who);
            for (int k = 0; k < 3; ++k) {
                const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
                triplets.emplace_back(i, j, 0.5 * cot[k]);
                triplets.emplace_back(j, i, 0.5 * cot[k]);
            }
        }
    }
    if (diagonal) {
        for (int v = 0; v < n; ++v) {
            if (topo.valence(v) > 0)
                triplets.emplace_back(v, v, 0.0);
        }
    }
    SparseMatrix M(n, n);
    M.setFromTriplets(triplets.begin(), triplets.end());
    triplets = {};  // release before the passes below on big meshes

    // Clamp the summed edge weights (never the diagonal slots), then the row sums. W is
    // symmetric, so the sum of column j is the sum of row j.
    const bool clamp = options.clamp && options.weights == Weights::Cotangent;
    VectorXd sums = VectorXd::Zero(n);
    for (int j = 0; j < n; ++j) {
        for (SparseMatrix::InnerIterator it(M, j); it; ++it) {
            if (it.row() == j)
                continue;
            if (clamp)
                it.valueRef() = std::max(it.value(), options.clamp_min);
            sums[j] += it.value();
        }
    }
    if (form == Form::Weights)
        return M;

    if (form == Form::Normalized) {
        // Unreachable for faces of non-zero area (see the header), kept against rounding.
        for (int v = 0; v < n; ++v) {
            if (topo.valence(v) > 0 && !(sums[v] > 0.0)) {
                throw InvalidInputException(std::string(who) + ": vertex " + std::to_string(v) +
                                            " has weight sum " + std::to_string(sums[v]) +
                                            " <= 0 (near-degenerate faces around it?)");
            }
        }
    }
    for (int j = 0; j < n; ++j) {
        for (SparseMatrix::InnerIterator it(M, j); it; ++it) {
            const int i = static_cast<int>(it.row());
            if (form == Form::Symmetric) {
                it.valueRef() = i == j ? sums[j] : -it.value();
            } else {
                // Entry (i, j) is −w_ij / Σ_k w_ik: divided by the sum of its *row*.
                it.valueRef() = i == j ? 1.0 : -it.value() / sums[i];
            }
        }
    }
    return M;
}

}  // namespace

const NameTable<Weights>& weights_names() {
    static const NameTable<Weights> table = {{Weights::Uniform, "uniform"},
                                             {Weights::Cotangent, "cotangent"}};
    return table;
}

const char* to_string(Weights weights) {
    return name_in(weights_names(), weights);
}

Weights weights_from_string(const std::string& text) {
    return parse_name(weights_names(), text, __func__, "weights");
}

SparseMatrix weight_matrix(const Mesh& mesh, const WeightOptions& options) {
    return assemble(mesh, options, Form::Weights, __func__);
}

SparseMatrix symmetric_laplacian(const Mesh& mesh, const WeightOptions& options) {
    return assemble(mesh, options, Form::Symmetric, __func__);
}

SparseMatrix normalized_laplacian(const Mesh& mesh, const WeightOptions& options) {
    return assemble(mesh, options, Form::Normalized, __func__);
}

MatrixXd face_cotangents(const Mesh& mesh) {
    MatrixXd C(mesh.num_faces(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
        C.row(f) = corner_cotangents(mesh, f, __func__);
    return C;
}

VectorXd face_areas(const Mesh& mesh) {
    VectorXd A(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Corners c = corners(mesh, f);
        A[f] = 0.5 * (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
    }
    return A;
}

VectorXd vertex_areas(const Mesh& mesh, MassType type) {
    const MatrixXi& F = mesh.faces();
    VectorXd A = VectorXd::Zero(mesh.num_vertices());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Corners c = corners(mesh, f);
        const double twice_area = (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
        const double area = 0.5 * twice_area;
        if (type == MassType::Barycentric) {
            for (int k = 0; k < 3; ++k)
                A[F(f, k)] += area / 3.0;
            continue;
        }
        // A degenerate face has nothing to share (and no meaningful cotangents).
        if (has_zero_area(c, twice_area))
            continue;
        // dot[k] = (a·b) at corner k: negative exactly when the angle there is obtuse.
        Vector3d dot;
        for (int k = 0; k < 3; ++k) {
            dot[k] = (c.p[(k + 1) % 3] - c.p[k]).dot(c.p[(k + 2) % 3] - c.p[k]);
        }
        int obtuse = -1;
        for (int k = 0; k < 3; ++k) {
            if (dot[k] < 0.0)
                obtuse = k;
        }
        if (obtuse >= 0) {
            for (int k = 0; k < 3; ++k)
                A[F(f, k)] += k == obtuse ? area / 2.0 : area / 4.0;
            continue;
        }
        // Voronoi region: the edge opposite corner k, of squared length |e|², gives
        // |e|² cot_k / 8 to each of its two endpoints.
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            const double share = (c.p[j] - c.p[i]).squaredNorm() * (dot[k] / twice_area) / 8.0;
            A[F(f, i)] += share;
            A[F(f, j)] += share;
        }
    }
    return A;
}

SparseMatrix mass_matrix(const Mesh& mesh, MassType type) {
    const VectorXd A = vertex_areas(mesh, type);
    std::vector<Triplet> triplets;
    triplets.reserve(A.size());
    for (int v = 0; v < A.size(); ++v)
        triplets.emplace_back(v, v, A[v]);
    SparseMatrix M(A.size(), A.size());
    M.setFromTriplets(triplets.begin(), triplets.end());
    return M;
}

}  // namespace lapedit
