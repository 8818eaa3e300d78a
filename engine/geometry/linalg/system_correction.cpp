#include "engine/geometry/linalg/system_correction.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <unordered_map>
#include <utility>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

// correction_work()'s counters.
std::atomic<std::int64_t> work_solved{0}, work_full{0}, work_changed{0};

int slot_of(const CorrectionBase& base, int row) {
    return base.slot ? (*base.slot)[row] : row;
}

// F(X): the left-hand sides of the touched rows' conditions for the columns of X (#n by d).
MatrixXd conditions(const CorrectionBase& base, const SystemCorrection& c, const MatrixXd& X) {
    MatrixXd F(c.size(), X.cols());
    for (int i = 0; i < c.size(); ++i) {
        const int v = c.rows[i];
        if (c.known[i]) {
            F.row(i) = X.row(v);
            continue;
        }
        F.row(i) = c.shift[i] * X.row(v);
        for (SparseMatrix::InnerIterator it(base.Q, v); it; ++it)  // column v = row v
            F.row(i) += it.value() * X.row(it.row());
    }
    return F;
}

// The fresh columns (`fresh`: indices into c.rows) solved and scaled, then C and its LU.
void finish_correction(const CorrectionBase& base, SystemCorrection& c,
                       const std::vector<int>& fresh, const std::string& who) {
    const int n = static_cast<int>(base.Q.rows());
    const int t = c.size();
    const std::vector<int>& rows = c.rows;
    if (!fresh.empty()) {
        // One multi-column solve: e_v on the free rows for a base-free row, −Q_Uv for a known.
        const int u = base.solver.rows();
        MatrixXd R = MatrixXd::Zero(u, static_cast<Eigen::Index>(fresh.size()));
        for (size_t j = 0; j < fresh.size(); ++j) {
            const int v = rows[fresh[j]];
            const int s = slot_of(base, v);
            if (s >= 0) {
                R(s, j) = 1.0;
                continue;
            }
            for (SparseMatrix::InnerIterator it(base.Q, v); it; ++it) {
                const int k = slot_of(base, static_cast<int>(it.row()));
                if (k >= 0)
                    R(k, j) = -it.value();
            }
        }
        const MatrixXd Wu = base.solver.solve(R);
        work_solved += static_cast<std::int64_t>(fresh.size());
        for (int k = 0; k < n; ++k) {
            const int s = slot_of(base, k);
            if (s < 0)
                continue;
            for (size_t j = 0; j < fresh.size(); ++j)
                c.W(k, fresh[j]) = Wu(s, j);
        }
        for (size_t j = 0; j < fresh.size(); ++j) {
            const int v = rows[fresh[j]];
            if (slot_of(base, v) < 0)
                c.W(v, fresh[j]) = 1.0;
            // Scaled to a unit maximum: the result does not depend on the columns' scale, C's
            // conditioning does.
            const double m = c.W.col(fresh[j]).cwiseAbs().maxCoeff();
            if (m > 0)
                c.W.col(fresh[j]) /= m;
        }
    }
    c.C = conditions(base, c, c.W);
    c.row_scale = VectorXd::Ones(t);
    for (int i = 0; i < t; ++i) {
        const double m = t > 0 ? c.C.row(i).cwiseAbs().maxCoeff() : 0.0;
        if (!(m > 0)) {
            throw SolverException(who + ": the changed system is singular at row " +
                                  std::to_string(rows[i]));
        }
        c.row_scale[i] = 1.0 / m;
    }
    c.C = c.row_scale.asDiagonal() * c.C;
    if (t > 0) {
        c.lu.compute(c.C);
        const double rcond = c.lu.rcond();
        if (!(rcond > 1e-13)) {
            throw SolverException(who + ": the changed system is singular (reciprocal condition " +
                                  "number " + std::to_string(rcond) + " of its " +
                                  std::to_string(t) + " touched rows)");
        }
    }
}

