#include "engine/geometry/param/parameterization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/mesh/checks.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/param/parameterization_detail.h"

namespace lapedit {

// ---------------------------------------------------------------------------------------------
// Names

const NameTable<ParameterizationMethod>& parameterization_method_names() {
    // "seed" was the square cut's name before the write-ups and the random seed took the word.
    static const NameTable<ParameterizationMethod> table = {
        {ParameterizationMethod::SquareCut, "square_cut"},
        {ParameterizationMethod::Harmonic, "harmonic"},
        {ParameterizationMethod::Lscm, "lscm"},
        {ParameterizationMethod::SquareCut, "seed"},
    };
    return table;
}

const NameTable<BoundaryShape>& boundary_shape_names() {
    static const NameTable<BoundaryShape> table = {{BoundaryShape::Square, "square"},
                                                   {BoundaryShape::Circle, "circle"}};
    return table;
}

const NameTable<BoundarySource>& boundary_source_names() {
    static const NameTable<BoundarySource> table = {
        {BoundarySource::Auto, "auto"},
        {BoundarySource::MeshBoundary, "mesh_boundary"},
        {BoundarySource::GeodesicDisk, "geodesic_disk"}};
    return table;
}

const char* to_string(ParameterizationMethod method) {
    return name_in(parameterization_method_names(), method);
}

const char* to_string(BoundaryShape shape) {
    return name_in(boundary_shape_names(), shape);
}

const char* to_string(BoundarySource source) {
    return name_in(boundary_source_names(), source);
}

ParameterizationMethod parameterization_method_from_string(const std::string& text) {
    return parse_name(parameterization_method_names(), text, __func__, "parameterization method");
}

BoundaryShape boundary_shape_from_string(const std::string& text) {
    return parse_name(boundary_shape_names(), text, __func__, "boundary shape");
}

BoundarySource boundary_source_from_string(const std::string& text) {
    return parse_name(boundary_source_names(), text, __func__, "boundary source");
}

// ---------------------------------------------------------------------------------------------
// Shared helpers

namespace detail {

Mesh submesh(const Mesh& mesh, const std::vector<int>& face_ids) {
    MatrixXi F(static_cast<Eigen::Index>(face_ids.size()), 3);
    for (size_t i = 0; i < face_ids.size(); ++i)
        F.row(static_cast<Eigen::Index>(i)) = mesh.faces().row(face_ids[i]);
    // A chart of whole polygons keeps them (its operators are the polygon mesh's), when their
    // fans are exactly these triangles in this order; otherwise it is the triangles.
    if (mesh.has_polygons() && !face_ids.empty()) {
        const PolygonFaces& polygons = mesh.polygons();
        std::vector<int> offsets{0}, corners;
        int last = -1;
        for (const int f : face_ids) {
            const int p = polygons.triangle_polygon[f];
            if (p == last)
                continue;
            last = p;
            const auto c = polygons.polygon(p);
            corners.insert(corners.end(), c.begin(), c.end());
            offsets.push_back(static_cast<int>(corners.size()));
        }
        Mesh part = polygon_mesh(mesh.positions(), std::move(offsets), std::move(corners));
        if (part.faces().rows() == F.rows() && part.faces() == F)
            return part;
    }
    return Mesh(mesh.positions(), std::move(F));
}

std::vector<int> complement_faces(int num_faces, const std::vector<int>& removed) {
    std::vector<char> gone(num_faces, 0);
    for (const int f : removed)
        gone[f] = 1;
    std::vector<int> kept;
    kept.reserve(num_faces - removed.size());
    for (int f = 0; f < num_faces; ++f) {
        if (!gone[f])
            kept.push_back(f);
    }
    return kept;
}

std::vector<int> face_component_examples(const Mesh& mesh) {
    const Topology& t = mesh.topology();
    std::vector<int> example(t.num_components, -1);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const int v = mesh.faces()(f, 0);
        if (example[t.component[v]] < 0)
            example[t.component[v]] = v;
    }
    std::vector<int> examples;
    for (const int v : example) {
        if (v >= 0)
            examples.push_back(v);
    }
    return examples;
}

void require_single_component(const Mesh& mesh, const char* who) {
    const std::vector<int> examples = face_component_examples(mesh);
    if (examples.size() > 1) {
        throw TopologyException(
            std::string(who) + ": the mesh has " + std::to_string(examples.size()) +
            " connected components (e.g. vertices " + std::to_string(examples[0]) + " and " +
            std::to_string(examples[1]) +
            "); a chart covers one: parameterize each component on its own");
    }
}

void require_pinned_per_component(const Mesh& mesh, const std::vector<int>& pinned,
                                  const char* who) {
    if (const std::optional<int> c = component_without(mesh, pinned)) {
        throw TopologyException(
            std::string(who) + ": " + describe_component(mesh, *c) +
            " holds no pinned vertex, so its uv would be unconstrained; the mesh has " +
            std::to_string(face_component_examples(mesh).size()) +
            " components with faces: parameterize each component on its own");
    }
}

MatrixXd solve_pinned(const SparseMatrix& Q, const std::vector<int>& known, const MatrixXd& Y,
                      SolverBackend backend) {
    if (static_cast<Eigen::Index>(known.size()) == Q.rows()) {
        MatrixXd X(Q.rows(), Y.cols());
        for (size_t i = 0; i < known.size(); ++i)
            X.row(known[i]) = Y.row(static_cast<Eigen::Index>(i));
        return X;
    }
    MinQuadWithFixedData data;
    min_quad_with_fixed_precompute(Q, known, data, backend);
    return min_quad_with_fixed_solve(data, MatrixXd(), Y);
}

void fill_off_chart(const Mesh& mesh, const Mesh& chart, MatrixXd& uv, SolverBackend backend) {
    const Topology& full = mesh.topology();
    const Topology& part = chart.topology();
    std::vector<int> known, unknown;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (full.valence(v) > 0 && part.valence(v) == 0)
            unknown.push_back(v);
        else
            known.push_back(v);
        if (full.valence(v) == 0)
            uv.row(v).setZero();
    }
    if (unknown.empty())
        return;
    MatrixXd Y(static_cast<Eigen::Index>(known.size()), 2);
    for (size_t i = 0; i < known.size(); ++i)
        Y.row(static_cast<Eigen::Index>(i)) = uv.row(known[i]);
    // Uniform weights: the cap lands inside the convex hull of its rim, never outside the chart.
    const SparseMatrix L = symmetric_laplacian(mesh, {Weights::Uniform});
    const MatrixXd X = solve_pinned(L, known, Y, backend);
    for (const int v : unknown)
        uv.row(v) = X.row(v);
}

