#include "app/lapedit/bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <new>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/lapedit/bench_cgal.h"
#include "app/lapedit/bench_machine.h"
#include "app/lapedit/bench_plot.h"
#include "app/lapedit/bench_ui.h"
#include "engine/geometry/arap.h"
#include "engine/geometry/bilaplacian_editing.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/factorization.h"
#include "engine/geometry/handle_basis.h"
#include "engine/geometry/io.h"
#include "engine/geometry/laplacian_editing.h"
#include "engine/geometry/normals.h"
#include "engine/geometry/subdivision.h"

namespace lapedit {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kBenchUsage =
    "usage: lapedit bench [--quick] [--sizes 1|2|3] [--frames N] [--mesh FILE.off]\n"
    "                     [--json[=FILE]] [--plot FILE.png]\n"
    "  --quick      26K only, 20 frames (the ctest smoke test)\n"
    "  --sizes k    the first k of 26K, 104K, 416K (default 3)\n"
    "  --json       JSON on stdout instead of the table; --json=FILE writes it to FILE\n"
    "  --plot FILE  drag frame time against vertex count, log-log, as PNG\n";

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

template <class F>
double time_once(F&& f) {
    const auto start = Clock::now();
    f();
    return seconds_since(start);
}

template <class F>
double time_best(int repeats, F&& f) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r)
        best = std::min(best, time_once(f));
    return best;
}

