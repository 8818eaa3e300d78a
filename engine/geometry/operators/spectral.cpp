#include "engine/geometry/operators/spectral.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Spectra/SymEigsShiftSolver.h>
#include <unistd.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/mesh/frame.h"

namespace lapedit {
namespace {

constexpr const char* kEigenpairs = "laplacian_eigenpairs";

// Below this size the dense solver is cheap (milliseconds) and exact, so Auto never runs Lanczos.
constexpr int kSmallMesh = 256;

// σ = −kShift·s, s the scale of the spectrum: small enough that the wanted eigenvalues stay well
// separated after the shift-invert map ν = 1/(λ − σ) even on meshes of millions of vertices, and
// large enough that the smallest pivot of L − σM (about kShift·s·m) is far above rounding.
constexpr double kShift = 1e-6;

// The operator Spectra's shift-invert Lanczos iterates with, in the symmetric form of the
// problem: with M = S², Lφ = λMφ is equivalent to (S⁻¹LS⁻¹)ψ = λψ, ψ = Sφ, and
// (S⁻¹LS⁻¹ − σI)⁻¹ = S (L − σM)⁻¹ S. So both problems are one standard symmetric problem whose
// shift-inverse costs one back-substitution with the Cholesky factor of L − σM (S = I for the
// standard problem); M diagonal makes this cheaper and simpler than a B-inner-product Lanczos.
class ShiftInvertOp {
public:
    using Scalar = double;

    ShiftInvertOp(const SparseMatrix& L, const VectorXd& mass, SolverBackend backend,
                  Progress* progress)
        : L_(L),
          mass_(mass),
          sqrt_mass_(mass.cwiseSqrt()),
          factorization_(backend),
          progress_(progress) {}

    Eigen::Index rows() const { return L_.rows(); }
    Eigen::Index cols() const { return L_.cols(); }

    // Factors L − σM once; called by Spectra's solver when it is built.
    void set_shift(double sigma) {
        SparseMatrix A = L_;
        for (int i = 0; i < A.rows(); ++i)
            A.coeffRef(i, i) -= sigma * mass_(i);
        A.makeCompressed();
        // CHOLMOD cannot be interrupted inside: say so before, check after.
        report_progress(progress_, "eigenpairs: factoring", -1);
        try {
            factorization_.compute(A);
        } catch (const SolverException& e) {
            throw SolverException(std::string(kEigenpairs) +
                                  ": cannot factor L - sigma*M at sigma = " +
                                  std::to_string(sigma) + " (" + e.what() + ")");
        }
        check_cancelled(progress_);
    }

    // y = S (L − σM)⁻¹ S x.
    void perform_op(const double* x_in, double* y_out) const {
        if (progress_) {
            ++operations_;
            report_progress(progress_, "eigenpairs: Lanczos", -1,
                            std::to_string(operations_) + " operator applications");
        }
        const Eigen::Map<const VectorXd> x(x_in, rows());
        const MatrixXd z = factorization_.solve(sqrt_mass_.cwiseProduct(x));
        Eigen::Map<VectorXd>(y_out, rows()) = sqrt_mass_.cwiseProduct(z.col(0));
    }

private:
    const SparseMatrix& L_;
    const VectorXd& mass_;
    VectorXd sqrt_mass_;
    Factorization factorization_;
    Progress* progress_;
    mutable long operations_ = 0;  // reported only
};

// Masses of the generalized problem: the mesh's vertex areas with each isolated vertex given the
// mean mass of the others (a zero would make the pencil singular there).
VectorXd generalized_mass(const Mesh& mesh, MassType type, PolygonOperator polygons) {
    VectorXd mass = vertex_areas(mesh, type, polygons);
    const Topology& t = mesh.topology();
    std::vector<char> isolated(mesh.num_vertices(), 0);
    for (const int v : t.isolated_vertices)
        isolated[v] = 1;
    double sum = 0.0;
    int counted = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (isolated[v])
            continue;
        if (!(mass(v) > 0.0) || !std::isfinite(mass(v))) {
            throw InvalidInputException(std::string(kEigenpairs) + ": vertex " + std::to_string(v) +
                                        " has mass " + std::to_string(mass(v)) +
                                        " (degenerate incident faces); the generalized problem "
                                        "needs a positive mass at every vertex with faces");
        }
        sum += mass(v);
        ++counted;
    }
    const double mean = sum / counted;  // counted > 0: the mesh has faces
    for (const int v : t.isolated_vertices)
        mass(v) = mean;
    return mass;
}

// Makes each column's entry of largest magnitude positive, so results do not depend on the
// solver's arbitrary signs (stable heatmaps, comparable files).
void fix_signs(MatrixXd& vectors) {
    for (Eigen::Index k = 0; k < vectors.cols(); ++k) {
        Eigen::Index i = 0;
        vectors.col(k).cwiseAbs().maxCoeff(&i);
        if (vectors(i, k) < 0.0)
            vectors.col(k) = -vectors.col(k);
    }
}

void dense_eigenpairs(const SparseMatrix& L, const VectorXd& mass, int count,
                      SpectralResult& result) {
    const VectorXd inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
    const MatrixXd A = inv_sqrt_mass.asDiagonal() * MatrixXd(L) * inv_sqrt_mass.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<MatrixXd> solver(A);
    if (solver.info() != Eigen::Success) {
        throw SolverException(std::string(kEigenpairs) +
                              ": the dense symmetric eigensolver did not converge (" +
                              std::to_string(L.rows()) + " vertices)");
    }
    result.values = solver.eigenvalues().head(count);
    result.vectors = inv_sqrt_mass.asDiagonal() * solver.eigenvectors().leftCols(count);
    result.method = SpectralMethod::Dense;
}

// The shift-inverse restricted to the orthogonal complement of found eigenvectors Ψ (ψ-space):
// y = Q op(Q x), Q = I − ΨΨᵀ. The found pairs map to ν = 0, so Lanczos on it returns the
// smallest eigenvalues not yet found. The factorization is the inner operator's: no new shift.
class DeflatedOp {
public:
    using Scalar = double;

