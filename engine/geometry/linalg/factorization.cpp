#include "engine/geometry/linalg/factorization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <cholmod.h>
#include <dlfcn.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/core/huge_pages.h"
#include "engine/geometry/linalg/factorization_analyses.h"
#include "engine/geometry/linalg/factorization_supernodal.h"
#include "engine/geometry/linalg/factorization_sweep.h"

namespace lapedit {

namespace {

using EigenLLT = Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

// Below this many factor entries a 3-column solve is so short that starting and joining the
// worker thread would eat the gain (docs/solvers.md).
constexpr long long parallel_min_nonzeros = 150000;

// CHOLMOD's supernodal factorization asks OpenMP for 4 threads (a num_threads clause compiled
// into Debian's libcholmod) and OpenBLAS starts its own pool; on 2 cores the 6 threads spin and
// yield against each other and against the UI thread; one thread each is faster there
// (docs/solvers.md has the figures). Both libraries are looked up at run time, as CHOLMOD loaded
// them, so a build with another BLAS or OpenMP runtime simply skips what it does not have. Once per
// process: max-active-levels 0 makes every OpenMP region run on the thread that meets it.
// CHOLMOD's large blocks (the factor's values and indices, its workspaces) are written once
// right after their allocation: advised for huge pages there (core/huge_pages.h), as a first
// touch of fresh 4 KB pages costs more than the writing on a virtual machine.
void* advised_malloc(size_t bytes) {
    void* p = std::malloc(bytes);
    advise_huge_pages(p, bytes);
    return p;
}
void* advised_calloc(size_t count, size_t size) {
    void* p = std::calloc(count, size);  // a fresh mapping is not written by calloc
    if (p && size > 0 && count <= SIZE_MAX / size)
        advise_huge_pages(p, count * size);
    return p;
}
void* advised_realloc(void* old, size_t bytes) {
    void* p = std::realloc(old, bytes);
    advise_huge_pages(p, bytes);
    return p;
}

void limit_library_threads() {
    static std::once_flag once;
    std::call_once(once, [] {
        SuiteSparse_config.malloc_func = advised_malloc;
        SuiteSparse_config.calloc_func = advised_calloc;
        SuiteSparse_config.realloc_func = advised_realloc;
        using SetInt = void (*)(int);
        if (auto f = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels")))
            f(0);
        if (auto f = reinterpret_cast<SetInt>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
            f(1);
    });
}

std::string size_text(const SparseMatrix& A) {
    return std::to_string(A.rows()) + " by " + std::to_string(A.cols());
}

// CHOLMOD reads Eigen's compressed column storage in place: no copy of A.
cholmod_sparse cholmod_view(const SparseMatrix& A) {
    cholmod_sparse s{};
    s.nrow = static_cast<size_t>(A.rows());
    s.ncol = static_cast<size_t>(A.cols());
    s.nzmax = static_cast<size_t>(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.nz = nullptr;
    s.x = const_cast<double*>(A.valuePtr());
    s.z = nullptr;
    s.stype = -1;  // symmetric, lower triangle used
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 0;  // Eigen does not promise sorted rows after every operation
    s.packed = 1;
    return s;
}

}  // namespace

const char* to_string(SolverBackend backend) {
    switch (backend) {
        case SolverBackend::Cholmod:
            return "cholmod";
        case SolverBackend::SimplicialLLT:
            return "simplicial_llt";
    }
    return "unknown";
}

const char* to_string(SolveKernel kernel) {
    switch (kernel) {
        case SolveKernel::Auto:
            return "auto";
        case SolveKernel::Parallel:
            return "parallel";
        case SolveKernel::Serial:
            return "serial";
        case SolveKernel::Backend:
            return "backend";
    }
    return "unknown";
}

// The fastest solves and factorizations on large meshes, and the only backend with rank-1
// updates (docs/solvers.md, "The default").
SolverBackend default_solver_backend() {
    return SolverBackend::Cholmod;
}

const char* to_string(SweepLayout layout) {
    switch (layout) {
        case SweepLayout::Auto:
            return "auto";
        case SweepLayout::AutoFrames:
            return "auto_frames";
        case SweepLayout::InPlace:
            return "in_place";
        case SweepLayout::Copy:
            return "copy";
    }
    return "unknown";
}

bool sweep_layout_copies(SweepLayout layout, long long entries) {
    const long long bytes = entries * static_cast<long long>(sizeof(double) + sizeof(int));
    switch (layout) {
        case SweepLayout::Auto:
            return bytes <= sweep_copy_max_bytes;
        case SweepLayout::AutoFrames:
            return bytes <= sweep_copy_max_bytes_frames;
        case SweepLayout::InPlace:
            return false;
        case SweepLayout::Copy:
            return true;
    }
    return true;
}

const char* to_string(CholmodLayout layout) {
    switch (layout) {
        case CholmodLayout::Auto:
            return "auto";
        case CholmodLayout::Supernodal:
            return "supernodal";
        case CholmodLayout::Simplicial:
            return "simplicial";
    }
    return "unknown";
}

struct Factorization::Impl {
    Impl(SolverBackend b, CholmodLayout l, SweepLayout sl)
        : backend(b), layout(l), sweep_layout(sl) {
        if (backend == SolverBackend::Cholmod) {
            limit_library_threads();
            cholmod_start(&common);
            common.print = 0;  // failures are reported by exceptions, not on stdout
        }
    }
    ~Impl() {
        if (backend == SolverBackend::Cholmod) {
            drop_cholmod_factors();
            cholmod_free_dense(&X, &common);
            cholmod_free_dense(&Y, &common);
            cholmod_free_dense(&E, &common);
            cholmod_finish(&common);
        }
    }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    void drop_cholmod_factors() {
        cholmod_free_factor(&L_updated, &common);
        cholmod_free_factor(&L, &common);
    }

    void check_input(const SparseMatrix& A, const char* who) const {
        if (A.rows() != A.cols()) {
            throw SolverException(std::string(who) + ": matrix is " + size_text(A) +
                                  ", not square");
        }
        for (int j = 0; j < A.outerSize(); ++j) {
            for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
                if (!std::isfinite(it.value())) {
                    throw InvalidInputException(std::string(who) + ": entry (" +
                                                std::to_string(it.row()) + ", " +
                                                std::to_string(j) + ") is not finite");
                }
            }
        }
    }

    bool same_pattern(const SparseMatrix& A) const {
        if (A.rows() != n || A.nonZeros() != static_cast<Eigen::Index>(pattern_inner.size())) {
            return false;
        }
        return std::equal(pattern_outer.begin(), pattern_outer.end(), A.outerIndexPtr()) &&
               std::equal(pattern_inner.begin(), pattern_inner.end(), A.innerIndexPtr());
    }

    void analyze(const SparseMatrix& A, const char* who) {
        ready = false;
        analyzed = false;
        reused_analysis = false;
        llt.reset();
        if (backend == SolverBackend::Cholmod)
            drop_cholmod_factors();
        n = static_cast<int>(A.rows());
        pattern_outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
        pattern_inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
        if (n == 0) {
            analyzed = true;
            return;
        }
        if (backend == SolverBackend::SimplicialLLT) {
            llt = std::make_unique<EigenLLT>();
            llt->analyzePattern(A);
            if (llt->info() != Eigen::Success) {
                throw SolverException(std::string(who) + ": symbolic analysis failed");
            }
        } else {
            // CHOLMOD's default choice: AMD, and METIS only when AMD's fill is poor. On the
            // editing systems METIS saves little fill and its analysis costs more than the
            // factorization it saves, and the analysis runs once per new structure
            // (docs/solvers.md, "Ordering", has the figures).
            common.nmethods = 0;
            common.postorder = 1;
            common.supernodal = layout == CholmodLayout::Supernodal   ? CHOLMOD_SUPERNODAL
                                : layout == CholmodLayout::Simplicial ? CHOLMOD_SIMPLICIAL
                                                                      : CHOLMOD_AUTO;
            // A kept analysis of this pattern is the one cholmod_analyze would make.
            L = detail::copy_kept_analysis(A, layout, &common);
            reused_analysis = L != nullptr;
            if (!L) {
                cholmod_sparse view = cholmod_view(A);
                L = cholmod_analyze(&view, &common);
                if (!L || common.status < CHOLMOD_OK) {
                    throw SolverException(std::string(who) + ": CHOLMOD analysis failed (status " +
                                          std::to_string(common.status) + ")");
                }
                if (detail::keep_mode() != detail::KeepMode::None)
                    detail::keep_analysis_of(A, layout, L);
            }
        }
        analyzed = true;
    }

    void factorize(const SparseMatrix& A, const char* who) {
        ready = false;
        clear_sweeps();
        if (backend == SolverBackend::Cholmod)
            cholmod_free_factor(&L_updated, &common);
        if (n == 0) {
            ready = true;
            return;
        }
        const std::string not_pd = std::string(who) + ": matrix is not positive definite";
        // A positive definite matrix has a positive diagonal: name the first row that has not.
        a_diag.assign(n, 0.0);
        for (int j = 0; j < n; ++j) {
            for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
                if (it.row() == j)
                    a_diag[j] = it.value();
            }
            if (!(a_diag[j] > 0.0)) {
                throw SolverException(not_pd + " (A(" + std::to_string(j) + ", " +
                                      std::to_string(j) + ") = " + std::to_string(a_diag[j]) +
                                      " is not positive)");
            }
        }
        if (backend == SolverBackend::SimplicialLLT) {
            llt->factorize(A);
            if (llt->info() != Eigen::Success) {
                throw SolverException(not_pd + " (SimplicialLLT found a non-positive pivot)");
            }
            const SparseMatrix& factor = llt->matrixL().nestedExpression();
            try {
                sweep.build(detail::SweepFactor::csc_columns(
                                n, factor.outerIndexPtr(), factor.innerNonZeroPtr(),
                                factor.innerIndexPtr(), factor.valuePtr()),
                            llt->permutationPinv().indices().data(), false, a_diag.data());
            } catch (const SolverException& e) {
                throw SolverException(std::string(who) + ": " + e.what());
            }
        } else {
            cholmod_sparse view = cholmod_view(A);
            const int ok = cholmod_factorize(&view, L, &common);
            if (!ok || common.status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
                throw SolverException(not_pd + " (CHOLMOD: pivot " + std::to_string(L->minor) +
                                      " of " + std::to_string(n) +
                                      " in the permuted order is not positive)");
            }
            if (common.status < CHOLMOD_OK) {
                throw SolverException(std::string(who) + ": CHOLMOD factorization failed " +
                                      "(status " + std::to_string(common.status) + ")");
            }
            build_sweep_from_cholmod(L, who);
        }
        ready = true;
    }

    void clear_sweeps() {
        sweep.clear();
        supernodal_sweep.clear();
        use_supernodal = false;
    }

    // A simplicial factor is copied into the SweepFactor layout, which reorders it for the two
    // threads; a supernodal one too while the copy is small (it sweeps faster), else it is
    // swept in place.
    bool sweep_in_place(const cholmod_factor* F) const {
        return F->is_super && !sweep_layout_copies(sweep_layout, static_cast<long long>(F->xsize));
    }

    void build_sweep_from_cholmod(const cholmod_factor* F, const char* who) {
        clear_sweeps();
        try {
            if (sweep_in_place(F)) {
                detail::SupernodalView view;
                view.n = static_cast<int>(F->n);
                view.nsuper = static_cast<int>(F->nsuper);
                view.super = static_cast<const int*>(F->super);
                view.pi = static_cast<const int*>(F->pi);
                view.px = static_cast<const int*>(F->px);
                view.s_rows = static_cast<const int*>(F->s);
                view.x = static_cast<const double*>(F->x);
                view.perm = static_cast<const int*>(F->Perm);
                supernodal_sweep.build(view, a_diag.data());
                use_supernodal = true;
            } else {
                sweep.build(cholmod_columns(F), static_cast<const int*>(F->Perm), !F->is_ll,
                            a_diag.data());
            }
        } catch (const SolverException& e) {
            clear_sweeps();
            throw SolverException(std::string(who) + ": " + e.what());
        }
        const int* perm = static_cast<const int*>(F->Perm);
        inverse_perm.resize(n);
        for (int i = 0; i < n; ++i)
            inverse_perm[perm[i]] = i;
    }

    MatrixXd sweep_solve(const MatrixXd& B, bool parallel) const {
        return use_supernodal ? supernodal_sweep.solve(B, parallel) : sweep.solve(B, parallel);
    }
    long long sweep_nonzeros() const {
        return use_supernodal ? supernodal_sweep.nonzeros() : sweep.nonzeros();
    }
    long long sweep_bytes() const {
        return use_supernodal ? supernodal_sweep.factor_bytes() : sweep.factor_bytes();
    }

    // A supernode holds columns super[s] .. super[s+1] as a dense column-major block of
    // nrows = pi[s+1] - pi[s] rows (ids at L->s + pi[s]); column c of the block starts at its
    // diagonal, row c. Simplicial columns may have slack: their counts come from nz.
    static detail::SweepFactor::Columns cholmod_columns(const cholmod_factor* F) {
        const int n = static_cast<int>(F->n);
        if (!F->is_super) {
            return detail::SweepFactor::csc_columns(
                n, static_cast<const int*>(F->p), static_cast<const int*>(F->nz),
                static_cast<const int*>(F->i), static_cast<const double*>(F->x));
        }
        const int* super = static_cast<const int*>(F->super);
        const int* pi = static_cast<const int*>(F->pi);
        const int* px = static_cast<const int*>(F->px);
        const int* srows = static_cast<const int*>(F->s);
        const double* x = static_cast<const double*>(F->x);
        detail::SweepFactor::Columns c;
        c.rows.resize(n);
        c.values.resize(n);
        c.count.resize(n);
        for (size_t s = 0; s < F->nsuper; ++s) {
            const int nrows = pi[s + 1] - pi[s];
            for (int j = super[s]; j < super[s + 1]; ++j) {
                const int offset = j - super[s];
                c.rows[j] = srows + pi[s] + offset;
                c.values[j] = x + px[s] + static_cast<std::ptrdiff_t>(offset) * nrows + offset;
                c.count[j] = nrows - offset;
            }
        }
        return c;
    }

    MatrixXd cholmod_solve(const MatrixXd& B) const {
        std::lock_guard<std::mutex> lock(solve_mutex);
        cholmod_dense b{};
        b.nrow = static_cast<size_t>(B.rows());
        b.ncol = static_cast<size_t>(B.cols());
        b.nzmax = b.nrow * b.ncol;
        b.d = b.nrow;
        b.x = const_cast<double*>(B.data());
        b.xtype = CHOLMOD_REAL;
        b.dtype = CHOLMOD_DOUBLE;
        cholmod_factor* F = L_updated ? L_updated : L;
        if (!cholmod_solve2(CHOLMOD_A, F, &b, nullptr, &X, nullptr, &Y, &E, &common)) {
            throw SolverException("Factorization::solve: cholmod_solve2 failed (status " +
                                  std::to_string(common.status) + ")");
        }
        return Eigen::Map<const MatrixXd>(static_cast<const double*>(X->x), B.rows(), B.cols());
    }

    SolverBackend backend;
    CholmodLayout layout;
    SweepLayout sweep_layout;
    int n = 0;
    bool analyzed = false;
    bool reused_analysis = false;
    bool ready = false;
    double analyze_seconds = 0;
    double factor_seconds = 0;
    std::vector<int> pattern_outer, pattern_inner;  // of the analysed A, to check refactor()
    std::vector<double> a_diag;                     // diagonal of the factored A
    detail::SweepFactor sweep;                      // simplicial factors (copied and reordered)
    detail::SupernodalSweep supernodal_sweep;       // CHOLMOD's supernodal factor, in place
    bool use_supernodal = false;

    std::unique_ptr<EigenLLT> llt;

    // CHOLMOD state. solve2 reuses its workspaces X, Y, E between calls.
    mutable cholmod_common common{};
    cholmod_factor* L = nullptr;          // analysis + numeric factor of the last A
    cholmod_factor* L_updated = nullptr;  // simplicial LDLᵀ after update_diagonal()
    std::vector<int> inverse_perm;        // row of A -> row of the permuted system
    mutable std::mutex solve_mutex;
    mutable cholmod_dense* X = nullptr;
    mutable cholmod_dense* Y = nullptr;
    mutable cholmod_dense* E = nullptr;
};

Factorization::Factorization(SolverBackend backend, CholmodLayout layout, SweepLayout sweep_layout)
    : impl_(std::make_unique<Impl>(backend, layout, sweep_layout)) {}
Factorization::~Factorization() = default;
Factorization::Factorization(Factorization&&) noexcept = default;
Factorization& Factorization::operator=(Factorization&&) noexcept = default;

void Factorization::compute(const SparseMatrix& A) {
    constexpr const char* who = "Factorization::compute";
    impl_->ready = false;
    impl_->check_input(A, who);
    if (!A.isCompressed()) {
        SparseMatrix compressed = A;
        compressed.makeCompressed();
        compute(compressed);
        return;
    }
    const auto start = std::chrono::steady_clock::now();
    impl_->analyze(A, who);
    const auto analysed = std::chrono::steady_clock::now();
    impl_->analyze_seconds = std::chrono::duration<double>(analysed - start).count();
    if (detail::keep_mode() == detail::KeepMode::AnalysisOnly)
        throw AnalysisKept{};
    impl_->factorize(A, who);
    impl_->factor_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - analysed).count();
}

void Factorization::refactor(const SparseMatrix& A) {
    constexpr const char* who = "Factorization::refactor";
    impl_->ready = false;
    if (!impl_->analyzed) {
        throw SolverException(std::string(who) + ": no symbolic analysis (call compute() first)");
    }
    impl_->check_input(A, who);
    if (!A.isCompressed()) {
        SparseMatrix compressed = A;
        compressed.makeCompressed();
        refactor(compressed);
        return;
    }
    if (A.rows() != impl_->n) {
        throw SolverException(std::string(who) + ": matrix is " + size_text(A) +
                              " but the analysis is for " + std::to_string(impl_->n) + " by " +
                              std::to_string(impl_->n));
    }
    if (!impl_->same_pattern(A)) {
        throw SolverException(std::string(who) +
                              ": sparsity pattern differs from the analysed one (call compute())");
    }
    const auto start = std::chrono::steady_clock::now();
    impl_->factorize(A, who);
    impl_->factor_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool Factorization::reused_analysis() const {
    return impl_ && impl_->reused_analysis;
}

double Factorization::analyze_seconds() const {
    return impl_ ? impl_->analyze_seconds : 0;
}
double Factorization::factor_seconds() const {
    return impl_ ? impl_->factor_seconds : 0;
}

MatrixXd Factorization::solve(const MatrixXd& B) const {
    return solve(B, SolveKernel::Auto);
}

MatrixXd Factorization::solve(const MatrixXd& B, SolveKernel kernel) const {
    if (!ready()) {
        throw SolverException(
            "Factorization::solve: nothing is factored (compute() was not called or failed)");
    }
    if (B.rows() != impl_->n) {
        throw SolverException("Factorization::solve: right-hand side has " +
                              std::to_string(B.rows()) + " rows, the matrix " +
                              std::to_string(impl_->n));
    }
    if (impl_->n == 0 || B.cols() == 0)
        return MatrixXd::Zero(B.rows(), B.cols());
    switch (kernel) {
        case SolveKernel::Backend:
            if (impl_->backend == SolverBackend::SimplicialLLT)
                return impl_->llt->solve(B);
            return impl_->cholmod_solve(B);
        case SolveKernel::Serial:
            return impl_->sweep_solve(B, false);
        case SolveKernel::Parallel:
            return impl_->sweep_solve(B, true);
        case SolveKernel::Auto:
            break;
    }
    const bool parallel = std::thread::hardware_concurrency() >= 2 &&
                          impl_->sweep_nonzeros() >= parallel_min_nonzeros;
    return impl_->sweep_solve(B, parallel);
}

void Factorization::update_diagonal(int row, double delta) {
    constexpr const char* who = "Factorization::update_diagonal";
    Impl& m = *impl_;
    if (m.backend != SolverBackend::Cholmod) {
        throw SolverException(std::string(who) + ": the " + to_string(m.backend) +
                              " backend has no rank-1 update; refactor() instead");
    }
    if (!m.ready)
        throw SolverException(std::string(who) + ": nothing is factored");
    if (row < 0 || row >= m.n) {
        throw InvalidInputException(std::string(who) + ": row " + std::to_string(row) +
                                    " is out of range [0, " + std::to_string(m.n) + ")");
    }
    if (!std::isfinite(delta)) {
        throw InvalidInputException(std::string(who) + ": delta is not finite");
    }
    if (delta == 0.0)
        return;

    m.ready = false;  // until the factor and the sweeps agree again
    if (!m.L_updated) {
        m.L_updated = cholmod_copy_factor(m.L, &m.common);
        if (!m.L_updated ||
            !cholmod_change_factor(CHOLMOD_REAL, 0, 0, 1, 1, m.L_updated, &m.common)) {
            cholmod_free_factor(&m.L_updated, &m.common);
            throw SolverException(std::string(who) + ": out of memory converting the factor");
        }
    }
    // C = sqrt|delta| e_row, in the permuted order of L as cholmod_updown expects.
    cholmod_sparse* C =
        cholmod_allocate_sparse(static_cast<size_t>(m.n), 1, 1, 1, 1, 0, CHOLMOD_REAL, &m.common);
    if (!C)
        throw SolverException(std::string(who) + ": out of memory");
    static_cast<int*>(C->p)[0] = 0;
    static_cast<int*>(C->p)[1] = 1;
    static_cast<int*>(C->i)[0] = m.inverse_perm[row];
    static_cast<double*>(C->x)[0] = std::sqrt(std::abs(delta));
    const int ok = cholmod_updown(delta > 0 ? 1 : 0, C, m.L_updated, &m.common);
    cholmod_free_sparse(&C, &m.common);
    if (!ok || m.common.status == CHOLMOD_NOT_POSDEF) {
        cholmod_free_factor(&m.L_updated, &m.common);
        throw SolverException(std::string(who) + ": downdate of row " + std::to_string(row) +
                              " leaves the matrix not positive definite (refactor() needed)");
    }
    m.a_diag[row] += delta;
    // The update changed the columns on the path from the row to the root of the elimination
    // tree; only those are copied into the sweep layout.
    const int* Lp = static_cast<const int*>(m.L_updated->p);
    const int* Lnz = static_cast<const int*>(m.L_updated->nz);
    const int* Li = static_cast<const int*>(m.L_updated->i);
    std::vector<int> path;
    for (int j = m.inverse_perm[row]; j >= 0;) {
        path.push_back(j);
        int parent = -1;
        for (int q = Lp[j] + 1; q < Lp[j] + Lnz[j]; ++q) {
            if (parent < 0 || Li[q] < parent)
                parent = Li[q];
        }
        j = parent;
    }
    try {
        const bool ldl = !m.L_updated->is_ll;
        if (!m.sweep.update_columns(Impl::cholmod_columns(m.L_updated), path, ldl,
                                    m.a_diag.data())) {
            m.build_sweep_from_cholmod(m.L_updated, who);
        }
    } catch (const SolverException& e) {
        cholmod_free_factor(&m.L_updated, &m.common);
        throw SolverException(
            std::string(who) + ": downdate of row " + std::to_string(row) +
            " leaves the matrix not positive definite (refactor() needed): " + e.what());
    }
    m.ready = true;
}

// A moved-from Factorization has no Impl; it reports not ready.
bool Factorization::ready() const {
    return impl_ && impl_->ready;
}
int Factorization::rows() const {
    return impl_ ? impl_->n : 0;
}
bool Factorization::supernodal() const {
    if (!ready() || impl_->backend != SolverBackend::Cholmod || impl_->L_updated)
        return false;
    return impl_->L && impl_->L->is_super;
}
bool Factorization::swept_in_place() const {
    return ready() && impl_->use_supernodal;
}
SolverBackend Factorization::backend() const {
    return impl_->backend;
}
long long Factorization::factor_nonzeros() const {
    return impl_->ready ? impl_->sweep_nonzeros() : 0;
}
std::array<int, 3> Factorization::sweep_partition() const {
    if (!ready())
        return {0, 0, 0};
    auto partition = [](const auto& s) -> std::array<int, 3> {
        if (!s.independent())
            return {0, 0, s.rows()};
        return {s.part1(), s.part2(), s.top()};
    };
    return impl_->use_supernodal ? partition(impl_->supernodal_sweep) : partition(impl_->sweep);
}

long long Factorization::memory_bytes() const {
    if (!impl_)
        return 0;
    // The supernodal sweep reads CHOLMOD's factor in place: its bytes are counted there.
    long long bytes = impl_->use_supernodal ? 0 : impl_->sweep.factor_bytes();
    bytes += static_cast<long long>(impl_->n) * static_cast<long long>(sizeof(double));  // a_diag
    auto cholmod_bytes = [](const cholmod_factor* F) -> long long {
        if (!F)
            return 0;
        const long long n = static_cast<long long>(F->n);
        long long b = 3 * n * static_cast<long long>(sizeof(int));  // Perm, ColCount, ...
        if (F->is_super) {
            b += static_cast<long long>(F->xsize) * static_cast<long long>(sizeof(double));
            b += static_cast<long long>(F->ssize) * static_cast<long long>(sizeof(int));
        } else {
            b += static_cast<long long>(F->nzmax) *
                 static_cast<long long>(sizeof(double) + sizeof(int));
        }
        return b;
    };
    bytes += cholmod_bytes(impl_->L) + cholmod_bytes(impl_->L_updated);
    if (impl_->llt && impl_->ready) {
        const long long nnz = impl_->llt->matrixL().nestedExpression().nonZeros();
        bytes += nnz * static_cast<long long>(sizeof(double) + sizeof(int));
    }
    return bytes;
}

long long Factorization::factor_bytes() const {
    return impl_->ready ? impl_->sweep_bytes() : 0;
}

}  // namespace lapedit
