#include "app/lapedit/bench_linear.h"

#include <memory>

#include "app/lapedit/bench_timing.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"

namespace lapedit {

namespace {

// One algorithm's functions over its data, the parts a LinearMethod is made of.
template <class Data>
struct LinearAlgorithm {
    void (*precompute)(const Mesh&, const std::vector<int>&, SolverBackend, Data&);
    const Factorization& (*factor)(const Data&);
    MatrixXd (*solve)(const Data&, const MatrixXd&);
    MatrixXd (*rhs)(const Data&);
    //! The low-rank anchor change (null: the method has none) and the anchors it changes.
    bool (*change)(const Mesh&, Data&, const std::vector<int>&, int) = nullptr;
    const std::vector<int>& (*anchors)(const Data&) = nullptr;
};

// An anchor added (v >= 0) or removed (index -1 - v) by the method's low-rank correction of
// the prepared factor (no factorization).
template <class Data>
void change_anchor(const Mesh& mesh, const LinearAlgorithm<Data>& a, Data& d, int v) {
    std::vector<int> anchors = a.anchors(d);
    if (v >= 0)
        anchors.push_back(v);
    else
        anchors.erase(anchors.begin() + (-1 - v));
    if (!a.change(mesh, d, anchors, kMaxChangedAnchors))
        throw SolverException("lapedit bench: the anchor change needs a precompute");
}

template <class Data>
LinearMethod linear_method(const Mesh& mesh, const LinearAlgorithm<Data>& a) {
    auto d = std::make_shared<Data>();
    LinearMethod m;
    m.prepare = [&mesh, a, d](const std::vector<int>& anchors, SolverBackend b) {
        a.precompute(mesh, anchors, b, *d);
    };
    m.factor = [a, d]() -> const Factorization& { return a.factor(*d); };
    m.solve = [a, d](const MatrixXd& T) { return a.solve(*d, T); };
    m.basis = [d](const std::vector<BasisBlock>& b, HandleBasis& h) {
        return handle_basis_precompute(*d, b, h);
    };
    m.rhs = [a, d] { return a.rhs(*d); };
    if (a.change) {
        m.add_anchor = [&mesh, a, d](int v) { change_anchor(mesh, a, *d, v); };
        m.remove_anchor = [&mesh, a, d](int i) { change_anchor(mesh, a, *d, -1 - i); };
        m.update_basis = [d](const std::vector<int>& old, const std::vector<BasisBlock>& b,
                             HandleBasis& h) { return handle_basis_update(*d, old, b, h); };
    }
    return m;
}

template <class Data>
MatrixXd random_rhs(const Data& d) {
    return MatrixXd::Random(static_cast<Eigen::Index>(d.system.unknown.size()), 3);
}

template <class Data>
const Factorization& system_factor(const Data& d) {
    return d.system.solver;
}

// A precompute that reads EditingOptions, with the default options but the backend.
template <class Data,
          void (*precompute)(const Mesh&, const std::vector<int>&, const EditingOptions&, Data&)>
void with_backend(const Mesh& mesh, const std::vector<int>& anchors, SolverBackend b, Data& d) {
    EditingOptions o;
    o.backend = b;
    precompute(mesh, anchors, o, d);
}

LinearAlgorithm<LeastSquaresEditingData> least_squares() {
    using D = LeastSquaresEditingData;
    return {with_backend<D, least_squares_editing_precompute>,
            [](const D& d) -> const Factorization& { return d.solver; },
            least_squares_editing_solve,
            [](const D& d) { return MatrixXd(d.Lt_delta); },
            least_squares_editing_change_anchors,
            [](const D& d) -> const std::vector<int>& { return d.anchors; }};
}

LinearAlgorithm<HardEditingData> hard() {
    using D = HardEditingData;
    return {with_backend<D, hard_editing_precompute>,
            system_factor<D>,
            hard_editing_solve,
            random_rhs<D>,
            hard_editing_change_anchors,
            [](const D& d) -> const std::vector<int>& { return d.anchors; }};
}

LinearAlgorithm<BilaplacianData> bilaplacian() {
    using D = BilaplacianData;
    auto precompute = [](const Mesh& m, const std::vector<int>& a, SolverBackend b, D& d) {
        BilaplacianOptions o;
        o.backend = b;
        bilaplacian_precompute(m, a, {}, o, d);
    };
    return {precompute,
            system_factor<D>,
            bilaplacian_solve,
            random_rhs<D>,
            bilaplacian_change_handles,
            [](const D& d) -> const std::vector<int>& { return d.handles; }};
}

void linear_prepare_figures(LinearMethod& m, const std::vector<int>& anchors,
                            const BenchContext& ctx, LinearFigures& r) {
    const double total = time_once([&] { m.prepare(anchors, SolverBackend::Cholmod); });
    factor_figures(total, m.factor(), ctx, r);
}

// The drag frames through the basis (product, normals, buffer), then the method's own solve
// of the last frame against the basis's.
void linear_frame_figures(const Mesh& mesh, const Controls& c, LinearMethod& m,
                          const HandleBasis& basis, VertexNormalsData& nd, const BenchContext& ctx,
                          LinearFigures& r) {
    const std::vector<int> anchors = c.anchors();
    std::vector<double> product, normals, buffer;
    MatrixXd X, N;
    std::vector<float> floats;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd T = frame_targets(mesh, c, anchors, f, ctx.frames);
        product.push_back(time_once([&] { X = basis_frame(basis, T); }));
        normals.push_back(normals_time(nd, X, N));
        buffer.push_back(buffer_time(X, N, floats));
    }
    r.product = median(product);
    r.normals = median(normals);
    r.buffer = median(buffer);
    const MatrixXd T = frame_targets(mesh, c, anchors, ctx.frames - 1, ctx.frames);
    MatrixXd direct;
    r.sweep_frame = time_best(3, [&] { direct = m.solve(T); });
    r.basis_difference = (X - direct).norm() / direct.norm();
}

// Adding the extra anchor (a 27th, fixed) and removing it again, until frames run with the
// new structure (basis and offset included). Methods with a low-rank path correct the factor
// and the basis of the frames in place (no solve); the others prepare the new structure in
// full. The full prepare of the 26-anchor structure is the one measured before.
void linear_anchor_change_figures(const Mesh& mesh, const Controls& c, LinearMethod& m,
                                  HandleBasis& basis, LinearFigures& r) {
    const std::vector<int> anchors = c.anchors();
    std::vector<int> added = anchors;
    added.push_back(c.extra);
    r.remove_full = r.prepare();
    if (m.add_anchor) {
        auto update = [&](const std::vector<int>& old) {
            if (!m.update_basis(old, handle_blocks(c), basis))
                throw SolverException("lapedit bench: the basis update needs a precompute");
        };
        r.add = time_once([&] {
            m.add_anchor(c.extra);
            update(anchors);
        });
        r.remove = time_once([&] {
            m.remove_anchor(static_cast<int>(anchors.size()));
            update(added);
        });
    }
    r.add_full = time_once([&] {
        m.prepare(added, SolverBackend::Cholmod);
        HandleBasis b;
        basis_with_offset(m.basis, m.solve, handle_blocks(c), rows_of(mesh.positions(), added), b);
    });
    if (!m.add_anchor) {
        r.add = r.add_full;
        r.remove = r.remove_full;
    }
}

// Eigen's stock SimplicialLLT (AMD) on the same matrix: analyse + factor, and its solve.
void eigen_figures(LinearMethod& m, const std::vector<int>& anchors, LinearFigures& r) {
    m.prepare(anchors, SolverBackend::SimplicialLLT);
    r.eigen_factor = m.factor().analyze_seconds() + m.factor().factor_seconds();
    const MatrixXd B = m.rhs();
    r.eigen_solve = time_best(3, [&] { m.factor().solve(B, SolveKernel::Backend); });
}

}  // namespace