double median(std::vector<double> v) {
    if (v.empty())
        return kNaN;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Issue 10's controls: 26 points evenly spaced on the bounding box's centre line along the
// longest axis, each taken by its nearest vertex; the lower 20 fixed, the upper 6 handles.
// `extra` is a 27th, between the last two handles, for the add/remove-one-anchor figures.
struct Controls {
    std::vector<int> fixed, handles;
    int extra = -1;
    int axis = 0;
    std::vector<int> anchors() const {
        std::vector<int> a = fixed;
        a.insert(a.end(), handles.begin(), handles.end());
        return a;
    }
};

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

// Targets of drag frame f of `frames`: the first handle (anchor 20) moved sideways by up to 5 %
// of the bounding-box diagonal, every other anchor at rest.
MatrixXd frame_targets(const Mesh& mesh, const Controls& c, const std::vector<int>& anchors, int f,
                       int frames) {
    MatrixXd T = rows_of(mesh.positions(), anchors);
    Eigen::RowVector3d dir = Eigen::RowVector3d::Zero();
    dir[(c.axis + 1) % 3] = 1;
    T.row(c.fixed.size()) += (0.05 * mesh.bounding_box_diagonal() * (f + 1) / frames) * dir;
    return T;
}

// What the SolveService does to a solve's result before the UI uploads it: the vertex normals
// (as the editor's normals callback, from the incidence the Editor builds once per mesh) and
// the float copies the GPU buffers take.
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

// One linear method's figures at one size (seconds unless named otherwise).
struct LinearFigures {
    double assemble = kNaN, analyze = kNaN, factor = kNaN, basis = kNaN;
    double add = kNaN, add_full = kNaN, remove = kNaN, remove_full = kNaN;
    double product = kNaN, normals = kNaN, buffer = kNaN;  // per frame, median
    double sweep_frame = kNaN;                             // the method's own solve
    double nnz = kNaN, limit = kNaN;                       // entries of L; 12-byte limit
    double eigen_factor = kNaN, eigen_solve = kNaN;        // SimplicialLLT analyse+factor, solve
    double basis_difference = kNaN;                        // vs the method's solve, relative
    double prepare() const { return assemble + analyze + factor + basis; }
    double frame() const { return product + normals + buffer; }
};

struct ArapFigures {
    double assemble = kNaN, analyze = kNaN, factor = kNaN;
    double add = kNaN, add_full = kNaN, remove = kNaN, remove_full = kNaN;
    double local = kNaN, global = kNaN, sweep = kNaN, normals = kNaN;
    double frame = kNaN;  // the whole arap_solve of a drag frame (1 iteration), median
    double nnz = kNaN, limit = kNaN;
    double cgal_preprocess = kNaN, cgal_deform = kNaN;
    double prepare() const { return assemble + analyze + factor; }
};

// CHOLMOD's two factor layouts on the least-squares matrix (OpenBLAS under the supernodal
// one), and what Auto picks.
struct LayoutFigures {
    double analyze = kNaN, factor = kNaN, sweep = kNaN, backend_solve = kNaN;
};
struct CholmodFigures {
    LayoutFigures supernodal, simplicial;
    bool auto_supernodal = false;
};

// A handle group dragged through the least-squares basis: the region (every vertex in the top
// 4 % along the longest axis) as one affine block, 4 columns, against one column per vertex.
struct RegionFigures {
    int vertices = 0;
    double basis = kNaN, frame = kNaN;  // precompute of the 4 columns; one frame (median)
    double per_vertex_bytes = kNaN;     // G with one column per region vertex
    double difference = kNaN;           // vs the method's solve, relative
};

// The vertex normals of a frame: the incidence built once per mesh, the one-off serial pass
// over the faces (what every frame ran before), and the gather on 1 and 2 threads.
struct NormalsFigures {
    double precompute = kNaN, serial = kNaN, gather1 = kNaN, gather2 = kNaN;
};

struct SizeFigures {
    int vertices = 0;
    std::string label;
    NormalsFigures normals;
    UiFrameFigures ui;  // measured at the run's largest size only
    bool ui_measured = false;
    std::vector<std::string> skipped;  // the parts that could not be measured, and why
    LinearFigures ls, hard, bilap;
    CholmodFigures cholmod;
    RegionFigures region;
    ArapFigures arap;
    double session_peak_gb = kNaN;
};

struct BenchContext {
    double bandwidth_gbs = 0;
    int frames = 100;
    bool cgal = false;
};

double limit_seconds(double nnz, const BenchContext& ctx) {
    return 2.0 * 12.0 * nnz / (ctx.bandwidth_gbs * 1e9);
}

// The handle basis of one linear method: one single-handle block per handle anchor.
std::vector<BasisBlock> handle_blocks(const Controls& c) {
    std::vector<BasisBlock> blocks;
    for (size_t k = 0; k < c.handles.size(); ++k)
        blocks.push_back(single_handle_block(static_cast<int>(c.fixed.size() + k)));
    return blocks;
}

// A linear method seen by the bench: prepare a structure (anchors), its factor, its solve.
struct LinearMethod {
    std::function<void(const std::vector<int>& anchors, SolverBackend backend)> prepare;
    std::function<const Factorization&()> factor;
    std::function<MatrixXd(const MatrixXd& T)> solve;
    std::function<bool(const std::vector<BasisBlock>&, HandleBasis&)> basis;
    std::function<MatrixXd()> rhs;  // a right-hand side of the factored system (for the stock
                                    // solve)
    // Rank-1 anchor changes of the prepared structure, where the method has them (else empty).
    std::function<void(int vertex)> add_anchor;
    std::function<void(int index)> remove_anchor;
    // The basis corrected after such a change (handle_basis_update), from the anchors before.
    std::function<bool(const std::vector<int>& old, const std::vector<BasisBlock>&, HandleBasis&)>
        update_basis;
};

// Prepare (split), basis, drag frames, sweep frame, add/remove one anchor, the references.
LinearFigures measure_linear(const Mesh& mesh, const Controls& c, LinearMethod& m,
                             VertexNormalsData& nd, const BenchContext& ctx) {
    LinearFigures r;
    const std::vector<int> anchors = c.anchors();
    const double total = time_once([&] { m.prepare(anchors, SolverBackend::Cholmod); });
    r.analyze = m.factor().analyze_seconds();
    r.factor = m.factor().factor_seconds();
    r.assemble = total - r.analyze - r.factor;
    r.nnz = static_cast<double>(m.factor().factor_nonzeros());
    r.limit = limit_seconds(r.nnz, ctx);
    HandleBasis basis;
    const MatrixXd rest_targets = rows_of(mesh.positions(), anchors);
    r.basis = time_once([&] {
        if (!m.basis(handle_blocks(c), basis))
            throw SolverException("lapedit bench: the handle basis exceeds its byte cap");
        handle_basis_set_offset(basis, m.solve(handle_basis_masked_targets(basis, rest_targets)),
                                rest_targets);
    });
    std::vector<double> product, normals, buffer;
    MatrixXd X, N;
    std::vector<float> floats;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd T = frame_targets(mesh, c, anchors, f, ctx.frames);
        product.push_back(
            time_once([&] { X = handle_basis_solve(basis, handle_basis_coefficients(basis, T)); }));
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

    // Adding the extra anchor (a 27th, fixed) and removing it again, until frames run with the
    // new structure (basis and offset included). Methods with a rank-1 path update the factor
    // in place; the others prepare the new structure in full. The full prepare of the 26-anchor
    // structure is the one measured above.
    auto rebuild_basis = [&] {
        HandleBasis b;
        m.basis(handle_blocks(c), b);
        handle_basis_set_offset(b, m.solve(handle_basis_masked_targets(b, rest_targets)),
                                rest_targets);
    };
    std::vector<int> added = anchors;
    added.push_back(c.extra);
    r.remove_full = r.prepare();
    if (m.add_anchor && m.update_basis) {
        // The basis of the frames above corrected, no solve: drag frames run right after.
        r.add = time_once([&] {
            m.add_anchor(c.extra);
            if (!m.update_basis(anchors, handle_blocks(c), basis))
                throw SolverException("lapedit bench: the basis update needs a precompute");
        });
        r.remove = time_once([&] {
            m.remove_anchor(static_cast<int>(anchors.size()));
            if (!m.update_basis(added, handle_blocks(c), basis))
                throw SolverException("lapedit bench: the basis update needs a precompute");
        });
    } else if (m.add_anchor) {
        r.add = time_once([&] {
            m.add_anchor(c.extra);
            HandleBasis b;
            m.basis(handle_blocks(c), b);
            const MatrixXd T27 = rows_of(mesh.positions(), added);
            handle_basis_set_offset(b, m.solve(handle_basis_masked_targets(b, T27)), T27);
        });
        r.remove = time_once([&] {
            m.remove_anchor(static_cast<int>(anchors.size()));
            rebuild_basis();
        });
    }
    r.add_full = time_once([&] {
        m.prepare(added, SolverBackend::Cholmod);
        HandleBasis b;
        m.basis(handle_blocks(c), b);
        const MatrixXd T27 = rows_of(mesh.positions(), added);
        handle_basis_set_offset(b, m.solve(handle_basis_masked_targets(b, T27)), T27);
    });
    if (!m.add_anchor) {
        r.add = r.add_full;
        r.remove = r.remove_full;
    }

    // Eigen's stock SimplicialLLT (AMD) on the same matrix: analyse + factor, and its solve.
    m.prepare(anchors, SolverBackend::SimplicialLLT);
    r.eigen_factor = m.factor().analyze_seconds() + m.factor().factor_seconds();
    const MatrixXd B = m.rhs();
    r.eigen_solve = time_best(3, [&] { m.factor().solve(B, SolveKernel::Backend); });
    return r;
}

ArapFigures measure_arap(const Mesh& mesh, const Controls& c, VertexNormalsData& nd,
                         const BenchContext& ctx) {
    ArapFigures r;
    const std::vector<int> anchors = c.anchors();
    ArapOptions o;
    o.iterations = 1;
    ArapData data;
    const double total = time_once([&] { arap_precompute(mesh, anchors, {}, o, data); });
    r.analyze = data.system.solver.analyze_seconds();
    r.factor = data.system.solver.factor_seconds();
    r.assemble = total - r.analyze - r.factor;
    r.nnz = static_cast<double>(data.system.solver.factor_nonzeros());
    r.limit = limit_seconds(r.nnz, ctx);
    std::vector<double> local, global, normals, frame;
    MatrixXd N;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd T = frame_targets(mesh, c, anchors, f, ctx.frames);
        ArapResult a;
        // The frame includes the first local step, warm from the previous frame's rotations.
        frame.push_back(time_once([&] { a = arap_solve(data, T, 1); }));
        local.push_back(a.local_seconds[0]);
        global.push_back(a.global_seconds[0]);
        normals.push_back(normals_time(nd, a.positions, N));
    }
    r.local = median(local);
    r.global = median(global);
    r.normals = median(normals);
    r.frame = median(frame);
    const MatrixXd rhs = MatrixXd::Random(static_cast<Eigen::Index>(data.system.unknown.size()), 3);
    r.sweep = time_best(5, [&] { data.system.solver.solve(rhs); });

    std::vector<int> added = anchors;
    added.push_back(c.extra);
    // The handle added and removed again by a correction of the global step's factor
    // (arap_change_handles), against full prepares (the removal's is the 26-anchor prepare
    // measured above).
    auto change = [&](const std::vector<int>& handles) {
        if (!arap_change_handles(mesh, data, handles))
            throw SolverException("lapedit bench: the ARAP handle change needs a precompute");
    };
    r.add = time_once([&] { change(added); });
    r.remove = time_once([&] { change(anchors); });
    r.add_full = time_once([&] { arap_precompute(mesh, added, {}, o, data); });
    r.remove_full = r.prepare();

    if (ctx.cgal) {
        const MatrixXd T = frame_targets(mesh, c, anchors, ctx.frames - 1, ctx.frames);
        const CgalArapTimes cgal =
            cgal_arap_times(mesh, c.fixed, c.handles, T.bottomRows(c.handles.size()));
        r.cgal_preprocess = cgal.preprocess_s;
        r.cgal_deform = cgal.deform_s;
    }
    return r;
}

