#include "engine/geometry/linalg/min_quad_with_fixed.h"

#include <string>
#include <utility>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/core/huge_pages.h"

namespace lapedit {

namespace {

// Columns `cols` of Q restricted to the rows with new_row[r] >= 0, renumbered. One pass over
// those columns of Q straight into compressed storage; rows stay ascending because new_row
// is increasing on the rows it keeps.
SparseMatrix select_block(const SparseMatrix& Q, const std::vector<int>& new_row, int num_rows,
                          const std::vector<int>& cols) {
    const int num_cols = static_cast<int>(cols.size());
    std::vector<int> outer(num_cols + 1, 0);
    for (int c = 0; c < num_cols; ++c) {
        int count = 0;
        for (SparseMatrix::InnerIterator it(Q, cols[c]); it; ++it) {
            if (new_row[it.row()] >= 0)
                ++count;
        }
        outer[c + 1] = outer[c] + count;
    }
    SparseMatrix S(num_rows, num_cols);
    S.resizeNonZeros(outer[num_cols]);
    advise_huge_pages(S.valuePtr(), sizeof(double) * outer[num_cols]);
    advise_huge_pages(S.innerIndexPtr(), sizeof(int) * outer[num_cols]);
    std::copy(outer.begin(), outer.end(), S.outerIndexPtr());
    int q = 0;
    for (int c = 0; c < num_cols; ++c) {
        for (SparseMatrix::InnerIterator it(Q, cols[c]); it; ++it) {
            const int r = new_row[it.row()];
            if (r < 0)
                continue;
            S.innerIndexPtr()[q] = r;
            S.valuePtr()[q] = it.value();
            ++q;
        }
    }
    return S;
}

}  // namespace

void min_quad_with_fixed_precompute(SparseMatrix Q, const std::vector<int>& known,
                                    MinQuadWithFixedData& data, SolverBackend backend,
                                    SweepLayout sweep_layout) {
    const std::string who = __func__;
    if (Q.rows() != Q.cols()) {
        throw InvalidInputException(who + ": Q is " + std::to_string(Q.rows()) + " by " +
                                    std::to_string(Q.cols()) + ", not square");
    }
    const int n = static_cast<int>(Q.rows());
    // position of each row among the known (>= 0) or the unknown (< 0: -1 - index) rows
    std::vector<int> slot(n, -1);
    for (int c = 0; c < static_cast<int>(known.size()); ++c) {
        const int id = known[c];
        if (id < 0 || id >= n) {
            throw InvalidInputException(who + ": known id " + std::to_string(id) +
                                        " is out of range [0, " + std::to_string(n) + ")");
        }
        if (slot[id] >= 0) {
            throw InvalidInputException(who + ": known id " + std::to_string(id) +
                                        " is given twice (positions " + std::to_string(slot[id]) +
                                        " and " + std::to_string(c) + ")");
        }
        slot[id] = c;
    }

    // Built aside and moved in at the end, so a failure leaves `data` as it was.
    MinQuadWithFixedData result;
    result.n = n;
    result.known = known;
    result.solver = Factorization(backend, CholmodLayout::Auto, sweep_layout);
    std::vector<int> unknown_row(n, -1);
    for (int r = 0; r < n; ++r) {
        if (slot[r] < 0) {
            unknown_row[r] = static_cast<int>(result.unknown.size());
            result.unknown.push_back(r);
        }
    }
    const int u = static_cast<int>(result.unknown.size());
    Q.makeCompressed();  // nothing to do when it is
    result.Q_uk = select_block(Q, unknown_row, u, known);
    if (u > 0) {
        const SparseMatrix Q_uu = select_block(Q, unknown_row, u, result.unknown);
        try {
            result.solver.compute(Q_uu);
        } catch (const SolverException& e) {
            throw SolverException(
                who + ": the system is singular on the unknown rows (Q_uu is not positive " +
                "definite; for a Laplacian, a connected component may lack a fixed vertex): " +
                e.what());
        }
    }
    result.Q = std::move(Q);
    result.slot = std::move(unknown_row);
    data = std::move(result);
}

MatrixXd min_quad_with_fixed_solve(const MinQuadWithFixedData& data, const MatrixXd& B,
                                   const MatrixXd& Y) {
    const std::string who = __func__;
    const int n = data.n;
    const int k = static_cast<int>(data.known.size());
    const int u = static_cast<int>(data.unknown.size());
    if (Y.rows() != k) {
        throw InvalidInputException(who + ": Y has " + std::to_string(Y.rows()) + " rows for " +
                                    std::to_string(k) + " known rows");
    }
    if (B.rows() != 0 && B.rows() != n) {
        throw InvalidInputException(who + ": B has " + std::to_string(B.rows()) +
                                    " rows, expected " + std::to_string(n) + " (or 0 for zero)");
    }
    // With no known row, Y may be 0 by 0 and B alone gives the number of columns.
    const bool y_gives_columns = k > 0 || B.rows() == 0;
    if (B.rows() != 0 && y_gives_columns && B.cols() != Y.cols()) {
        throw InvalidInputException(who + ": B has " + std::to_string(B.cols()) +
                                    " columns but Y has " + std::to_string(Y.cols()));
    }
    if (u > 0 && !data.solver.ready()) {
        throw SolverException(who + ": not precomputed (call min_quad_with_fixed_precompute)");
    }
    const int d = static_cast<int>(y_gives_columns ? Y.cols() : B.cols());
    MatrixXd X(n, d);
    for (int c = 0; c < k; ++c)
        X.row(data.known[c]) = Y.row(c);
    if (u == 0)
        return X;

    // rhs = B_u − Q_uk Y
    MatrixXd rhs = k > 0 ? MatrixXd(-(data.Q_uk * Y)) : MatrixXd::Zero(u, d);
    if (B.rows() != 0) {
        for (int i = 0; i < u; ++i)
            rhs.row(i) += B.row(data.unknown[i]);
    }
    const MatrixXd X_u = min_quad_with_fixed_solve_unknowns(data, rhs);
    for (int i = 0; i < u; ++i)
        X.row(data.unknown[i]) = X_u.row(i);
    return X;
}

MatrixXd min_quad_with_fixed_solve_unknowns(const MinQuadWithFixedData& data, const MatrixXd& R) {
    const std::string who = __func__;
    const int u = static_cast<int>(data.unknown.size());
    if (R.rows() != u) {
        throw InvalidInputException(who + ": R has " + std::to_string(R.rows()) + " rows for " +
                                    std::to_string(u) + " unknown rows");
    }
    if (!data.solver.ready())
        throw SolverException(who + ": not precomputed (call min_quad_with_fixed_precompute)");
    if (data.correction.empty())
        return data.solver.solve(R);
    // The homogeneous problem Q_uu Z = R of the current unknown rows, in the factored rows'
    // terms: known rows at 0, R on the rows free in both, the touched rows' conditions
    // (0 on the added known rows, R on the released ones) imposed by the correction.
    const CorrectionBase base{data.Q, &data.slot, data.solver};
    MatrixXd Rb = MatrixXd::Zero(data.solver.rows(), R.cols());
    for (int i = 0; i < u; ++i) {
        const int s = data.slot[data.unknown[i]];
        if (s >= 0)
            Rb.row(s) = R.row(i);
    }
    const MatrixXd Xb = data.solver.solve(Rb);
    MatrixXd X = MatrixXd::Zero(data.n, R.cols());
    for (int r = 0; r < data.n; ++r) {
        if (data.slot[r] >= 0)
            X.row(r) = Xb.row(data.slot[r]);
    }
    const SystemCorrection& c = data.correction;
    MatrixXd values = MatrixXd::Zero(c.size(), R.cols());
    for (int i = 0; i < c.size(); ++i) {
        if (!c.known[i])
            values.row(i) = R.row(data.position[c.rows[i]]);
    }
    system_correction_apply(base, c, values, X);
    MatrixXd Z(u, R.cols());
    for (int i = 0; i < u; ++i)
        Z.row(i) = X.row(data.unknown[i]);
    return Z;
}

bool min_quad_with_fixed_change_known(MinQuadWithFixedData& data, const std::vector<int>& known,
                                      int max_touched) {
    const std::string who = __func__;
    const int n = data.n;
    if (!data.solver.ready() || static_cast<int>(data.slot.size()) != n)
        return false;
    std::vector<int> position(n, 0);  // 1 + index in `known` for the known rows, 0 else
    for (int c = 0; c < static_cast<int>(known.size()); ++c) {
        const int id = known[c];
        if (id < 0 || id >= n) {
            throw InvalidInputException(who + ": known id " + std::to_string(id) +
                                        " is out of range [0, " + std::to_string(n) + ")");
        }
        if (position[id] > 0) {
            throw InvalidInputException(
                who + ": known id " + std::to_string(id) + " is given twice (positions " +
                std::to_string(position[id] - 1) + " and " + std::to_string(c) + ")");
        }
        position[id] = c + 1;
    }
    // Touched: every row touched before, and the rows whose state now differs from the
    // factored one.
    std::vector<int> rows = data.correction.rows;
    std::vector<char> touched(n, 0);
    for (const int r : rows)
        touched[r] = 1;
    for (int r = 0; r < n; ++r) {
        const bool factored_known = data.slot[r] < 0;
        if (!touched[r] && factored_known != (position[r] > 0)) {
            rows.push_back(r);
            touched[r] = 1;
        }
    }
    if (static_cast<int>(rows.size()) > max_touched)
        return false;
    MinQuadWithFixedData next;
    next.n = n;
    next.known = known;
    next.position.assign(n, -1);
    for (int r = 0; r < n; ++r) {
        if (position[r] == 0) {
            next.position[r] = static_cast<int>(next.unknown.size());
            next.unknown.push_back(r);
        }
    }
    next.Q_uk = select_block(data.Q, next.position, static_cast<int>(next.unknown.size()), known);
    std::vector<char> now_known(rows.size());
    for (size_t i = 0; i < rows.size(); ++i)
        now_known[i] = position[rows[i]] > 0;
    const CorrectionBase base{data.Q, &data.slot, data.solver};
    // The kept columns move over (data.correction loses them only on success).
    next.correction = system_correction_extend(
        base, rows, now_known, std::vector<double>(rows.size(), 0.0), data.correction);
    // Nothing can throw below: move the new parts in, keep the factor and Q.
    data.known = std::move(next.known);
    data.unknown = std::move(next.unknown);
    data.Q_uk = std::move(next.Q_uk);
    data.position = std::move(next.position);
    data.correction = std::move(next.correction);
    return true;
}

}  // namespace lapedit
