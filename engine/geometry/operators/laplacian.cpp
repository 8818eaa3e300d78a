#include "engine/geometry/operators/laplacian.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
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
// The cotangents at a triangle's three corners, given twice its area.
Vector3d cotangents_of(const Corners& c, double twice_area) {
    Vector3d cot;
    for (int k = 0; k < 3; ++k) {
        const Vector3d a = c.p[(k + 1) % 3] - c.p[k];
        const Vector3d b = c.p[(k + 2) % 3] - c.p[k];
        cot[k] = a.dot(b) / twice_area;
    }
    return cot;
}

// All three share |a×b| = twice the area. With `m` applied, from the mollified lengths.
Vector3d corner_cotangents(const Mesh& mesh, int f, const Mollification& m) {
    if (m.applied())
        return intrinsic_cotangents(mollified_lengths(mesh, f, m.epsilon));
    const Corners c = corners(mesh, f);
    return cotangents_of(c, (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm());
}

// The corners of polygon p as rows.
MatrixXd polygon_corners(const Mesh& mesh, std::span<const int> polygon) {
    MatrixXd X(static_cast<Eigen::Index>(polygon.size()), 3);
    for (std::size_t k = 0; k < polygon.size(); ++k)
        X.row(static_cast<Eigen::Index>(k)) = mesh.positions().row(polygon[k]);
    return X;
}

// Calls `triangle(c, a, b, d)` on each triangle of a polygon mesh (its corners' ids and
// positions) and `polygon(c, X)` on each larger polygon (its corners' ids, their positions as
// the rows of X).
template <class Triangle, class Polygon>
void for_each_polygon(const Mesh& mesh, const Triangle& triangle, const Polygon& polygon) {
    const PolygonFaces& polygons = mesh.polygons();
    for (int p = 0; p < polygons.num_polygons(); ++p) {
        const auto c = polygons.polygon(p);
        const MatrixXd X = polygon_corners(mesh, c);
        if (c.size() == 3)
            triangle(c, X.row(0).transpose(), X.row(1).transpose(), X.row(2).transpose());
        else
            polygon(c, X);
    }
}

// Cotangents at the three corners of the triangle (a, b, c); false when it has zero area (it
// then adds nothing: its cotangents are unbounded).
bool triangle_cotangents(const Vector3d& a, const Vector3d& b, const Vector3d& c, Vector3d& cot) {
    const Corners t{{a, b, c}};
    const double twice_area = (b - a).cross(c - a).norm();
    if (has_zero_area(t, twice_area))
        return false;
    cot = cotangents_of(t, twice_area);
    return true;
}

// The n by n symmetric Laplacian (D − W form) of a polygon of more than three corners:
// Pᵀ L_fan P over its refined fan around the virtual vertex (local index n).
MatrixXd polygon_element(const MatrixXd& X, const VectorXd& w) {
    const auto n = static_cast<int>(X.rows());
    const Vector3d x = X.transpose() * w;
    MatrixXd L = MatrixXd::Zero(n + 1, n + 1);
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const int id[3] = {i, j, n};
        Vector3d cot;
        if (!triangle_cotangents(X.row(i).transpose(), X.row(j).transpose(), x, cot))
            continue;
        for (int k = 0; k < 3; ++k) {
            const int a = id[(k + 1) % 3], b = id[(k + 2) % 3];
            const double weight = 0.5 * cot[k];
            L(a, b) -= weight;
            L(b, a) -= weight;
            L(a, a) += weight;
            L(b, b) += weight;
        }
    }
    // Pᵀ L P with P = [I; wᵀ].
    const MatrixXd Lcc = L.topLeftCorner(n, n);
    const VectorXd Lcv = L.topRightCorner(n, 1);
    return Lcc + Lcv * w.transpose() + w * Lcv.transpose() + L(n, n) * (w * w.transpose());
}