// The least-squares matrix LᵀL + w² SᵀS of the 26 anchors, factored in both layouts.
CholmodFigures measure_cholmod_layouts(const LeastSquaresEditingData& d) {
    const SparseMatrix& A = d.A;  // the factored matrix (no isolated vertex pins here)
    CholmodFigures r;
    const MatrixXd B = d.Lt_delta;
    auto measure = [&](CholmodLayout layout, LayoutFigures& f) {
        Factorization F(SolverBackend::Cholmod, layout);
        F.compute(A);
        f.analyze = F.analyze_seconds();
        f.factor = F.factor_seconds();
        f.sweep = time_best(3, [&] { F.solve(B); });
        f.backend_solve = time_best(3, [&] { F.solve(B, SolveKernel::Backend); });
    };
    measure(CholmodLayout::Supernodal, r.supernodal);
    measure(CholmodLayout::Simplicial, r.simplicial);
    r.auto_supernodal = d.solver.supernodal();
    return r;
}

RegionFigures measure_region(const Mesh& mesh, const Controls& c, const BenchContext& ctx) {
    const MatrixXd& V = mesh.positions();
    const double lo = V.col(c.axis).minCoeff(), hi = V.col(c.axis).maxCoeff();
    std::vector<int> anchors = c.fixed;
    std::vector<int> region;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (V(v, c.axis) > hi - 0.04 * (hi - lo) &&
            std::find(anchors.begin(), anchors.end(), v) == anchors.end()) {
            region.push_back(static_cast<int>(anchors.size()));
            anchors.push_back(v);
        }
    }
    RegionFigures r;
    r.vertices = static_cast<int>(region.size());
    r.per_vertex_bytes = 8.0 * mesh.num_vertices() * region.size();
    LeastSquaresEditingData d;
    least_squares_editing_precompute(mesh, anchors, {}, d);
    MatrixXd P = rows_of(V, std::vector<int>(anchors.begin() + c.fixed.size(), anchors.end()));
    P.rowwise() -= P.colwise().mean().eval();
    const MatrixXd rest = rows_of(V, anchors);
    HandleBasis basis;
    r.basis = time_once([&] {
        handle_basis_precompute(d, {affine_region_block(region, P)}, basis);
        handle_basis_set_offset(
            basis, least_squares_editing_solve(d, handle_basis_masked_targets(basis, rest)), rest);
    });
    // The region rotated about the axis through its centroid and lifted, a little more each
    // frame.
    const Eigen::RowVector3d centroid =
        rows_of(V, std::vector<int>(anchors.begin() + c.fixed.size(), anchors.end()))
            .colwise()
            .mean();
    std::vector<double> frames;
    MatrixXd X, T = rest;
    for (int f = 0; f < ctx.frames; ++f) {
        Eigen::Vector3d axis = Eigen::Vector3d::Zero();
        axis[(c.axis + 1) % 3] = 1;
        const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * (f + 1) / ctx.frames, axis).matrix();
        for (const int j : region) {
            const Eigen::RowVector3d p = V.row(anchors[j]) - centroid;
            T.row(j) = centroid + p * R.transpose();
        }
        frames.push_back(time_once([&] {
            if (!handle_basis_frame(basis, T, X))
                throw SolverException("lapedit bench: the region's frame was refused");
        }));
    }
    r.frame = median(frames);
    const MatrixXd direct = least_squares_editing_solve(d, T);
    r.difference = (X - direct).norm() / direct.norm();
    return r;
}