int find_edge(const Topology& topology, int a, int b) {
    const int lo = std::min(a, b), hi = std::max(a, b);
    int first = 0, count = topology.num_edges();
    while (count > 0) {  // lower_bound over the lexicographically sorted rows
        const int step = count / 2, mid = first + step;
        if (topology.edges(mid, 0) < lo ||
            (topology.edges(mid, 0) == lo && topology.edges(mid, 1) < hi)) {
            first = mid + 1;
            count -= step + 1;
        } else {
            count = step;
        }
    }
    if (first < topology.num_edges() && topology.edges(first, 0) == lo &&
        topology.edges(first, 1) == hi)
        return first;
    return -1;
}

}  // namespace detail

namespace {

double loop_length(const Mesh& mesh, const std::vector<int>& loop,
                   std::vector<double>* cumulative) {
    const MatrixXd& V = mesh.positions();
    double length = 0;
    if (cumulative)
        cumulative->assign(1, 0.0);
    for (size_t i = 0; i < loop.size(); ++i) {
        length += (V.row(loop[i]) - V.row(loop[(i + 1) % loop.size()])).norm();
        if (cumulative)
            cumulative->push_back(length);
    }
    return length;
}

//! Rotates a closed loop so it starts at `start` (which must be on it) or at its lowest id.
std::vector<int> rotate_loop(std::vector<int> loop, std::optional<int> start, const char* who) {
    auto it = start ? std::find(loop.begin(), loop.end(), *start)
                    : std::min_element(loop.begin(), loop.end());
    if (it == loop.end()) {
        throw InvalidInputException(std::string(who) + ": boundary start vertex " +
                                    std::to_string(*start) + " is not on the boundary loop (" +
                                    std::to_string(loop.size()) + " vertices)");
    }
    std::rotate(loop.begin(), it, loop.end());
    return loop;
}

//! Why the mesh minus the faces touching the disk of radius r is not a disk, or nothing.
struct DiskAttempt {
    DiskCut cut;
    std::string failure;
};

DiskAttempt try_disk_cut(const Mesh& mesh, int center, double radius) {
    DiskAttempt attempt;
    attempt.cut.center = center;
    attempt.cut.radius = radius;
    const std::vector<int> inside = vertices_within(mesh, center, radius);
    std::vector<char> in(mesh.num_vertices(), 0);
    for (const int v : inside)
        in[v] = 1;
    const MatrixXi& F = mesh.faces();
    std::vector<int> removed, kept;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        if (in[F(f, 0)] || in[F(f, 1)] || in[F(f, 2)])
            removed.push_back(f);
        else
            kept.push_back(f);
    }
    if (kept.empty()) {
        attempt.failure = "the disk covers every face";
        return attempt;
    }
    Mesh rest = detail::submesh(mesh, kept);
    // Pockets the disk enclosed go with the cap: keep the largest remaining piece.
    {
        const Topology& t = rest.topology();
        std::vector<int> faces_in(t.num_components, 0);
        for (const int f : kept)
            ++faces_in[t.component[F(f, 0)]];
        const int largest =
            static_cast<int>(std::max_element(faces_in.begin(), faces_in.end()) - faces_in.begin());
        if (faces_in[largest] != static_cast<int>(kept.size())) {
            std::vector<int> main_piece;
            for (const int f : kept) {
                if (t.component[F(f, 0)] == largest)
                    main_piece.push_back(f);
                else
                    removed.push_back(f);
            }
            std::sort(removed.begin(), removed.end());
            kept = std::move(main_piece);
            rest = detail::submesh(mesh, kept);
        }
    }
    const Topology& t = rest.topology();
    if (!t.is_manifold()) {
        attempt.failure =
            "the rest is pinched at " + std::to_string(t.non_manifold_vertices.size()) +
            " non-manifold vertices (e.g. vertex " +
            std::to_string(t.non_manifold_vertices.empty() ? -1 : t.non_manifold_vertices.front()) +
            ")";
        return attempt;
    }
    if (t.boundary_loops.size() != 1) {
        attempt.failure =
            "the rest has " + std::to_string(t.boundary_loops.size()) + " boundary loops";
        return attempt;
    }
    if (rest.euler_characteristic() != 1) {
        attempt.failure = "the rest has Euler characteristic " +
                          std::to_string(rest.euler_characteristic()) + " (a disk has 1)";
        return attempt;
    }
    attempt.cut.removed_faces = std::move(removed);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (mesh.topology().valence(v) > 0 && t.valence(v) == 0)
            attempt.cut.cap_vertices.push_back(v);
    }
    attempt.cut.boundary = rotate_loop(t.boundary_loops.front(), std::nullopt, "geodesic_disk_cut");
    return attempt;
}