    DeflatedOp(const ShiftInvertOp& op, const MatrixXd& found) : op_(op), found_(found) {}

    Eigen::Index rows() const { return op_.rows(); }
    Eigen::Index cols() const { return op_.cols(); }
    void set_shift(double) {}

    void perform_op(const double* x_in, double* y_out) const {
        VectorXd x = Eigen::Map<const VectorXd>(x_in, rows());
        project(x);
        Eigen::Map<VectorXd> y(y_out, rows());
        op_.perform_op(x.data(), y_out);
        VectorXd t = y;
        project(t);
        y = t;
    }

    void project(VectorXd& x) const { x.noalias() -= found_ * (found_.transpose() * x); }

private:
    const ShiftInvertOp& op_;
    const MatrixXd& found_;
};

// Extra pairs each deflation pass looks for, and the most passes before giving up.
constexpr int kCheckPairs = 8;
constexpr int kMaxPasses = 32;

// One implicitly restarted shift-invert Lanczos run: the `nev` smallest eigenvalues of the
// symmetric problem behind `op`, ascending, and their ψ-space eigenvectors (orthonormal).
template <class Op>
void run_lanczos(Op& op, int nev, double sigma, const VectorXd& start,
                 const SpectralOptions& options, VectorXd& values, MatrixXd& vectors,
                 SpectralResult& stats) {
    const int n = static_cast<int>(op.rows());
    // Krylov dimension: twice the wanted pairs (Spectra's advice), at least 20 extra.
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    try {
        Spectra::SymEigsShiftSolver<Op> solver(op, nev, ncv, sigma);
        solver.init(start.data());
        // Largest ν = 1/(λ − σ) are the smallest λ; returned ascending in λ.
        solver.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                       Spectra::SortRule::SmallestAlge);
        stats.iterations += static_cast<int>(solver.num_iterations());
        stats.operations += static_cast<int>(solver.num_operations());
        if (solver.info() != Spectra::CompInfo::Successful) {
            const Eigen::Index converged = solver.eigenvalues().size();
            throw SolverException(std::string(kEigenpairs) + ": Lanczos did not converge: " +
                                  std::to_string(converged) + " of " + std::to_string(nev) +
                                  " eigenpairs after " + std::to_string(solver.num_iterations()) +
                                  " restarts (tolerance " + std::to_string(options.tolerance) +
                                  ", max_iterations " + std::to_string(options.max_iterations) +
                                  ")");
        }
        values = solver.eigenvalues();
        vectors = solver.eigenvectors();
    } catch (const Exception&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;  // named with the step by laplacian_eigenpairs
    } catch (const std::exception& e) {
        // Spectra reports internal failures as standard exceptions.
        throw SolverException(std::string(kEigenpairs) + ": Lanczos failed: " + e.what());
    }
    if (values.size() != nev || !values.allFinite() || !vectors.allFinite()) {
        throw SolverException(std::string(kEigenpairs) +
                              ": Lanczos returned non-finite or missing eigenpairs");
    }
}