// The cotangent weight triplets of a polygon mesh's polygon operator (each corner pair of a
// polygon; a pair that is one vertex twice, at a bridge, is left out: it only moves weight
// within that vertex).
void polygon_cotangent_triplets(const Mesh& mesh, std::vector<Triplet>& triplets) {
    const auto triangle = [&](std::span<const int> c, const Vector3d& a, const Vector3d& b,
                              const Vector3d& d) {
        Vector3d cot;
        if (!triangle_cotangents(a, b, d, cot))
            return;
        for (int k = 0; k < 3; ++k) {
            const int i = c[(k + 1) % 3], j = c[(k + 2) % 3];
            triplets.emplace_back(i, j, 0.5 * cot[k]);
            triplets.emplace_back(j, i, 0.5 * cot[k]);
        }
    };
    const auto polygon = [&](std::span<const int> c, const MatrixXd& X) {
        const auto n = static_cast<int>(c.size());
        const MatrixXd L = polygon_element(X, virtual_vertex_weights(X));
        // One value per pair, in both orders: W is exactly symmetric.
        for (int a = 0; a < n; ++a) {
            for (int b = a + 1; b < n; ++b) {
                if (c[a] == c[b])
                    continue;
                triplets.emplace_back(c[a], c[b], -L(a, b));
                triplets.emplace_back(c[b], c[a], -L(a, b));
            }
        }
    };
    for_each_polygon(mesh, triangle, polygon);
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

    const bool polygonal = mesh.has_polygons() && options.polygons == PolygonOperator::Polygon;
    std::vector<Triplet> triplets;
    if (options.weights == Weights::Uniform) {
        // A polygon mesh's umbrella: the polygon edges, no diagonal.
        const MatrixXi& E = polygonal ? mesh.polygons().edges : topo.edges;
        triplets.reserve(2 * static_cast<size_t>(E.rows()) + (diagonal ? n : 0));
        for (int e = 0; e < E.rows(); ++e) {
            const int i = E(e, 0), j = E(e, 1);
            triplets.emplace_back(i, j, 1.0);
            triplets.emplace_back(j, i, 1.0);
        }
    } else if (polygonal) {
        polygon_cotangent_triplets(mesh, triplets);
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

const NameTable<PolygonOperator>& polygon_operator_names() {
    static const NameTable<PolygonOperator> table = {{PolygonOperator::Polygon, "polygon"},
                                                     {PolygonOperator::Fan, "fan"}};
    return table;
}

const char* to_string(PolygonOperator op) {
    return name_in(polygon_operator_names(), op);
}

VectorXd virtual_vertex_weights(const MatrixXd& corners) {
    const auto n = static_cast<int>(corners.rows());
    if (n < 3 || corners.cols() != 3) {
        throw InvalidInputException("virtual_vertex_weights: expected n >= 3 corners by 3, got " +
                                    std::to_string(corners.rows()) + " by " +
                                    std::to_string(corners.cols()));
    }
    // Relative to the centroid: the answer is affine-invariant, the rounding is not.
    const Eigen::RowVector3d centroid = corners.colwise().mean();
    const MatrixXd Y = corners.rowwise() - centroid;
    // Σ_i |d_i × (x − y_i)|² with d_i = y_i+1 − y_i is (x − y_i)ᵀ (|d_i|² I − d_i d_iᵀ) (x − y_i)
    // summed: its minimum solves K x = Σ_i K_i y_i.
    Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
    Vector3d r = Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
        const Vector3d y = Y.row(i).transpose();
        const Vector3d d = Y.row((i + 1) % n).transpose() - y;
        const Eigen::Matrix3d Ki =
            d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose();
        K += Ki;
        r += Ki * y;
    }
    const Vector3d x = K.completeOrthogonalDecomposition().solve(r);
    // The least-norm affine weights that give x.
    MatrixXd A(4, n);
    A.topRows(3) = Y.transpose();
    A.row(3).setOnes();
    Eigen::Vector4d b;
    b << x, 1.0;
    return A.completeOrthogonalDecomposition().solve(b);
}

MatrixXd polygon_laplacian_element(const MatrixXd& corners) {
    return polygon_element(corners, virtual_vertex_weights(corners));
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

// One triangle's shares of the vertex areas, by corner: as add_face_areas, for a triangle given
// by its corners (none for a triangle of zero area outside the barycentric type).
Vector3d triangle_shares(const Vector3d& a, const Vector3d& b, const Vector3d& c, MassType type) {
    const Corners t{{a, b, c}};
    const double twice_area = (b - a).cross(c - a).norm();
    Vector3d shares = Vector3d::Zero();
    if (type != MassType::Barycentric && has_zero_area(t, twice_area))
        return shares;
    Vector3d dot, sq;
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        dot[k] = (t.p[i] - t.p[k]).dot(t.p[j] - t.p[k]);
        sq[k] = (t.p[j] - t.p[i]).squaredNorm();
    }
    const MatrixXi F = (MatrixXi(1, 3) << 0, 1, 2).finished();
    VectorXd A = VectorXd::Zero(3);
    add_face_areas(F, 0, 0.5 * twice_area, dot, sq, type, A);
    return A;
}

// Lumped Pᵀ M_fan P: a corner keeps its share of the refined fan and gets w_i of the virtual
// vertex's (P's rows sum to one, so the row sums of Pᵀ M P are M_ii + w_i M_vv).
VectorXd polygon_vertex_areas(const Mesh& mesh, MassType type) {
    VectorXd A = VectorXd::Zero(mesh.num_vertices());
    const auto triangle = [&](std::span<const int> c, const Vector3d& a, const Vector3d& b,
                              const Vector3d& d) {
        const Vector3d s = triangle_shares(a, b, d, type);
        for (int k = 0; k < 3; ++k)
            A[c[k]] += s[k];
    };
    const auto polygon = [&](std::span<const int> c, const MatrixXd& X) {
        const auto n = static_cast<int>(c.size());
        const VectorXd w = virtual_vertex_weights(X);
        const Vector3d x = X.transpose() * w;
        VectorXd local = VectorXd::Zero(n + 1);
        for (int i = 0; i < n; ++i) {
            const int j = (i + 1) % n;
            const Vector3d s = triangle_shares(X.row(i).transpose(), X.row(j).transpose(), x, type);
            local[i] += s[0];
            local[j] += s[1];
            local[n] += s[2];
        }
        for (int i = 0; i < n; ++i)
            A[c[i]] += local[i] + w[i] * local[n];
    };
    for_each_polygon(mesh, triangle, polygon);
    return A;
}

}  // namespace

VectorXd vertex_areas(const Mesh& mesh, MassType type, PolygonOperator polygons) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return areas_to_world(vertex_areas(frame.local(mesh), type, polygons), frame, __func__);
    if (mesh.has_polygons() && polygons == PolygonOperator::Polygon)
        return polygon_vertex_areas(mesh, type);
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

SparseMatrix mass_matrix(const Mesh& mesh, MassType type, PolygonOperator polygons) {
    const VectorXd A = vertex_areas(mesh, type, polygons);
    std::vector<Triplet> triplets;
    triplets.reserve(A.size());
    for (int v = 0; v < A.size(); ++v)
        triplets.emplace_back(v, v, A[v]);
    SparseMatrix M(A.size(), A.size());
    M.setFromTriplets(triplets.begin(), triplets.end());
    return M;
}

}  // namespace lapedit