//! What a harmonic map or LSCM maps: the chart's faces and the loop carrying the boundary.
struct Chart {
    std::vector<int> face_ids;
    std::vector<int> removed_faces;
    std::vector<int> boundary;
    std::optional<DiskCut> disk_cut;
};

Chart make_chart(const Mesh& mesh, BoundarySource source, int center, std::optional<double> radius,
                 const char* who) {
    if (mesh.num_faces() == 0)
        throw InvalidInputException(std::string(who) + ": the mesh has no faces");
    detail::require_single_component(mesh, who);
    const Topology& t = mesh.topology();
    if (!t.is_manifold()) {
        throw TopologyException(std::string(who) + ": the mesh is not manifold (" +
                                std::to_string(t.non_manifold_edges.size()) + " edges and " +
                                std::to_string(t.non_manifold_vertices.size()) +
                                " vertices are non-manifold); a chart needs a disk-like surface");
    }
    Chart chart;
    const bool closed = t.boundary_loops.empty();
    if (source == BoundarySource::MeshBoundary || (source == BoundarySource::Auto && !closed)) {
        if (closed) {
            throw TopologyException(std::string(who) +
                                    ": the mesh is closed (no boundary loop) and the boundary "
                                    "source is mesh_boundary; cut it open first, e.g. with "
                                    "source geodesic_disk (or auto)");
        }
        chart.boundary = longest_boundary_loop(mesh);
        chart.face_ids = detail::complement_faces(mesh.num_faces(), {});
        return chart;
    }
    DiskCut cut = geodesic_disk_cut(mesh, center, radius);
    chart.face_ids = detail::complement_faces(mesh.num_faces(), cut.removed_faces);
    chart.removed_faces = cut.removed_faces;
    chart.boundary = cut.boundary;
    chart.disk_cut = std::move(cut);
    return chart;
}