// Columns of `vectors` reordered by ascending `values`.
void sort_pairs(VectorXd& values, MatrixXd& vectors) {
    std::vector<int> order(values.size());
    for (int i = 0; i < static_cast<int>(order.size()); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return values(a) < values(b); });
    VectorXd v(values.size());
    MatrixXd X(vectors.rows(), vectors.cols());
    for (int i = 0; i < static_cast<int>(order.size()); ++i) {
        v(i) = values(order[i]);
        X.col(i) = vectors.col(order[i]);
    }
    values.swap(v);
    vectors.swap(X);
}

// `step` names what runs, for the out-of-memory message of laplacian_eigenpairs.
void lanczos_eigenpairs(const SparseMatrix& L, const VectorXd& mass, int count,
                        const SpectralOptions& options, SpectralResult& result, const char*& step) {
    const int n = static_cast<int>(L.rows());
    // Scale of the spectrum: the mean of diag(L) / m, positive since L ≠ 0 is PSD.
    double scale = L.diagonal().mean() / mass.mean();
    if (!(scale > 0.0) || !std::isfinite(scale))
        scale = 1.0;
    const double sigma = -kShift * scale;
    // Spectra's own seeded start vector would do; ours is fixed too, so runs are reproducible.
    const VectorXd start = VectorXd::LinSpaced(n, 1.0, 2.0).array().sin() + 0.5;

    step = "the factorization of L - sigma*M and Lanczos";
    ShiftInvertOp op(L, mass, options.backend, options.progress);
    VectorXd values;
    MatrixXd psi;
    run_lanczos(op, count, sigma, start, options, values, psi, result);
    step = "the deflation passes after Lanczos";

    // A Krylov space holds one direction per distinct eigenvalue: on symmetric meshes (grids,
    // tori, spheres) copies of a repeated eigenvalue can be missed silently. Look again in the
    // complement of what was found until nothing smaller than the largest found turns up.
    result.passes = 1;
    for (int pass = 0;; ++pass) {
        const int room = n - static_cast<int>(psi.cols());
        const int nev = std::min(kCheckPairs, room - 21);
        if (nev < 1)
            break;  // the complement is too small for a Lanczos run; count is close to #V
        if (pass == kMaxPasses) {
            throw SolverException(std::string(kEigenpairs) + ": Lanczos kept finding missed " +
                                  "eigenvalues after " + std::to_string(kMaxPasses) +
                                  " deflation passes; use the dense solver");
        }
        DeflatedOp deflated(op, psi);
        VectorXd q = start;
        deflated.project(q);
        VectorXd more_values;
        MatrixXd more;
        run_lanczos(deflated, nev, sigma, q, options, more_values, more, result);
        ++result.passes;
        const double largest = values(count - 1);
        const double margin = 1e-8 * std::max(std::abs(largest), kShift * scale);
        int missed = 0;
        while (missed < nev && more_values(missed) < largest - margin)
            ++missed;
        if (missed == 0)
            break;
        // Re-orthogonalize against the found vectors (the start vector's round-off), then merge.
        MatrixXd extra = more.leftCols(missed);
        for (int j = 0; j < missed; ++j) {
            VectorXd x = extra.col(j);
            deflated.project(x);
            x -= extra.leftCols(j) * (extra.leftCols(j).transpose() * x);
            extra.col(j) = x.normalized();
        }
        VectorXd merged_values(count + missed);
        merged_values << values, more_values.head(missed);
        MatrixXd merged(n, count + missed);
        merged << psi, extra;
        sort_pairs(merged_values, merged);
        values = merged_values.head(count);
        psi = merged.leftCols(count);
    }
    step = "the Rayleigh-Ritz step after Lanczos";
    report_progress(options.progress, "eigenpairs: Rayleigh-Ritz", -1);
    // Rayleigh–Ritz with L itself on the span found: the huge ν of the kernel costs Lanczos some
    // orthogonality (far above rounding); this restores it to rounding and takes the eigenvalues
    // from L rather than through the shift-inverse. O(#V·count²).
    const VectorXd inv_sqrt_mass = mass.cwiseSqrt().cwiseInverse();
    const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(psi).householderQ() *
                       MatrixXd::Identity(n, static_cast<int>(psi.cols()));
    const MatrixXd AQ = inv_sqrt_mass.asDiagonal() * (L * (inv_sqrt_mass.asDiagonal() * Q));
    MatrixXd H = Q.transpose() * AQ;
    H = 0.5 * (H + H.transpose()).eval();
    const Eigen::SelfAdjointEigenSolver<MatrixXd> ritz(H);
    if (ritz.info() != Eigen::Success) {
        throw SolverException(std::string(kEigenpairs) +
                              ": the Rayleigh-Ritz step after Lanczos did not converge");
    }
    result.values = ritz.eigenvalues();
    result.vectors = inv_sqrt_mass.asDiagonal() * (Q * ritz.eigenvectors());
    result.method = SpectralMethod::Lanczos;
}

