#include "engine/geometry/mesh/subdivision.h"

#include <algorithm>
#include <utility>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

Mesh midpoint_subdivision(const Mesh& mesh) {
    if (mesh.num_faces() == 0) {
        throw InvalidInputException("midpoint_subdivision: the mesh has no faces");
    }
    const Topology& t = mesh.topology();
    const MatrixXd& V = mesh.positions();
    const MatrixXi& F = mesh.faces();
    const int nv = mesh.num_vertices();
    const int ne = t.num_edges();
    MatrixXd U(nv + ne, 3);
    U.topRows(nv) = V;
    for (int e = 0; e < ne; ++e)
        U.row(nv + e) = 0.5 * (V.row(t.edges(e, 0)) + V.row(t.edges(e, 1)));
    // The edges are sorted lexicographically by (smaller id, larger id): a binary search
    // finds each face side's midpoint.
    auto midpoint = [&](int a, int b) {
        const std::pair<int, int> key = std::minmax(a, b);
        int lo = 0, hi = ne;
        while (lo < hi) {
            const int mid = (lo + hi) / 2;
            const std::pair<int, int> at{t.edges(mid, 0), t.edges(mid, 1)};
            if (at < key)
                lo = mid + 1;
            else
                hi = mid;
        }
        return nv + lo;
    };
    MatrixXi G(4 * F.rows(), 3);
    for (int f = 0; f < F.rows(); ++f) {
        const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
        const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        G.row(4 * f + 0) << a, ab, ca;
        G.row(4 * f + 1) << ab, b, bc;
        G.row(4 * f + 2) << ca, bc, c;
        G.row(4 * f + 3) << ab, bc, ca;
    }
    return Mesh(std::move(U), std::move(G));
}

}  // namespace lapedit