// Whether `previous` has exactly the first rows of `rows`, in order: its columns are then the
// first ones of the new correction.
bool rows_start_with(const SystemCorrection& previous, const std::vector<int>& rows) {
    return previous.rows.size() <= rows.size() &&
           std::equal(previous.rows.begin(), previous.rows.end(), rows.begin());
}

// system_correction_build; with a `donor` (`previous` itself, a prefix of rows) the previous
// columns are moved in (the matrix grows in place) instead of copied, and moved back on a
// failure.
SystemCorrection build_correction(const CorrectionBase& base, const std::vector<int>& rows,
                                  const std::vector<char>& known, const std::vector<double>& shift,
                                  const SystemCorrection* previous, SystemCorrection* donor,
                                  const std::string& who) {
    const int n = static_cast<int>(base.Q.rows());
    const int t = static_cast<int>(rows.size());
    if (known.size() != rows.size() || shift.size() != rows.size()) {
        throw InvalidInputException(who + ": " + std::to_string(rows.size()) + " rows but " +
                                    std::to_string(known.size()) + " states and " +
                                    std::to_string(shift.size()) + " shifts");
    }
    if (base.Q.cols() != n || (base.slot && static_cast<int>(base.slot->size()) != n)) {
        throw InvalidInputException(who + ": the base matrix is " + std::to_string(n) + " by " +
                                    std::to_string(base.Q.cols()) + " with a slot list of " +
                                    std::to_string(base.slot ? base.slot->size() : n));
    }
    std::unordered_map<int, int> kept;  // row -> its column in `previous`
    if (previous) {
        for (int i = 0; i < previous->size(); ++i)
            kept.emplace(previous->rows[i], i);
    }
    std::vector<char> seen(n, 0);
    std::vector<int> fresh;  // indices into rows of the columns to solve for
    for (int i = 0; i < t; ++i) {
        const int v = rows[i];
        if (v < 0 || v >= n) {
            throw InvalidInputException(who + ": row " + std::to_string(v) +
                                        " is out of range [0, " + std::to_string(n) + ")");
        }
        if (seen[v])
            throw InvalidInputException(who + ": row " + std::to_string(v) + " is given twice");
        seen[v] = 1;
        if (!kept.count(v))
            fresh.push_back(i);
    }

    SystemCorrection c;
    c.rows = rows;
    c.known = known;
    c.shift = shift;
    for (int i = 0; i < t; ++i) {
        if (c.known[i])
            c.shift[i] = 0;
    }
    for (int i = 0; i < t; ++i) {
        const auto it = kept.find(rows[i]);
        if (it == kept.end() || previous->known[it->second] != c.known[i] ||
            previous->shift[it->second] != c.shift[i])
            c.changed.push_back(i);
    }
    const int kept_columns = donor ? donor->size() : 0;
    if (donor) {
        c.W = std::move(donor->W);
        c.W.conservativeResize(n, t);  // column-major: the kept columns stay where they are
        c.W.rightCols(t - kept_columns).setZero();
    } else {
        c.W = MatrixXd::Zero(n, t);
        for (int i = 0; i < t; ++i) {
            const auto it = kept.find(rows[i]);
            if (it != kept.end())
                c.W.col(i) = previous->W.col(it->second);
        }
    }
    // A failure below gives the previous correction its columns back.
    const auto give_back = [&] {
        if (donor) {
            c.W.conservativeResize(n, kept_columns);
            donor->W = std::move(c.W);
        }
    };
    try {
        finish_correction(base, c, fresh, who);
    } catch (...) {
        give_back();
        throw;
    }
    return c;
}

}  // namespace

SystemCorrection system_correction_build(const CorrectionBase& base, const std::vector<int>& rows,
                                         const std::vector<char>& known,
                                         const std::vector<double>& shift,
                                         const SystemCorrection* previous) {
    return build_correction(base, rows, known, shift, previous, nullptr, __func__);
}

