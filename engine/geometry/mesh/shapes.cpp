#include "engine/geometry/mesh/shapes.h"

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

// Welds vertices whose rounded positions agree; used to glue the six sides of a cube.
struct Welder {
    std::map<std::array<long long, 3>, int> index;
    std::vector<Vector3d> points;
    int add(const Vector3d& p) {
        const std::array<long long, 3> key{std::llround(p.x() * 1e9), std::llround(p.y() * 1e9),
                                           std::llround(p.z() * 1e9)};
        auto [it, inserted] = index.emplace(key, static_cast<int>(points.size()));
        if (inserted)
            points.push_back(p);
        return it->second;
    }
};

// One side of a welded solid: the (nu + 1) × (nv + 1) points at(i, j), each quad cut into two
// triangles along its diagonal.
template <class At>
void add_welded_patch(Welder& welder, std::vector<std::array<int, 3>>& T, const At& at, int nu,
                      int nv) {
    std::vector<int> id((nu + 1) * (nv + 1));
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i <= nu; ++i)
            id[j * (nu + 1) + i] = welder.add(at(i, j));
    }
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int a = id[j * (nu + 1) + i], b = id[j * (nu + 1) + i + 1];
            const int c = id[(j + 1) * (nu + 1) + i], d = id[(j + 1) * (nu + 1) + i + 1];
            T.push_back({a, b, d});
            T.push_back({a, d, c});
        }
    }
}

MatrixXd to_matrix(const std::vector<Vector3d>& points) {
    MatrixXd V(points.size(), 3);
    for (size_t i = 0; i < points.size(); ++i)
        V.row(i) = points[i].transpose();
    return V;
}

MatrixXi to_matrix(const std::vector<std::array<int, 3>>& faces) {
    MatrixXi F(faces.size(), 3);
    for (size_t i = 0; i < faces.size(); ++i)
        F.row(i) << faces[i][0], faces[i][1], faces[i][2];
    return F;
}

void require_positive(int value, const char* who, const char* what) {
    if (value < 1) {
        throw InvalidInputException(std::string(who) + ": " + what + " must be at least 1, got " +
                                    std::to_string(value));
    }
}

}  // namespace

Mesh icosphere(int subdivisions, double radius) {
    if (subdivisions < 0) {
        throw InvalidInputException("icosphere: subdivisions must be >= 0, got " +
                                    std::to_string(subdivisions));
    }
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : P)
        p.normalize();
    std::vector<std::array<int, 3>> T = {
        {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<int, int>, int> midpoint;
        auto mid = [&](int a, int b) {
            const auto key = std::minmax(a, b);
            auto it = midpoint.find(key);
            if (it != midpoint.end())
                return it->second;
            P.push_back((P[a] + P[b]).normalized());
            return midpoint[key] = static_cast<int>(P.size()) - 1;
        };
        std::vector<std::array<int, 3>> next;
        next.reserve(T.size() * 4);
        for (const auto& f : T) {
            const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
            next.push_back({f[0], ab, ca});
            next.push_back({f[1], bc, ab});
            next.push_back({f[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        T = std::move(next);
    }
    for (auto& p : P)
        p *= radius;
    return Mesh(to_matrix(P), to_matrix(T));
}

Mesh grid(int nx, int ny, double sx, double sy) {
    require_positive(nx, "grid", "nx");
    require_positive(ny, "grid", "ny");
    std::vector<Vector3d> P;
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i)
            P.emplace_back(sx * i / nx, sy * j / ny, 0.0);
    }
    std::vector<std::array<int, 3>> T;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
            T.push_back({a, b, d});
            T.push_back({a, d, c});
        }
    }
    return Mesh(to_matrix(P), to_matrix(T));
}

Mesh bumpy_strip(int nx, int ny, double length, double width, int bx, int by, double bump) {
    require_positive(bx, "bumpy_strip", "bx");
    require_positive(by, "bumpy_strip", "by");
    Mesh strip = grid(nx, ny, length, width);
    MatrixXd P = strip.positions();
    for (Eigen::Index v = 0; v < P.rows(); ++v) {
        const double sx = std::sin(std::numbers::pi * bx * P(v, 0) / length);
        const double sy = std::sin(std::numbers::pi * by * P(v, 1) / width);
        // Turned a quarter about x, so the strip lies in the xz plane and its bumps point up (+y,
        // the camera's up): (x, y, 0) goes to (x, bump, -y), a rotation, so faces stay outwards.
        const double y = P(v, 1);
        P(v, 1) = bump * sx * sx * sy * sy;
        P(v, 2) = -y;
    }
    strip.set_positions(P);
    return strip;
}

