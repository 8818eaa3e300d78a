#include "engine/geometry/operators/laplacian.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/operators/weights_names.h"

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

bool face_is_degenerate(const Mesh& mesh, int f) {
    const Corners c = corners(mesh, f);
    return has_zero_area(c, (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm());
}

// Lengths of the edges opposite corners 0, 1, 2 of face f, lengthened by epsilon.
Vector3d mollified_lengths(const Mesh& mesh, int f, double epsilon) {
    const Corners c = corners(mesh, f);
    Vector3d l;
    for (int k = 0; k < 3; ++k)
        l[k] = (c.p[(k + 2) % 3] - c.p[(k + 1) % 3]).norm() + epsilon;
    return l;
}

// Area from three lengths: Heron's formula in the form that stays accurate for needle-shaped
// triangles (Kahan: a >= b >= c, parenthesised as written).
double intrinsic_area(const Vector3d& l) {
    double a = l[0], b = l[1], c = l[2];
    if (a < b)
        std::swap(a, b);
    if (a < c)
        std::swap(a, c);
    if (b < c)
        std::swap(b, c);
    const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    return 0.25 * std::sqrt(std::max(p, 0.0));
}

// The intrinsic cotangents of a face from its (mollified) lengths: the law of cosines gives
// a·b = (b² + c² − a²) / 2 at the corner opposite a, and |a×b| = 2A.
Vector3d intrinsic_cotangents(const Vector3d& l) {
    const double twice_area = 2.0 * intrinsic_area(l);
    Vector3d cot;
    for (int k = 0; k < 3; ++k) {
        const double i = l[(k + 1) % 3], j = l[(k + 2) % 3];
        cot[k] = 0.5 * (i * i + j * j - l[k] * l[k]) / twice_area;
    }
    return cot;
}

// Cotangent of the angle at each corner k: cot = (a·b) / |a×b| with a, b the two edges leaving k.
// All three share |a×b| = twice the area. With `m` applied, from the mollified lengths.
Vector3d corner_cotangents(const Mesh& mesh, int f, const Mollification& m) {
    if (m.applied())
        return intrinsic_cotangents(mollified_lengths(mesh, f, m.epsilon));
    const Corners c = corners(mesh, f);
    const double twice_area = (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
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
    // Cotangent weights are dimensionless: computed in the mesh's frame, used as they are.
    if (options.weights == Weights::Cotangent) {
        if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
            return assemble(frame.local(mesh), options, form, who);
    }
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
        const Mollification m = mollification(mesh);
        for (int f = 0; f < mesh.num_faces(); ++f) {
            const Vector3d cot = corner_cotangents(mesh, f, m);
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
        // Unreachable (see the header; mollified faces have positive area too), kept against
        // rounding.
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

// Areas computed in a frame, in world units (×s²): refused when one is not representable
// there (it would overflow to infinity or underflow to 0).
VectorXd areas_to_world(const VectorXd& local, const GeometryFrame& frame, const char* who) {
    VectorXd A(local.size());
    for (Eigen::Index i = 0; i < local.size(); ++i) {
        A[i] = frame.to_world_units(local[i], 2);
        if (!std::isfinite(A[i]) || (local[i] != 0.0 && A[i] == 0.0)) {
            char text[160];
            std::snprintf(text, sizeof text,
                          "%s: area %lld is %.3g * 2^%d, beyond the range of a double (the mesh's "
                          "scale squared)",
                          who, static_cast<long long>(i), local[i], 2 * frame.exponent);
            throw InvalidInputException(text);
        }
    }
    return A;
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

Mollification mollification(const Mesh& mesh) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity()) {
        Mollification m = mollification(frame.local(mesh));
        m.epsilon = frame.to_world_units(m.epsilon, 1);
        m.delta = frame.to_world_units(m.delta, 1);
        return m;
    }
    Mollification m;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        if (face_is_degenerate(mesh, f))
            ++m.degenerate_faces;
    }
    if (!m.applied())
        return m;
    // δ relative to the mean edge length; ε = max over faces and corners of δ − (l_i + l_j − l_k),
    // the shortfall of the worst triangle inequality (lengthening all three edges by ε raises
    // each l_i + l_j − l_k by exactly ε).
    double total = 0;
    for (int f = 0; f < mesh.num_faces(); ++f)
        total += mollified_lengths(mesh, f, 0.0).sum();
    const double mean = mesh.num_faces() ? total / (3.0 * mesh.num_faces()) : 0.0;
    m.delta = kMollifyMargin * (mean > 0 ? mean : 1.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vector3d l = mollified_lengths(mesh, f, 0.0);
        for (int k = 0; k < 3; ++k) {
            const double slack = l[(k + 1) % 3] + l[(k + 2) % 3] - l[k];
            m.epsilon = std::max(m.epsilon, m.delta - slack);
        }
    }
    return m;
}

std::string mollification_note(const Mesh& mesh) {
    const Mollification m = mollification(mesh);
    if (!m.applied())
        return "";
    char epsilon[32];
    std::snprintf(epsilon, sizeof epsilon, "%.3g", m.epsilon);
    return std::to_string(m.degenerate_faces) + " degenerate face" +
           (m.degenerate_faces == 1 ? "" : "s") +
           ": cotangent weights and areas from edge lengths mollified by " + epsilon +
           " (Sharp & Crane 2020)";
}

std::vector<std::string> mesh_notes(const Mesh& mesh) {
    std::vector<std::string> notes = mesh.read_notes();
    if (std::string note = mollification_note(mesh); !note.empty())
        notes.push_back(std::move(note));
    return notes;
}

MatrixXd face_cotangents(const Mesh& mesh) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return face_cotangents(frame.local(mesh));
    const Mollification m = mollification(mesh);
    MatrixXd C(mesh.num_faces(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
        C.row(f) = corner_cotangents(mesh, f, m);
    return C;
}

VectorXd face_areas(const Mesh& mesh) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return areas_to_world(face_areas(frame.local(mesh)), frame, __func__);
    const Mollification m = mollification(mesh);
    VectorXd A(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        if (m.applied()) {
            A[f] = intrinsic_area(mollified_lengths(mesh, f, m.epsilon));
            continue;
        }
        const Corners c = corners(mesh, f);
        A[f] = 0.5 * (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
    }
    return A;
}

namespace {

// One face's share of the vertex areas: a third each (barycentric), or the mixed Voronoi
// regions of Meyer et al. from dot[k] (the dot product of the two edges at corner k, negative
// exactly when that angle is obtuse) and sq[k] (the squared length of the edge opposite k).
void add_face_areas(const MatrixXi& F, int f, double area, const Vector3d& dot, const Vector3d& sq,
                    MassType type, VectorXd& A) {
    if (type == MassType::Barycentric) {
        for (int k = 0; k < 3; ++k)
            A[F(f, k)] += area / 3.0;
        return;
    }
    int obtuse = -1;
    for (int k = 0; k < 3; ++k) {
        if (dot[k] < 0.0)
            obtuse = k;
    }
    if (obtuse >= 0) {
        for (int k = 0; k < 3; ++k)
            A[F(f, k)] += k == obtuse ? area / 2.0 : area / 4.0;
        return;
    }
    // Voronoi region: the edge opposite corner k gives |e|² cot_k / 8 to each endpoint.
    const double twice_area = 2.0 * area;
    for (int k = 0; k < 3; ++k) {
        const double share = sq[k] * (dot[k] / twice_area) / 8.0;
        A[F(f, (k + 1) % 3)] += share;
        A[F(f, (k + 2) % 3)] += share;
    }
}

// Vertex areas from the mollified lengths: the dot products from the law of cosines and the
// area from Heron's formula.
VectorXd intrinsic_vertex_areas(const Mesh& mesh, MassType type, double epsilon) {
    VectorXd A = VectorXd::Zero(mesh.num_vertices());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vector3d l = mollified_lengths(mesh, f, epsilon);
        const Vector3d sq = l.cwiseProduct(l);
        Vector3d dot;
        for (int k = 0; k < 3; ++k)
            dot[k] = 0.5 * (sq[(k + 1) % 3] + sq[(k + 2) % 3] - sq[k]);
        add_face_areas(mesh.faces(), f, intrinsic_area(l), dot, sq, type, A);
    }
    return A;
}

}  // namespace

VectorXd vertex_areas(const Mesh& mesh, MassType type) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return areas_to_world(vertex_areas(frame.local(mesh), type), frame, __func__);
    if (const Mollification m = mollification(mesh); m.applied())
        return intrinsic_vertex_areas(mesh, type, m.epsilon);
    VectorXd A = VectorXd::Zero(mesh.num_vertices());
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Corners c = corners(mesh, f);
        const double twice_area = (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
        // Not reached for a degenerate face (the mesh is mollified above); kept as a guard.
        if (type != MassType::Barycentric && has_zero_area(c, twice_area))
            continue;
        Vector3d dot, sq;
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            dot[k] = (c.p[i] - c.p[k]).dot(c.p[j] - c.p[k]);
            sq[k] = (c.p[j] - c.p[i]).squaredNorm();
        }
        add_face_areas(mesh.faces(), f, 0.5 * twice_area, dot, sq, type, A);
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