SystemCorrection system_correction_extend(const CorrectionBase& base, const std::vector<int>& rows,
                                          const std::vector<char>& known,
                                          const std::vector<double>& shift,
                                          SystemCorrection& previous) {
    const bool take = rows_start_with(previous, rows) && previous.W.cols() == previous.size() &&
                      previous.W.rows() == base.Q.rows();
    return build_correction(base, rows, known, shift, &previous, take ? &previous : nullptr,
                            __func__);
}

void system_correction_apply(const CorrectionBase& base, const SystemCorrection& c,
                             const MatrixXd& values, MatrixXd& X) {
    const std::string who = __func__;
    if (X.rows() != base.Q.rows() || values.rows() != c.size() || values.cols() != X.cols()) {
        throw InvalidInputException(
            who + ": X is " + std::to_string(X.rows()) + " by " + std::to_string(X.cols()) +
            " and the values " + std::to_string(values.rows()) + " by " +
            std::to_string(values.cols()) + " for " + std::to_string(base.Q.rows()) + " rows and " +
            std::to_string(c.size()) + " touched rows");
    }
    // Nothing to correct; and Eigen's LU solve of a 0-column right-hand side binds a reference
    // to its null data (UBSan reports it).
    if (c.empty() || X.cols() == 0)
        return;
    work_full += X.cols();
    const MatrixXd R = c.row_scale.asDiagonal() * (values - conditions(base, c, X));
    const MatrixXd coefficients = c.lu.solve(R);
    X.noalias() += c.W * coefficients;
}

MatrixXd system_correction_changed_response(const SystemCorrection& c) {
    const int d = static_cast<int>(c.changed.size());
    if (d == 0)
        return MatrixXd::Zero(c.W.rows(), 0);
    MatrixXd E = MatrixXd::Zero(c.size(), d);
    for (int j = 0; j < d; ++j)
        E(c.changed[j], j) = 1.0;
    const MatrixXd inverse_columns = c.lu.solve(E);  // #t by #d: C⁻¹'s changed columns
    return c.W * inverse_columns;
}

void system_correction_apply_changed(const CorrectionBase& base, const SystemCorrection& c,
                                     const MatrixXd& Z, const MatrixXd& values, MatrixXd& X) {
    const std::string who = __func__;
    const int d = static_cast<int>(c.changed.size());
    if (X.rows() != base.Q.rows() || Z.rows() != X.rows() || Z.cols() != d || values.rows() != d ||
        values.cols() != X.cols()) {
        throw InvalidInputException(
            who + ": X is " + std::to_string(X.rows()) + " by " + std::to_string(X.cols()) +
            ", Z " + std::to_string(Z.rows()) + " by " + std::to_string(Z.cols()) +
            " and the values " + std::to_string(values.rows()) + " by " +
            std::to_string(values.cols()) + " for " + std::to_string(base.Q.rows()) + " rows and " +
            std::to_string(d) + " changed rows");
    }
    if (d == 0 || X.cols() == 0)
        return;
    work_changed += X.cols();
    // The residual of the changed rows' conditions, scaled as C's rows; on the other touched
    // rows X already meets them.
    MatrixXd R(d, X.cols());
    for (int j = 0; j < d; ++j) {
        const int i = c.changed[j];
        const int v = c.rows[i];
        if (c.known[i]) {
            R.row(j) = values.row(j) - X.row(v);
        } else {
            R.row(j) = values.row(j) - c.shift[i] * X.row(v);
            for (SparseMatrix::InnerIterator it(base.Q, v); it; ++it)
                R.row(j) -= it.value() * X.row(it.row());
        }
        R.row(j) *= c.row_scale[i];
    }
    X.noalias() += Z * R;
}

std::int64_t system_correction_bytes(const SystemCorrection& c) {
    return static_cast<std::int64_t>(c.W.size() + 2 * c.C.size() + c.row_scale.size()) *
           static_cast<std::int64_t>(sizeof(double));
}

CorrectionWork correction_work() {
    return {work_solved.load(), work_full.load(), work_changed.load()};
}

}  // namespace lapedit