ParameterizationResult make_result(const Mesh& mesh, ParameterizationMethod method, Chart chart) {
    ParameterizationResult result;
    result.method = method;
    result.faces.resize(static_cast<Eigen::Index>(chart.face_ids.size()), 3);
    for (size_t i = 0; i < chart.face_ids.size(); ++i)
        result.faces.row(static_cast<Eigen::Index>(i)) = mesh.faces().row(chart.face_ids[i]);
    result.face_ids = std::move(chart.face_ids);
    result.removed_faces = std::move(chart.removed_faces);
    result.boundary = std::move(chart.boundary);
    result.disk_cut = std::move(chart.disk_cut);
    return result;
}

//! The two loop vertices farthest apart in 3D.
std::array<int, 2> farthest_pair(const Mesh& mesh, const std::vector<int>& loop) {
    const MatrixXd& V = mesh.positions();
    std::array<int, 2> best{loop[0], loop[1 % loop.size()]};
    double best_d = -1;
    if (loop.size() <= 4096) {
        for (size_t i = 0; i < loop.size(); ++i) {
            for (size_t j = i + 1; j < loop.size(); ++j) {
                const double d = (V.row(loop[i]) - V.row(loop[j])).squaredNorm();
                if (d > best_d) {
                    best_d = d;
                    best = {loop[i], loop[j]};
                }
            }
        }
        return best;
    }
    // Double sweep: the farthest from the farthest of an arbitrary start, repeated a few times.
    int a = loop[0];
    for (int sweep = 0; sweep < 4; ++sweep) {
        int far = a;
        double far_d = -1;
        for (const int v : loop) {
            const double d = (V.row(v) - V.row(a)).squaredNorm();
            if (d > far_d) {
                far_d = d;
                far = v;
            }
        }
        if (far_d > best_d) {
            best_d = far_d;
            best = {a, far};
        }
        a = far;
    }
    return best;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Boundary loops

std::vector<int> longest_boundary_loop(const Mesh& mesh) {
    const auto& loops = mesh.topology().boundary_loops;
    if (loops.empty()) {
        throw TopologyException("longest_boundary_loop: the mesh has no boundary (it is closed)");
    }
    size_t best = 0;
    double best_length = -1;
    for (size_t i = 0; i < loops.size(); ++i) {
        const double length = loop_length(mesh, loops[i], nullptr);
        if (length > best_length) {
            best_length = length;
            best = i;
        }
    }
    return rotate_loop(loops[best], std::nullopt, "longest_boundary_loop");
}

MatrixXd map_boundary_to_square(const Mesh& mesh, const std::vector<int>& loop) {
    const int n = static_cast<int>(loop.size());
    if (n < 4) {
        throw InvalidInputException("map_boundary_to_square: the boundary loop has " +
                                    std::to_string(n) +
                                    " vertices; the square needs one per corner (use a circle)");
    }
    check_vertex_ids(mesh, loop, "map_boundary_to_square");
    std::vector<double> s;
    const double length = loop_length(mesh, loop, &s);  // s[i]: arc length at loop[i], s[n] = L
    if (!(length > 0)) {
        throw InvalidInputException("map_boundary_to_square: the boundary loop has zero length");
    }
    // Corners: loop[0], then the vertices nearest to a quarter, half, three quarters of the
    // length, kept strictly increasing so each side holds at least one edge.
    std::array<int, 5> corner{0, 0, 0, 0, n};
    for (int k = 1; k < 4; ++k) {
        const double target = length * k / 4.0;
        int i = static_cast<int>(std::lower_bound(s.begin(), s.begin() + n, target) - s.begin());
        if (i > 0 && i < n && target - s[i - 1] < s[i] - target)
            --i;
        i = std::clamp(i, corner[k - 1] + 1, n - (4 - k));
        corner[k] = i;
    }
    const double corner_uv[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    MatrixXd uv(n, 2);
    for (int k = 0; k < 4; ++k) {
        const int a = corner[k], b = corner[k + 1];
        const double side = s[b] - s[a];
        for (int i = a; i < b; ++i) {
            // Zero-length sides (coincident vertices) put their vertices at the side's start.
            const double t = side > 0 ? (s[i] - s[a]) / side : 0.0;
            uv(i, 0) = (1 - t) * corner_uv[k][0] + t * corner_uv[k + 1][0];
            uv(i, 1) = (1 - t) * corner_uv[k][1] + t * corner_uv[k + 1][1];
        }
    }
    return uv;
}

MatrixXd map_boundary_to_circle(const Mesh& mesh, const std::vector<int>& loop) {
    const int n = static_cast<int>(loop.size());
    if (n < 3) {
        throw InvalidInputException("map_boundary_to_circle: the boundary loop has " +
                                    std::to_string(n) + " vertices, at least 3 are needed");
    }
    check_vertex_ids(mesh, loop, "map_boundary_to_circle");
    std::vector<double> s;
    const double length = loop_length(mesh, loop, &s);
    if (!(length > 0)) {
        throw InvalidInputException("map_boundary_to_circle: the boundary loop has zero length");
    }
    MatrixXd uv(n, 2);
    for (int i = 0; i < n; ++i) {
        const double angle = 2 * std::numbers::pi * s[i] / length;
        uv(i, 0) = std::cos(angle);
        uv(i, 1) = std::sin(angle);
    }
    return uv;
}

// ---------------------------------------------------------------------------------------------
// Geodesic disk cut

DiskCut geodesic_disk_cut(const Mesh& mesh, int center, std::optional<double> radius) {
    constexpr const char* who = "geodesic_disk_cut";
    check_vertex_ids(mesh, std::span<const int>(&center, 1), who);
    if (radius && !(*radius > 0 && std::isfinite(*radius))) {
        throw InvalidInputException(std::string(who) + ": radius must be positive, got " +
                                    std::to_string(*radius));
    }
    const Topology& t = mesh.topology();
    if (t.valence(center) == 0) {
        throw TopologyException(std::string(who) + ": center vertex " + std::to_string(center) +
                                " is on no face");
    }
    if (!t.boundary_loops.empty()) {
        throw TopologyException(std::string(who) + ": the mesh has " +
                                std::to_string(t.boundary_loops.size()) +
                                " boundary loops; a disk cut is for closed meshes (use the "
                                "mesh's own boundary)");
    }
    detail::require_single_component(mesh, who);
    if (!t.is_manifold()) {
        throw TopologyException(std::string(who) + ": the mesh is not manifold (" +
                                std::to_string(t.non_manifold_edges.size()) + " edges, " +
                                std::to_string(t.non_manifold_vertices.size()) + " vertices)");
    }
    const int chi = mesh.euler_characteristic();
    if (chi != 2) {
        throw TopologyException(std::string(who) + ": the closed mesh has Euler characteristic " +
                                std::to_string(chi) + " (genus " + std::to_string((2 - chi) / 2) +
                                "); removing a disk leaves its handles, not a disk. Use the "
                                "seed method, or cut the handles open first");
    }
    if (radius) {
        DiskAttempt attempt = try_disk_cut(mesh, center, *radius);
        if (!attempt.failure.empty()) {
            throw TopologyException(
                std::string(who) + ": cutting the disk of radius " + std::to_string(*radius) +
                " around vertex " + std::to_string(center) +
                " does not leave a disk: " + attempt.failure + "; try a smaller radius");
        }
        return std::move(attempt.cut);
    }
    // Automatic radius: halve from a tenth of the diagonal down to the star of the centre.
    const MatrixXd& V = mesh.positions();
    double shortest = std::numeric_limits<double>::infinity();
    for (const int u : t.neighbors(center))
        shortest = std::min(shortest, (V.row(u) - V.row(center)).norm());
    const double star_radius = std::max(0.5 * shortest, std::numeric_limits<double>::min());
    std::string last_failure;
    for (double r = 0.1 * mesh.bounding_box_diagonal(); r > star_radius; r *= 0.5) {
        DiskAttempt attempt = try_disk_cut(mesh, center, r);
        if (attempt.failure.empty())
            return std::move(attempt.cut);
        last_failure = attempt.failure;
    }
    DiskAttempt attempt = try_disk_cut(mesh, center, star_radius);
    if (!attempt.failure.empty()) {
        throw TopologyException(std::string(who) + ": even removing only the faces around vertex " +
                                std::to_string(center) +
                                " does not leave a disk: " + attempt.failure);
    }
    return std::move(attempt.cut);
}

// ---------------------------------------------------------------------------------------------
// Harmonic maps

ParameterizationResult harmonic_parameterization(const Mesh& mesh, const HarmonicOptions& options) {
    constexpr const char* who = "harmonic_parameterization";
    Chart chart = make_chart(mesh, options.source, options.cut_center, options.cut_radius, who);
    chart.boundary = rotate_loop(std::move(chart.boundary), options.boundary_start, who);
    const MatrixXd boundary_uv = options.shape == BoundaryShape::Square
                                     ? map_boundary_to_square(mesh, chart.boundary)
                                     : map_boundary_to_circle(mesh, chart.boundary);
    const Mesh part = detail::submesh(mesh, chart.face_ids);

    // Known: the loop at its uv, and vertices on no chart face at 0 (their Laplacian rows are
    // empty); the cap is filled afterwards.
    std::vector<int> known = chart.boundary;
    MatrixXd Y =
        MatrixXd::Zero(static_cast<Eigen::Index>(known.size()) +
                           static_cast<Eigen::Index>(part.topology().isolated_vertices.size()),
                       2);
    Y.topRows(boundary_uv.rows()) = boundary_uv;
    for (const int v : part.topology().isolated_vertices)
        known.push_back(v);
    const SparseMatrix L = symmetric_laplacian(part, {options.weights});
    MatrixXd uv = detail::solve_pinned(L, known, Y, options.backend);
    detail::fill_off_chart(mesh, part, uv, options.backend);

    ParameterizationResult result =
        make_result(mesh, ParameterizationMethod::Harmonic, std::move(chart));
    result.pinned = result.boundary;
    result.uv = std::move(uv);
    return result;
}

// ---------------------------------------------------------------------------------------------
// Least-squares conformal maps

ParameterizationResult lscm_parameterization(const Mesh& mesh, const LscmOptions& options) {
    constexpr const char* who = "lscm_parameterization";
    Chart chart = make_chart(mesh, options.source, options.cut_center, options.cut_radius, who);
    const Mesh part = detail::submesh(mesh, chart.face_ids);
    const Topology& pt = part.topology();
    std::array<int, 2> pins{};
    if (options.pins) {
        pins = *options.pins;
        check_vertex_ids(mesh, pins, who);
        if (pins[0] == pins[1]) {
            throw InvalidInputException(std::string(who) + ": the two pinned vertices are both " +
                                        std::to_string(pins[0]));
        }
        for (const int p : pins) {
            if (pt.valence(p) == 0) {
                throw InvalidInputException(std::string(who) + ": pinned vertex " +
                                            std::to_string(p) + " is on no parameterized face");
            }
        }
    } else {
        pins = farthest_pair(mesh, chart.boundary);
    }
    if ((mesh.positions().row(pins[0]) - mesh.positions().row(pins[1])).norm() == 0) {
        throw InvalidInputException(std::string(who) + ": pinned vertices " +
                                    std::to_string(pins[0]) + " and " + std::to_string(pins[1]) +
                                    " coincide in 3D");
    }

    const int n = mesh.num_vertices();
    const SparseMatrix L = symmetric_laplacian(part, {Weights::Cotangent});
    std::vector<Triplet> triplets;
    triplets.reserve(2 * L.nonZeros() + 12 * static_cast<size_t>(part.num_faces()));
    for (int k = 0; k < L.outerSize(); ++k) {
        for (SparseMatrix::InnerIterator it(L, k); it; ++it) {
            const int i = static_cast<int>(it.row()), j = static_cast<int>(it.col());
            triplets.emplace_back(i, j, it.value());
            triplets.emplace_back(n + i, n + j, it.value());
        }
    }
    // uᵀMv = signed uv area = ½ Σ over directed face edges a→b of (u_a v_b − u_b v_a).
    // Q = [L −M; M L]: the block (u, v) gets −M, the block (v, u) gets M = −Mᵀ.
    const MatrixXi& F = part.faces();
    for (int f = 0; f < part.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            triplets.emplace_back(a, n + b, -0.5);  // −M(a,b)
            triplets.emplace_back(b, n + a, 0.5);   // −M(b,a)
            triplets.emplace_back(n + a, b, 0.5);   //  M(a,b)
            triplets.emplace_back(n + b, a, -0.5);  //  M(b,a)
        }
    }
    SparseMatrix Q(2 * n, 2 * n);
    Q.setFromTriplets(triplets.begin(), triplets.end());
    Q.prune(0.0);  // interior edges' area terms cancel exactly

    std::vector<int> known{pins[0], pins[1], n + pins[0], n + pins[1]};
    for (const int v : pt.isolated_vertices) {
        known.push_back(v);
        known.push_back(n + v);
    }
    MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(known.size()), 1);
    Y(1, 0) = 1.0;  // u of the second pin
    const MatrixXd x = detail::solve_pinned(Q, known, Y, options.backend);
    MatrixXd uv(n, 2);
    uv.col(0) = x.topRows(n);
    uv.col(1) = x.bottomRows(n);

    if (options.normalize) {
        Eigen::RowVector2d lo = Eigen::RowVector2d::Constant(std::numeric_limits<double>::max());
        Eigen::RowVector2d hi = -lo;
        for (int v = 0; v < n; ++v) {
            if (pt.valence(v) > 0) {
                lo = lo.cwiseMin(uv.row(v));
                hi = hi.cwiseMax(uv.row(v));
            }
        }
        const double extent = (hi - lo).maxCoeff();
        if (extent > 0) {
            for (int v = 0; v < n; ++v)
                uv.row(v) = (uv.row(v) - lo) / extent;
        }
    }
    detail::fill_off_chart(mesh, part, uv, options.backend);

    ParameterizationResult result =
        make_result(mesh, ParameterizationMethod::Lscm, std::move(chart));
    result.pinned = {pins[0], pins[1]};
    result.uv = std::move(uv);
    return result;
}

}  // namespace lapedit