void check_positions(const MatrixXd& V, const SpectralResult& result, const char* who) {
    if (V.rows() != result.vectors.rows()) {
        throw InvalidInputException(std::string(who) + ": positions have " +
                                    std::to_string(V.rows()) + " rows, the eigenvectors " +
                                    std::to_string(result.vectors.rows()));
    }
}

// The Krylov dimension run_lanczos uses for `nev` pairs.
int krylov_dimension(int n, int nev) {
    return std::min(n, std::max(2 * nev + 1, nev + 20));
}

// Conservative flop rates, those of one core of a slow machine, so an estimate errs on the long
// side (docs/performance.md has a current core's): Eigen's dense tridiagonalization is bound by
// memory bandwidth, Lanczos by the back-substitutions and the Gram-Schmidt products.
constexpr double kDenseFlopsPerSecond = 3e9;
constexpr double kLanczosFlopsPerSecond = 2e9;

// "100,000".
std::string with_commas(long long value) {
    std::string digits = std::to_string(value);
    for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3)
        digits.insert(static_cast<size_t>(i), ",");
    return digits;
}

}  // namespace

std::int64_t physical_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page_size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0)
        return std::int64_t(16) << 30;
    return static_cast<std::int64_t>(pages) * page_size;
}

SpectralCost estimate_spectral_cost(int vertices, int count, SpectralMethod method) {
    SpectralCost cost;
    const double n = std::max(vertices, 1);
    const int pairs = count == -1 ? vertices : count;
    const double c = std::max(pairs, 1);
    if (method == SpectralMethod::Auto) {
        const bool dense = count == -1 || 2.0 * c > n || vertices <= kSmallMesh;
        method = dense ? SpectralMethod::Dense : SpectralMethod::Lanczos;
    }
    cost.method = method;
    cost.count = pairs;
    // The mesh, L (about 7 entries a row), the masses and the result's values: ~30 doubles.
    double bytes = 240.0 * n;
    double seconds = 0;
    if (method == SpectralMethod::Dense) {
        bytes += 8.0 * (3.0 * n * n + n * c);
        seconds = 9.0 * n * n * n / kDenseFlopsPerSecond;
    } else {
        const double ncv = krylov_dimension(vertices, pairs);
        // Fill of a nested-dissection Cholesky factor of a surface mesh: O(n log n) entries.
        const double factor = n * (10.0 + 4.0 * std::log2(n));
        bytes += 8.0 * n * std::max(ncv + 2.0 * c, 6.0 * c) + 16.0 * factor;
        const double flops = 50.0 * std::pow(n, 1.5)           // the factorization
                             + 12.0 * n * (ncv * ncv + c * c)  // Lanczos, Rayleigh-Ritz
                             + 3.0 * ncv * 4.0 * factor        // back-substitutions
                             + 800.0 * n * c;                  // deflation passes
        seconds = flops / kLanczosFlopsPerSecond;
    }
    cost.bytes = static_cast<std::int64_t>(std::min(bytes, 9e18));
    cost.seconds = seconds;
    return cost;
}

std::string describe_bytes(std::int64_t bytes) {
    char text[64];
    if (bytes >= 1000000000)
        std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
    else
        std::snprintf(text, sizeof text, "%.0f MB", std::max(1.0, bytes / 1e6));
    return text;
}