// The bench's editing session for the peak memory: 26 anchors, least squares (prepare, basis,
// frames), then ARAP (prepare, frames), both kept as the SolveService's cache keeps them.
double session_peak_gb(const Mesh& mesh, const Controls& c, VertexNormalsData& nd,
                       const BenchContext& ctx) {
    reset_peak_memory();
    const std::vector<int> anchors = c.anchors();
    LeastSquaresEditingData ls;
    least_squares_editing_precompute(mesh, anchors, {}, ls);
    HandleBasis basis;
    handle_basis_precompute(ls, handle_blocks(c), basis);
    const MatrixXd rest_targets = rows_of(mesh.positions(), anchors);
    handle_basis_set_offset(
        basis, least_squares_editing_solve(ls, handle_basis_masked_targets(basis, rest_targets)),
        rest_targets);
    MatrixXd N;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd X = handle_basis_solve(
            basis,
            handle_basis_coefficients(basis, frame_targets(mesh, c, anchors, f, ctx.frames)));
        normals_time(nd, X, N);
    }
    ArapOptions o;
    o.iterations = 1;
    ArapData arap;
    arap_precompute(mesh, anchors, {}, o, arap);
    for (int f = 0; f < ctx.frames; ++f) {
        const ArapResult a = arap_solve(arap, frame_targets(mesh, c, anchors, f, ctx.frames), 1);
        normals_time(nd, a.positions, N);
    }
    return static_cast<double>(peak_memory_bytes()) / 1e9;
}

NormalsFigures measure_normals(const Mesh& mesh, VertexNormalsData& nd) {
    NormalsFigures r;
    r.precompute = time_once([&] { vertex_normals_precompute(mesh, nd); });
    MatrixXd X = mesh.positions(), N;
    X.col(0) += 1e-3 * X.col(1);
    auto med = [&](auto&& f) {
        std::vector<double> t;
        for (int k = 0; k < 11; ++k)
            t.push_back(time_once(f));
        return median(t);
    };
    r.serial = med([&] { N = vertex_normals(mesh, X); });
    r.gather1 = med([&] { N = vertex_normals(nd, X, 1); });
    r.gather2 = med([&] { N = vertex_normals(nd, X, 2); });
    return r;
}

// Runs one part of a size's measurements; a part that fails (out of memory, a solver error)
// leaves its figures unmeasured and says why instead of ending the run.
template <class F>
void guarded(SizeFigures& s, const std::string& part, F&& f) {
    const size_t before = s.skipped.size();
    try {
        f();
    } catch (const std::bad_alloc&) {
        s.skipped.push_back(part + ": out of memory");
    } catch (const std::exception& e) {
        s.skipped.push_back(part + ": " + e.what());
    }
    if (s.skipped.size() > before)
        std::cerr << "lapedit bench: " << s.label << ": skipped " << s.skipped.back() << "\n";
}

