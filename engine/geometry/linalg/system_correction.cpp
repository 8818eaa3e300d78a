#include "engine/geometry/linalg/system_correction.h"

#include <string>
#include <unordered_map>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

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

}  // namespace

SystemCorrection system_correction_build(const CorrectionBase& base, const std::vector<int>& rows,
                                         const std::vector<char>& known,
                                         const std::vector<double>& shift,
                                         const SystemCorrection* previous) {
    const std::string who = __func__;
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
    c.W = MatrixXd::Zero(n, t);
    for (int i = 0; i < t; ++i) {
        const auto it = kept.find(rows[i]);
        if (it != kept.end())
            c.W.col(i) = previous->W.col(it->second);
    }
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
    return c;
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
    const MatrixXd R = c.row_scale.asDiagonal() * (values - conditions(base, c, X));
    const MatrixXd coefficients = c.lu.solve(R);
    X.noalias() += c.W * coefficients;
}

std::int64_t system_correction_bytes(const SystemCorrection& c) {
    return static_cast<std::int64_t>(c.W.size() + 2 * c.C.size() + c.row_scale.size()) *
           static_cast<std::int64_t>(sizeof(double));
}

}  // namespace lapedit