Mesh cube(int n, double size) {
    require_positive(n, "cube", "n");
    Welder welder;
    std::vector<std::array<int, 3>> T;
    // Each side: origin o and in-plane axes u, v with u x v pointing outwards.
    const Vector3d X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    const struct Side {
        Vector3d o, u, v;
    } sides[6] = {{Vector3d(-1, -1, 1), 2 * X, 2 * Y}, {Vector3d(-1, 1, -1), 2 * X, -2 * Y},
                  {Vector3d(1, -1, -1), 2 * Y, 2 * Z}, {Vector3d(-1, 1, -1), -2 * Y, 2 * Z},
                  {Vector3d(-1, 1, -1), 2 * Z, 2 * X}, {Vector3d(-1, -1, -1), 2 * X, 2 * Z}};
    for (const Side& s : sides) {
        const auto at = [&](int i, int j) {
            const Vector3d p = s.o + s.u * (double(i) / n) + s.v * (double(j) / n);
            return Vector3d(p * (size / 2));
        };
        add_welded_patch(welder, T, at, n, n);
    }
    return Mesh(to_matrix(welder.points), to_matrix(T));
}

Mesh torus(int nu, int nv, double R, double r) {
    if (nu < 3 || nv < 3) {
        throw InvalidInputException("torus: nu and nv must be at least 3, got " +
                                    std::to_string(nu) + " and " + std::to_string(nv));
    }
    std::vector<Vector3d> P;
    for (int i = 0; i < nu; ++i) {
        const double u = 2 * std::numbers::pi * i / nu;
        for (int j = 0; j < nv; ++j) {
            const double v = 2 * std::numbers::pi * j / nv;
            P.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                           r * std::sin(v));
        }
    }
    std::vector<std::array<int, 3>> T;
    for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
            const int a = i * nv + j, b = ((i + 1) % nu) * nv + j;
            const int c = i * nv + (j + 1) % nv, d = ((i + 1) % nu) * nv + (j + 1) % nv;
            T.push_back({a, b, d});
            T.push_back({a, d, c});
        }
    }
    return Mesh(to_matrix(P), to_matrix(T));
}

Mesh bar(int segments, double length, double width) {
    require_positive(segments, "bar", "segments");
    // A cube with `segments` cells along z and 2 across, then stretched.
    Welder welder;
    std::vector<std::array<int, 3>> T;
    const int nx = 2, nz = segments;
    auto quad_strip = [&](const auto& at, int nu, int nv) {
        add_welded_patch(welder, T, at, nu, nv);
    };
    const double h = width / 2;
    auto x = [&](int i) { return -h + width * i / nx; };
    auto z = [&](int j) { return length * j / nz; };
    // Four long sides, each with u across and v along z, oriented outwards.
    quad_strip([&](int i, int j) { return Vector3d(x(i), -h, z(j)); }, nx, nz);      // y = -h
    quad_strip([&](int i, int j) { return Vector3d(h, x(i), z(j)); }, nx, nz);       // x = +h
    quad_strip([&](int i, int j) { return Vector3d(-x(i), h, z(j)); }, nx, nz);      // y = +h
    quad_strip([&](int i, int j) { return Vector3d(-h, -x(i), z(j)); }, nx, nz);     // x = -h
    quad_strip([&](int i, int j) { return Vector3d(x(i), -x(j), 0.0); }, nx, nx);    // z = 0
    quad_strip([&](int i, int j) { return Vector3d(x(i), x(j), length); }, nx, nx);  // z = L
    return Mesh(to_matrix(welder.points), to_matrix(T));
}

}  // namespace lapedit

namespace lapedit {
namespace {

// The quads of a mesh whose faces come in pairs (a b d) (a d c), one pair per cell.
Mesh as_quads(const Mesh& paired) {
    const MatrixXi& F = paired.faces();
    std::vector<int> offsets{0}, corners;
    corners.reserve(2 * static_cast<std::size_t>(F.rows()));
    for (Eigen::Index f = 0; f + 1 < F.rows(); f += 2) {
        corners.insert(corners.end(), {F(f, 0), F(f, 1), F(f, 2), F(f + 1, 2)});
        offsets.push_back(static_cast<int>(corners.size()));
    }
    return polygon_mesh(paired.positions(), std::move(offsets), std::move(corners));
}

}  // namespace

Mesh quad_grid(int nx, int ny, double sx, double sy) {
    return as_quads(grid(nx, ny, sx, sy));
}

Mesh quad_cube(int n, double size) {
    return as_quads(cube(n, size));
}

Mesh quad_torus(int nu, int nv, double R, double r) {
    return as_quads(torus(nu, nv, R, r));
}

Mesh quad_bar(int segments, double length, double width) {
    return as_quads(bar(segments, length, width));
}

Mesh quad_sphere(int n, double radius) {
    Mesh sphere = quad_cube(n, 2.0);
    MatrixXd V = sphere.positions();
    for (Eigen::Index v = 0; v < V.rows(); ++v)
        V.row(v) *= radius / V.row(v).norm();
    sphere.set_positions(V);
    return sphere;
}

}  // namespace lapedit