SizeFigures measure_size(const Mesh& mesh, const std::string& label, bool largest,
                         const BenchContext& ctx) {
    SizeFigures s;
    s.vertices = mesh.num_vertices();
    s.label = label;
    const Controls c = make_controls(mesh);
    VertexNormalsData nd;
    s.normals = measure_normals(mesh, nd);
    std::cerr << "lapedit bench: " << label << " (" << s.vertices << " vertices): session\n";
    guarded(s, "session peak memory",
            [&] { s.session_peak_gb = session_peak_gb(mesh, c, nd, ctx); });

    EditingOptions eo;
    // An anchor added (v >= 0) or removed (index -1 - v) by the method's low-rank correction
    // of the prepared factor (no factorization).
    auto change_anchors = [&](auto change, auto& d, std::vector<int> a, int v) {
        if (v >= 0)
            a.push_back(v);
        else
            a.erase(a.begin() + (-1 - v));
        if (!change(mesh, d, a, 32))
            throw SolverException("lapedit bench: the anchor change needs a precompute");
    };
    guarded(s, "least squares", [&] {
        std::cerr << "lapedit bench: " << label << ": least squares\n";
        LeastSquaresEditingData d;
        LinearMethod m;
        m.prepare = [&](const std::vector<int>& a, SolverBackend b) {
            eo.backend = b;
            least_squares_editing_precompute(mesh, a, eo, d);
        };
        m.factor = [&]() -> const Factorization& { return d.solver; };
        m.solve = [&](const MatrixXd& T) { return least_squares_editing_solve(d, T); };
        m.basis = [&](const std::vector<BasisBlock>& b, HandleBasis& h) {
            return handle_basis_precompute(d, b, h);
        };
        m.rhs = [&] { return MatrixXd(d.Lt_delta); };
        m.add_anchor = [&](int v) {
            change_anchors(least_squares_editing_change_anchors, d, d.anchors, v);
        };
        m.remove_anchor = [&](int i) {
            change_anchors(least_squares_editing_change_anchors, d, d.anchors, -1 - i);
        };
        m.update_basis = [&](const std::vector<int>& old, const std::vector<BasisBlock>& b,
                             HandleBasis& h) { return handle_basis_update(d, old, b, h); };
        s.ls = measure_linear(mesh, c, m, nd, ctx);
        std::cerr << "lapedit bench: " << label << ": CHOLMOD layouts, a region drag\n";
        m.prepare(c.anchors(), SolverBackend::Cholmod);
        s.cholmod = measure_cholmod_layouts(d);
    });
    guarded(s, "region drag", [&] { s.region = measure_region(mesh, c, ctx); });
    guarded(s, "hard", [&] {
        std::cerr << "lapedit bench: " << label << ": hard\n";
        HardEditingData d;
        LinearMethod m;
        m.prepare = [&](const std::vector<int>& a, SolverBackend b) {
            eo.backend = b;
            hard_editing_precompute(mesh, a, eo, d);
        };
        m.factor = [&]() -> const Factorization& { return d.system.solver; };
        m.solve = [&](const MatrixXd& T) { return hard_editing_solve(d, T); };
        m.basis = [&](const std::vector<BasisBlock>& b, HandleBasis& h) {
            return handle_basis_precompute(d, b, h);
        };
        m.rhs = [&] {
            return MatrixXd(
                MatrixXd::Random(static_cast<Eigen::Index>(d.system.unknown.size()), 3));
        };
        m.add_anchor = [&](int v) { change_anchors(hard_editing_change_anchors, d, d.anchors, v); };
        m.remove_anchor = [&](int i) {
            change_anchors(hard_editing_change_anchors, d, d.anchors, -1 - i);
        };
        m.update_basis = [&](const std::vector<int>& old, const std::vector<BasisBlock>& b,
                             HandleBasis& h) { return handle_basis_update(d, old, b, h); };
        s.hard = measure_linear(mesh, c, m, nd, ctx);
    });
    guarded(s, "bi-Laplacian", [&] {
        std::cerr << "lapedit bench: " << label << ": bi-Laplacian\n";
        BilaplacianData d;
        BilaplacianOptions bo;
        LinearMethod m;
        m.prepare = [&](const std::vector<int>& a, SolverBackend b) {
            bo.backend = b;
            bilaplacian_precompute(mesh, a, {}, bo, d);
        };
        m.factor = [&]() -> const Factorization& { return d.system.solver; };
        m.solve = [&](const MatrixXd& T) { return bilaplacian_solve(d, T); };
        m.basis = [&](const std::vector<BasisBlock>& b, HandleBasis& h) {
            return handle_basis_precompute(d, b, h);
        };
        m.rhs = [&] {
            return MatrixXd(
                MatrixXd::Random(static_cast<Eigen::Index>(d.system.unknown.size()), 3));
        };
        m.add_anchor = [&](int v) { change_anchors(bilaplacian_change_handles, d, d.handles, v); };
        m.remove_anchor = [&](int i) {
            change_anchors(bilaplacian_change_handles, d, d.handles, -1 - i);
        };
        m.update_basis = [&](const std::vector<int>& old, const std::vector<BasisBlock>& b,
                             HandleBasis& h) { return handle_basis_update(d, old, b, h); };
        s.bilap = measure_linear(mesh, c, m, nd, ctx);
    });
    std::cerr << "lapedit bench: " << label << ": ARAP and CGAL\n";
    guarded(s, "ARAP", [&] { s.arap = measure_arap(mesh, c, nd, ctx); });
    if (largest) {
        std::cerr << "lapedit bench: " << label << ": UI frames, idle and while preparing\n";
        s.ui = ui_frame_figures(mesh, c.fixed, c.handles, 20);
        s.ui_measured = s.ui.skipped.empty();
        if (!s.ui_measured)
            s.skipped.push_back("UI frame: " + s.ui.skipped);
    }
    return s;
}

// ---- output ----

std::string fixed(double v, int digits) {
    if (!std::isfinite(v))
        return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}
std::string ms(double seconds) {
    return fixed(seconds * 1e3, seconds < 0.01 ? 2 : (seconds < 1 ? 1 : 0));
}

struct Target {
    std::string name, size;
    double value, target;
    std::string unit;
};

double ratio(double a, double b) {
    return a / b;
}

std::vector<Target> targets_of(const SizeFigures& s) {
    std::vector<Target> t;
    const std::string& z = s.label;
    t.push_back(
        {"least-squares drag frame (basis product + normals + buffer) vs the 12-byte "
         "limit of its factor",
         z, ratio(s.ls.frame(), s.ls.limit), 0.25, "ratio"});
    t.push_back({"hard-Laplacian drag frame vs Eigen's stock solve of the same system", z,
                 ratio(s.hard.frame(), s.hard.eigen_solve), 0.05, "ratio"});
    t.push_back({"bi-Laplacian drag frame vs Eigen's stock solve of the same system", z,
                 ratio(s.bilap.frame(), s.bilap.eigen_solve), 0.05, "ratio"});
    t.push_back({"one ARAP iteration (local + global) vs CGAL deform(1)", z,
                 ratio(s.arap.local + s.arap.global, s.arap.cgal_deform), 0.15, "ratio"});
    t.push_back({"ARAP preprocess vs CGAL preprocess", z,
                 ratio(s.arap.prepare(), s.arap.cgal_preprocess), 0.2, "ratio"});
    t.push_back(
        {"least-squares prepare (assemble + analyze + factor + basis) vs Eigen "
         "SimplicialLLT (AMD) analyze + factor",
         z, ratio(s.ls.prepare(), s.ls.eigen_factor), 0.3, "ratio"});
    const std::pair<const char*, const LinearFigures*> linear[] = {
        {"least squares", &s.ls}, {"hard", &s.hard}, {"bi-Laplacian", &s.bilap}};
    for (const auto& [name, f] : linear) {
        t.push_back({std::string("adding one anchor vs a full prepare (") + name + ")", z,
                     ratio(f->add, f->add_full), 0.05, "ratio"});
        t.push_back({std::string("removing one anchor vs a full prepare (") + name + ")", z,
                     ratio(f->remove, f->remove_full), 0.05, "ratio"});
    }
    t.push_back({"adding one anchor vs a full prepare (ARAP)", z,
                 ratio(s.arap.add, s.arap.add_full), 0.05, "ratio"});
    t.push_back({"removing one anchor vs a full prepare (ARAP)", z,
                 ratio(s.arap.remove, s.arap.remove_full), 0.05, "ratio"});
    t.push_back({"ARAP global-step sweep vs the 12-byte limit of its factor", z,
                 ratio(s.arap.sweep, s.arap.limit), 1.0, "ratio"});
    t.push_back(
        {"peak memory of the bench's editing session (26 anchors, least squares then "
         "ARAP)",
         z, s.session_peak_gb, s.vertices > 200000 ? 2.0 : 0.6, "GB"});
    if (s.ui_measured) {
        t.push_back({"UI frame (headless editor loop) while a factorization runs vs the idle frame",
                     z, ratio(s.ui.preparing_ms, s.ui.idle_ms), 1.5, "ratio"});
    }
    return t;
}

