#include "engine/geometry/min_quad_with_fixed.h"

#include <string>
#include <utility>

#include "engine/geometry/exceptions.h"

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

void min_quad_with_fixed_precompute(const SparseMatrix& Q, const std::vector<int>& known,
                                    MinQuadWithFixedData& data, SolverBackend backend) {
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
    MinQuadWithFixedData result{n, known, {}, {}, Factorization(backend)};
    std::vector<int> unknown_row(n, -1);
    for (int r = 0; r < n; ++r) {
        if (slot[r] < 0) {
            unknown_row[r] = static_cast<int>(result.unknown.size());
            result.unknown.push_back(r);
        }
    }
    const int u = static_cast<int>(result.unknown.size());
    SparseMatrix Qc;
    const SparseMatrix* Qp = &Q;
    if (!Q.isCompressed()) {
        Qc = Q;
        Qc.makeCompressed();
        Qp = &Qc;
    }
    result.Q_uk = select_block(*Qp, unknown_row, u, known);
    if (u > 0) {
        const SparseMatrix Q_uu = select_block(*Qp, unknown_row, u, result.unknown);
        try {
            result.solver.compute(Q_uu);
        } catch (const SolverException& e) {
            throw SolverException(
                who + ": the system is singular on the unknown rows (Q_uu is not positive " +
                "definite; for a Laplacian, a connected component may lack a fixed vertex): " +
                e.what());
        }
    }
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
    const MatrixXd X_u = data.solver.solve(rhs);
    for (int i = 0; i < u; ++i)
        X.row(data.unknown[i]) = X_u.row(i);
    return X;
}

}  // namespace lapedit