std::string describe_seconds(double seconds) {
    char text[64];
    if (seconds < 90)
        std::snprintf(text, sizeof text, "%.0f s", std::max(1.0, seconds));
    else if (seconds < 90 * 60)
        std::snprintf(text, sizeof text, "%.0f min", seconds / 60);
    else
        std::snprintf(text, sizeof text, "%.1f h", std::min(seconds, 1e12) / 3600);
    return text;
}

const char* to_string(SpectralMethod method) {
    switch (method) {
        case SpectralMethod::Auto:
            return "auto";
        case SpectralMethod::Lanczos:
            return "lanczos";
        case SpectralMethod::Dense:
            return "dense";
    }
    return "unknown";
}

// The generalized problem of a mesh with a frame (frame.h) is solved in frame coordinates, its
// masses near 1, and mapped back: λ ÷ s², masses × s², eigenvectors ÷ s (M-orthonormal). The
// standard problem needs nothing: cotangent and uniform weights do not depend on the scale.
namespace {
SpectralResult spectrum_to_world(SpectralResult r, const GeometryFrame& frame) {
    for (Eigen::Index k = 0; k < r.values.size(); ++k) {
        const double local = r.values[k];
        r.values[k] = frame.to_world_units(local, -2);
        if (!std::isfinite(r.values[k])) {
            char text[200];
            std::snprintf(text, sizeof text,
                          "%s: eigenvalue %lld is %.6g * 2^%d, beyond the largest double (the "
                          "eigenvalues scale as 1 / size^2 of the mesh)",
                          kEigenpairs, static_cast<long long>(k), local, -2 * frame.exponent);
            throw InvalidInputException(text);
        }
    }
    for (Eigen::Index v = 0; v < r.mass.size(); ++v) {
        const double local = r.mass[v];
        r.mass[v] = frame.to_world_units(local, 2);
        if (!std::isfinite(r.mass[v]) || !(r.mass[v] > 0.0)) {
            throw InvalidInputException(std::string(kEigenpairs) + ": the mass of vertex " +
                                        std::to_string(v) +
                                        " (its area) is beyond the range of a double at this "
                                        "mesh's scale");
        }
    }
    for (Eigen::Index i = 0; i < r.vectors.size(); ++i)
        r.vectors.data()[i] = frame.to_world_units(r.vectors.data()[i], -1);
    require_finite_result(r.vectors, kEigenpairs, "an eigenvector entry");
    return r;
}
}  // namespace