json number(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

json linear_json(const LinearFigures& f) {
    return {{"assemble_s", number(f.assemble)},
            {"analyze_s", number(f.analyze)},
            {"factor_s", number(f.factor)},
            {"basis_s", number(f.basis)},
            {"add_anchor_s", number(f.add)},
            {"add_anchor_full_prepare_s", number(f.add_full)},
            {"remove_anchor_s", number(f.remove)},
            {"remove_anchor_full_prepare_s", number(f.remove_full)},
            {"frame_basis_product_s", number(f.product)},
            {"frame_normals_s", number(f.normals)},
            {"frame_buffer_s", number(f.buffer)},
            {"frame_sweep_solve_s", number(f.sweep_frame)},
            {"factor_nonzeros", number(f.nnz)},
            {"limit_12_byte_s", number(f.limit)},
            {"eigen_simplicial_llt_factor_s", number(f.eigen_factor)},
            {"eigen_simplicial_llt_solve_s", number(f.eigen_solve)},
            {"basis_vs_solve_relative_difference", number(f.basis_difference)}};
}

json layout_json(const LayoutFigures& f) {
    return {{"analyze_s", number(f.analyze)},
            {"factor_s", number(f.factor)},
            {"sweep_solve_3_columns_s", number(f.sweep)},
            {"cholmod_solve2_3_columns_s", number(f.backend_solve)}};
}

json to_json(const std::vector<SizeFigures>& sizes, const BenchContext& ctx,
             const std::string& mesh_path) {
    json j;
    j["mesh"] = mesh_path;
    j["machine"] = {{"read_bandwidth_GBps", ctx.bandwidth_gbs},
                    {"bandwidth_threads", 2},
                    {"hardware_threads", std::thread::hardware_concurrency()}};
    j["frames"] = ctx.frames;
    j["cgal_available"] = ctx.cgal;
    j["sizes"] = json::array();
    j["targets"] = json::array();
    for (const SizeFigures& s : sizes) {
        const ArapFigures& a = s.arap;
        j["sizes"].push_back(
            {{"label", s.label},
             {"vertices", s.vertices},
             {"least_squares", linear_json(s.ls)},
             {"hard", linear_json(s.hard)},
             {"bilaplacian", linear_json(s.bilap)},
             {"arap",
              {{"assemble_s", number(a.assemble)},
               {"analyze_s", number(a.analyze)},
               {"factor_s", number(a.factor)},
               {"add_anchor_s", number(a.add)},
               {"remove_anchor_s", number(a.remove)},
               {"local_step_s", number(a.local)},
               {"global_step_s", number(a.global)},
               {"global_sweep_s", number(a.sweep)},
               {"frame_solve_s", number(a.frame)},
               {"frame_normals_s", number(a.normals)},
               {"factor_nonzeros", number(a.nnz)},
               {"limit_12_byte_s", number(a.limit)},
               {"cgal_preprocess_s", number(a.cgal_preprocess)},
               {"cgal_deform1_s", number(a.cgal_deform)}}},
             {"cholmod_layouts",
              {{"auto_picks_supernodal", s.cholmod.auto_supernodal},
               {"supernodal", layout_json(s.cholmod.supernodal)},
               {"simplicial", layout_json(s.cholmod.simplicial)}}},
             {"region_drag",
              {{"region_vertices", s.region.vertices},
               {"basis_4_columns_s", number(s.region.basis)},
               {"frame_s", number(s.region.frame)},
               {"one_column_per_vertex_bytes", number(s.region.per_vertex_bytes)},
               {"vs_solve_relative_difference", number(s.region.difference)}}},
             {"vertex_normals",
              {{"precompute_s", number(s.normals.precompute)},
               {"serial_pass_s", number(s.normals.serial)},
               {"gather_1_thread_s", number(s.normals.gather1)},
               {"gather_2_threads_s", number(s.normals.gather2)}}},
             {"ui_frame", s.ui_measured ? json{{"idle_ms", s.ui.idle_ms},
                                               {"preparing_ms", s.ui.preparing_ms},
                                               {"idle_frames", s.ui.idle_frames},
                                               {"preparing_frames", s.ui.preparing_frames},
                                               {"prepare_s", s.ui.prepare_s}}
                                        : json(nullptr)},
             {"skipped", s.skipped},
             {"session_peak_memory_GB", number(s.session_peak_gb)}});
        for (const Target& t : targets_of(s)) {
            j["targets"].push_back({{"name", t.name},
                                    {"size", t.size},
                                    {"value", number(t.value)},
                                    {"target", t.target},
                                    {"unit", t.unit},
                                    {"met", std::isfinite(t.value) && t.value <= t.target}});
        }
    }
    return j;
}

void print_table(std::ostream& out, const std::vector<SizeFigures>& sizes,
                 const BenchContext& ctx) {
    out << "read bandwidth (2 threads, 512 MB): " << fixed(ctx.bandwidth_gbs, 1) << " GB/s; "
        << ctx.frames << " drag frames per method; times in ms\n\n| figure |";
    for (const SizeFigures& s : sizes)
        out << " " << s.label << " (" << s.vertices << ") |";
    out << "\n|---|";
    for (size_t i = 0; i < sizes.size(); ++i)
        out << "---|";
    out << "\n";
    auto row = [&](const std::string& name,
                   const std::function<std::string(const SizeFigures&)>& get) {
        out << "| " << name << " |";
        for (const SizeFigures& s : sizes)
            out << " " << get(s) << " |";
        out << "\n";
    };
    const std::pair<const char*, LinearFigures SizeFigures::*> methods[] = {
        {"least squares", &SizeFigures::ls},
        {"hard", &SizeFigures::hard},
        {"bi-Laplacian", &SizeFigures::bilap}};
    for (const auto& [name, member] : methods) {
        const std::string n = name;
        row(n + ": prepare assemble / analyze / factor / basis", [&](const SizeFigures& s) {
            const LinearFigures& f = s.*member;
            return ms(f.assemble) + " / " + ms(f.analyze) + " / " + ms(f.factor) + " / " +
                   ms(f.basis);
        });
        row(n + ": add / remove one anchor", [&](const SizeFigures& s) {
            const LinearFigures& f = s.*member;
            return ms(f.add) + " / " + ms(f.remove);
        });
        row(n + ": drag frame basis product / normals / buffer", [&](const SizeFigures& s) {
            const LinearFigures& f = s.*member;
            return ms(f.product) + " / " + ms(f.normals) + " / " + ms(f.buffer);
        });
        row(n + ": sweep solve (rhs + solve) of a frame",
            [&](const SizeFigures& s) { return ms((s.*member).sweep_frame); });
        row(n + ": nnz(L) / 12-byte limit", [&](const SizeFigures& s) {
            const LinearFigures& f = s.*member;
            return fixed(f.nnz / 1e6, 2) + "M / " + ms(f.limit);
        });
        row(n + ": Eigen SimplicialLLT analyze+factor / stock solve", [&](const SizeFigures& s) {
            const LinearFigures& f = s.*member;
            return ms(f.eigen_factor) + " / " + ms(f.eigen_solve);
        });
    }
    const std::pair<const char*, LayoutFigures CholmodFigures::*> layouts[] = {
        {"supernodal", &CholmodFigures::supernodal}, {"simplicial", &CholmodFigures::simplicial}};
    for (const auto& [name, member] : layouts) {
        row(std::string("LS matrix, CHOLMOD ") + name +
                ": analyze / factor / sweep solve / cholmod_solve2 (3 columns)",
            [&](const SizeFigures& s) {
                const LayoutFigures& f = s.cholmod.*member;
                return ms(f.analyze) + " / " + ms(f.factor) + " / " + ms(f.sweep) + " / " +
                       ms(f.backend_solve);
            });
    }
    row("LS matrix: CHOLMOD's automatic choice", [](const SizeFigures& s) {
        return std::string(s.cholmod.auto_supernodal ? "supernodal" : "simplicial");
    });
    row("LS region drag: vertices / 4-column basis / frame (per-vertex G would be)",
        [](const SizeFigures& s) {
            return std::to_string(s.region.vertices) + " / " + ms(s.region.basis) + " / " +
                   ms(s.region.frame) + " (" + fixed(s.region.per_vertex_bytes / 1e9, 2) + " GB)";
        });
    row("ARAP: prepare assemble / analyze / factor", [](const SizeFigures& s) {
        return ms(s.arap.assemble) + " / " + ms(s.arap.analyze) + " / " + ms(s.arap.factor);
    });
    row("ARAP: add / remove one anchor",
        [](const SizeFigures& s) { return ms(s.arap.add) + " / " + ms(s.arap.remove); });
    row("ARAP: local / global step (normals)", [](const SizeFigures& s) {
        return ms(s.arap.local) + " / " + ms(s.arap.global) + " (" + ms(s.arap.normals) + ")";
    });
    row("ARAP: drag frame, arap_solve of 1 iteration",
        [](const SizeFigures& s) { return ms(s.arap.frame); });
    row("ARAP: global sweep / 12-byte limit (nnz(L))", [](const SizeFigures& s) {
        return ms(s.arap.sweep) + " / " + ms(s.arap.limit) + " (" + fixed(s.arap.nnz / 1e6, 2) +
               "M)";
    });
    row("CGAL ORIGINAL_ARAP: preprocess / deform(1)", [](const SizeFigures& s) {
        return ms(s.arap.cgal_preprocess) + " / " + ms(s.arap.cgal_deform);
    });
    row("vertex normals: incidence (once) / serial pass / gather 1 thread / 2 threads",
        [](const SizeFigures& s) {
            const NormalsFigures& n = s.normals;
            return ms(n.precompute) + " / " + ms(n.serial) + " / " + ms(n.gather1) + " / " +
                   ms(n.gather2);
        });
    row("UI frame: idle / while preparing (frames; preparation s)", [](const SizeFigures& s) {
        if (!s.ui_measured)
            return std::string("–");
        return fixed(s.ui.idle_ms, 1) + " / " + fixed(s.ui.preparing_ms, 1) + " (" +
               std::to_string(s.ui.idle_frames) + " / " + std::to_string(s.ui.preparing_frames) +
               "; " + fixed(s.ui.prepare_s, 1) + ")";
    });
    row("peak memory of the session (GB)",
        [](const SizeFigures& s) { return fixed(s.session_peak_gb, 2); });
    out << "\n| target | size | value | target | met |\n|---|---|---|---|---|\n";
    for (const SizeFigures& s : sizes) {
        for (const Target& t : targets_of(s)) {
            const bool met = std::isfinite(t.value) && t.value <= t.target;
            out << "| " << t.name << " | " << t.size << " | " << fixed(t.value, 3) << " | ≤ "
                << fixed(t.target, 2) << (t.unit == "GB" ? " GB" : "×") << " | "
                << (met ? "yes" : "no") << " |\n";
        }
    }
    for (const SizeFigures& s : sizes) {
        for (const std::string& why : s.skipped)
            out << "\nnot measured at " << s.label << ": " << why << "\n";
    }
}

void write_plot(const std::string& path, const std::vector<SizeFigures>& sizes) {
    auto series = [&](const std::string& label, std::array<std::uint8_t, 3> rgb, bool dashed,
                      const std::function<double(const SizeFigures&)>& get) {
        PlotSeries p;
        p.label = label;
        p.rgb = rgb;
        p.dashed = dashed;
        for (const SizeFigures& s : sizes) {
            p.x.push_back(s.vertices);
            p.y.push_back(get(s) * 1e3);
        }
        return p;
    };
    const std::vector<PlotSeries> all = {
        series("LS frame, basis", {200, 30, 30}, false, [](auto& s) { return s.ls.frame(); }),
        series("LS frame, sweep", {240, 140, 40}, false,
               [](auto& s) { return s.ls.sweep_frame + s.ls.normals + s.ls.buffer; }),
        series("Bi-Lap frame, basis", {40, 120, 200}, false,
               [](auto& s) { return s.bilap.frame(); }),
        series("ARAP iteration", {40, 160, 60}, false,
               [](auto& s) { return s.arap.local + s.arap.global; }),
        series("LS 12-byte limit", {120, 120, 120}, true, [](auto& s) { return s.ls.limit; }),
        series("Eigen LLT solve (LS)", {150, 60, 180}, true,
               [](auto& s) { return s.ls.eigen_solve; }),
        series("CGAL deform(1)", {20, 20, 20}, true, [](auto& s) { return s.arap.cgal_deform; }),
    };
    write_log_log_plot(path, "Drag frame time, armadillo", "vertices", "ms", all);
}

}  // namespace