std::optional<LinearMethod> linear_algorithm(EditingMethod method, const Mesh& mesh) {
    switch (method) {
        case EditingMethod::LeastSquares:
            return linear_method(mesh, least_squares());
        case EditingMethod::Hard:
            return linear_method(mesh, hard());
        case EditingMethod::Bilaplacian:
            return linear_method(mesh, bilaplacian());
        default:
            return std::nullopt;
    }
}

LinearFigures measure_linear(const Mesh& mesh, const Controls& c, LinearMethod& m,
                             VertexNormalsData& nd, const BenchContext& ctx) {
    LinearFigures r;
    const std::vector<int> anchors = c.anchors();
    linear_prepare_figures(m, anchors, ctx, r);
    HandleBasis basis;
    const MatrixXd rest_targets = rows_of(mesh.positions(), anchors);
    r.basis = time_once([&] {
        if (!basis_with_offset(m.basis, m.solve, handle_blocks(c), rest_targets, basis))
            throw SolverException("lapedit bench: the handle basis exceeds its byte cap");
    });
    linear_frame_figures(mesh, c, m, basis, nd, ctx, r);
    linear_anchor_change_figures(mesh, c, m, basis, r);
    eigen_figures(m, anchors, r);
    return r;
}

}  // namespace lapedit