SpectralResult laplacian_eigenpairs(const Mesh& mesh, const SpectralOptions& options) {
    if (options.generalized) {
        if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
            return spectrum_to_world(laplacian_eigenpairs(frame.local(mesh), options), frame);
    }
    const std::string who = kEigenpairs;
    const int n = mesh.num_vertices();
    if (mesh.empty())
        throw InvalidInputException(who + ": the mesh is empty");
    if (mesh.num_faces() == 0)
        throw InvalidInputException(who + ": the mesh has no faces, so its Laplacian is zero");
    if (options.count == 0 || options.count < -1 || options.count > n) {
        throw InvalidInputException(who + ": count must be in [1, " + std::to_string(n) +
                                    "] (the number of vertices) or -1 for all, got " +
                                    std::to_string(options.count));
    }
    if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance) ||
        options.max_iterations < 1) {
        throw InvalidInputException(who +
                                    ": tolerance must be positive and max_iterations at "
                                    "least 1, got " +
                                    std::to_string(options.tolerance) + " and " +
                                    std::to_string(options.max_iterations));
    }
    const int count = options.count == -1 ? n : options.count;

    SpectralMethod method = options.method;
    if (method == SpectralMethod::Auto) {
        const bool dense = options.count == -1 || 2 * count > n || n <= kSmallMesh;
        method = dense ? SpectralMethod::Dense : SpectralMethod::Lanczos;
    }
    if (method == SpectralMethod::Lanczos && count > n - 1) {
        throw InvalidInputException(
            who + ": Lanczos returns at most #V - 1 = " + std::to_string(n - 1) + " eigenpairs, " +
            std::to_string(count) + " asked; use the dense solver");
    }
    if (method == SpectralMethod::Dense && n > options.max_dense_vertices) {
        throw InvalidInputException(
            who + ": " + std::to_string(count) + " of " + std::to_string(n) +
            " eigenpairs need the dense solver, limited to " +
            std::to_string(options.max_dense_vertices) +
            " vertices (max_dense_vertices); ask for at most half of the vertices");
    }

    // What the machine can take is decided before anything is built.
    const SpectralCost cost = estimate_spectral_cost(n, count, method);
    if (cost.bytes > options.budget.max_bytes || cost.seconds > options.budget.max_seconds) {
        throw InvalidInputException(
            who + ": " + (options.count == -1 ? "all " : "") + with_commas(count) +
            " eigenpairs of a " + with_commas(n) + "-vertex mesh (" + to_string(method) +
            ") need about " + describe_bytes(cost.bytes) + " and " +
            describe_seconds(cost.seconds) + "; the limit is " +
            describe_bytes(options.budget.max_bytes) + " and " +
            describe_seconds(options.budget.max_seconds) +
            " (ask for fewer pairs, or raise it: lap -max_spectral_mb / -max_spectral_minutes, "
            "lapedit replay --max-spectral-mb / --max-spectral-minutes)");
    }

    const char* step = "the Laplacian";
    try {
        report_progress(options.progress, "eigenpairs: Laplacian", -1);
        const SparseMatrix L = symmetric_laplacian(mesh, options.weights);
        SpectralResult result;
        result.mass = options.generalized
                          ? generalized_mass(mesh, options.mass, options.weights.polygons)
                          : VectorXd::Ones(n);
        if (method == SpectralMethod::Dense) {
            step = "the dense eigensolver";
            report_progress(options.progress, "eigenpairs: dense", -1);
            dense_eigenpairs(L, result.mass, count, result);
        } else {
            lanczos_eigenpairs(L, result.mass, count, options, result, step);
        }
        fix_signs(result.vectors);
        if (options.progress)
            options.progress->report("eigenpairs", 1.0, {});
        return result;
    } catch (const std::bad_alloc&) {
        throw SolverException(who + ": out of memory in " + step + " (" + with_commas(count) +
                              " eigenpairs of a " + with_commas(n) + "-vertex mesh, estimated " +
                              describe_bytes(cost.bytes) + ")");
    }
}

MatrixXd spectral_coefficients(const MatrixXd& V, const SpectralResult& result) {
    check_positions(V, result, __func__);
    return result.vectors.transpose() * (result.mass.asDiagonal() * V);
}

MatrixXd spectral_reconstruction(const MatrixXd& V, const SpectralResult& result, int K) {
    check_positions(V, result, __func__);
    const auto available = result.vectors.cols();
    if (K < 1 || K > available) {
        throw InvalidInputException(std::string(__func__) + ": K must be in [1, " +
                                    std::to_string(available) +
                                    "] (the computed eigenpairs), got " + std::to_string(K));
    }
    const auto Phi = result.vectors.leftCols(K);
    return Phi * (Phi.transpose() * (result.mass.asDiagonal() * V));
}

MatrixXd spectral_reconstruction(const Mesh& mesh, int K, const SpectralOptions& options) {
    SpectralOptions with_count = options;
    with_count.count = K;
    const SpectralResult result = laplacian_eigenpairs(mesh, with_count);
    const int K_all = static_cast<int>(result.vectors.cols());
    // In the mesh's frame: the projection keeps the constants (the first eigenvectors), so it
    // commutes with the translation, and the positions near the origin carry no cancellation.
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return frame.to_world(
            spectral_reconstruction(frame.to_local(mesh.positions()), result, K_all));
    return spectral_reconstruction(mesh.positions(), result, K_all);
}

VectorXd spectral_reconstruction_errors(const MatrixXd& V, const SpectralResult& result) {
    check_positions(V, result, __func__);
    const MatrixXd C = spectral_coefficients(V, result);
    const double total_mass = result.mass.sum();
    // The residual after K terms, updated one eigenvector at a time: O(#V·#K) in all.
    MatrixXd R = V;
    VectorXd errors(result.vectors.cols());
    for (Eigen::Index k = 0; k < result.vectors.cols(); ++k) {
        R.noalias() -= result.vectors.col(k) * C.row(k);
        errors(k) = std::sqrt((result.mass.asDiagonal() * R.cwiseAbs2()).sum() / total_mass);
    }
    return errors;
}

void write_spectrum(const std::string& name, const SpectralResult& result) {
    write_vertex_function(name + "values.txt", result.values, false);
    write_matrix(name + "vectors.txt", result.vectors);
}

}  // namespace lapedit