int run_bench(const std::vector<std::string>& args) {
    BenchContext ctx;
    int sizes = 3;
    bool json_out = false;
    std::string json_path, plot_path;
#ifdef LAPEDIT_BENCH_MESH
    std::string mesh_path = LAPEDIT_BENCH_MESH;
#else
    std::string mesh_path;
#endif
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size())
                throw InvalidInputException("lapedit bench: " + a + " needs a value");
            return args[++i];
        };
        if (a == "--quick") {
            sizes = 1;
            ctx.frames = 20;
        } else if (a == "--sizes") {
            sizes = std::stoi(value());
        } else if (a == "--frames") {
            ctx.frames = std::stoi(value());
        } else if (a == "--mesh") {
            mesh_path = value();
        } else if (a == "--json") {
            json_out = true;
        } else if (a.rfind("--json=", 0) == 0) {
            json_path = a.substr(7);
        } else if (a == "--plot") {
            plot_path = value();
        } else if (a == "--help" || a == "-h") {
            std::cout << kBenchUsage;
            return 0;
        } else {
            std::cerr << "lapedit bench: unknown option '" << a << "'\n" << kBenchUsage;
            return 2;
        }
    }
    if (sizes < 1 || sizes > 3 || ctx.frames < 1) {
        std::cerr << "lapedit bench: --sizes must be 1, 2 or 3 and --frames positive\n";
        return 2;
    }
    ctx.cgal = cgal_available();
    std::cerr << "lapedit bench: measuring the read bandwidth\n";
    ctx.bandwidth_gbs = measure_read_bandwidth(std::size_t(512) << 20, 2, 5);

    Mesh mesh = read_mesh(mesh_path);
    static const char* labels[] = {"26K", "104K", "416K"};
    std::vector<SizeFigures> figures;
    for (int k = 0; k < sizes; ++k) {
        if (k > 0)
            mesh = midpoint_subdivision(mesh);
        figures.push_back(measure_size(mesh, labels[k], k == sizes - 1, ctx));
    }
    const json j = to_json(figures, ctx, mesh_path);
    if (!json_path.empty()) {
        std::ofstream out(json_path);
        out << j.dump(2) << "\n";
        if (!out)
            throw IOException("lapedit bench: cannot write '" + json_path + "'");
    }
    if (json_out) {
        std::cout << j.dump(2) << "\n";
    } else {
        print_table(std::cout, figures, ctx);
    }
    if (!plot_path.empty())
        write_plot(plot_path, figures);
    return 0;
}

}  // namespace lapedit
