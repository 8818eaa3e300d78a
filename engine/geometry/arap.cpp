#include "engine/geometry/arap.h"

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "engine/geometry/exceptions.h"

namespace lapedit {
namespace {

void check_iterations(int iterations, double tolerance, const char* who) {
    if (iterations < 1 || iterations > kArapMaxIterations) {
        throw InvalidInputException(std::string(who) + ": iterations must be in [1, " +
                                    std::to_string(kArapMaxIterations) + "], got " +
                                    std::to_string(iterations));
    }
    if (!(tolerance >= 0) || !std::isfinite(tolerance)) {
        throw InvalidInputException(std::string(who) + ": tolerance must be >= 0 and finite, got " +
                                    std::to_string(tolerance));
    }
}

int rotation_count(const DeformationPatch& patch) {
    return patch.whole_mesh ? patch.size() : patch.layer_end[1];
}

// f(begin, end) over [0, n) as two halves, the first on a second thread when `parallel`. The
// halves are the same either way and their sums are added in the same order, so the result
// does not depend on the thread count.
template <class F>
double for_two_halves(int n, bool parallel, F&& f) {
    const int mid = n / 2;
    if (!parallel)
        return f(0, mid) + f(mid, n);
    double first = 0;
    std::thread worker([&] { first = f(0, mid); });
    const double second = f(mid, n);
    worker.join();
    return first + second;
}

// The rotation R maximizing tr(R S), i.e. minimizing Σ w ‖e′ − R e‖² for S = Σ w e e′ᵀ:
// R = V Uᵀ from S = U Σ Vᵀ, with the smallest singular pair's sign flipped when det(V Uᵀ) < 0.
// Fast path: V's first two columns from the eigenvectors of SᵀS, u_k = S v_k / σ_k, and the
// third pair as the cross products of the first two: that pair has det +1 on both sides, which
// is exactly the reflection fix, and σ_3 (0 on a flat one-ring) is never divided by. Half the
// cost of a 3 by 3 JacobiSVD. When σ_2 is small against σ_1 that path loses accuracy (it
// squares the condition number), so it falls back to the SVD.
Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& S) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S.transpose() * S);
    const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
    if (lambda[2] > 0 && lambda[1] > 1e-4 * lambda[2]) {
        const Eigen::Vector3d v1 = eig.eigenvectors().col(2), v2 = eig.eigenvectors().col(1);
        const Eigen::Vector3d u1 = (S * v1).normalized();
        Eigen::Vector3d u2 = S * v2;
        u2 = (u2 - u1.dot(u2) * u1).normalized();
        return v1 * u1.transpose() + v2 * u2.transpose() + v1.cross(v2) * u1.cross(u2).transpose();
    }
    if (!(lambda[2] > 0))
        return Eigen::Matrix3d::Identity();  // no deformed edge: every rotation is as good
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    if ((svd.matrixV() * U.transpose()).determinant() < 0)
        U.col(2) = -U.col(2);  // singular values are sorted: the last is the smallest
    return svd.matrixV() * U.transpose();
}

// Local step on vertices [begin, end): best rotations for the current positions, and their
// part of E with those rotations.
double local_step(ArapData& d, int begin, int end) {
    double energy = 0;
    for (int a = begin; a < end; ++a) {
        const Eigen::Vector3d pa = d.positions.col(a);
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
            const Eigen::Vector3d e_new = pa - d.positions.col(d.neighbors[h]);
            S.noalias() += d.weights[h] * d.rest_edges.col(h) * e_new.transpose();
        }
        const Eigen::Matrix3d R = best_rotation(S);
        d.rotations[a] = R;
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
            const Eigen::Vector3d e_new = pa - d.positions.col(d.neighbors[h]);
            energy += d.weights[h] * (e_new - R * d.rest_edges.col(h)).squaredNorm();
        }
    }
    return energy;
}

// b_a = Σ_b (w_ab / 2)(R_a + R_b) e_ab on the ROI rows [begin, end).
double build_rhs(ArapData& d, int begin, int end) {
    for (int a = begin; a < end; ++a) {
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
            b.noalias() += (0.5 * d.weights[h]) *
                           ((d.rotations[a] + d.rotations[d.neighbors[h]]) * d.rest_edges.col(h));
        }
        d.rhs.row(a) = b.transpose();
    }
    return 0;
}

}  // namespace

void arap_precompute(const Mesh& rest, const std::vector<int>& handles, const std::vector<int>& roi,
                     const ArapOptions& options, ArapData& data) {
    constexpr const char* who = "arap_precompute";
    if (options.threads != 1 && options.threads != 2) {
        throw InvalidInputException(std::string(who) + ": threads must be 1 or 2, got " +
                                    std::to_string(options.threads));
    }
    check_iterations(options.iterations, options.tolerance, who);
    ArapData next;
    next.options = options;
    next.handles = handles;
    next.patch = make_deformation_patch(rest, handles, roi, 2, who);
    next.rest = rest.positions();
    next.guess = next.rest;
    const DeformationPatch& patch = next.patch;
    const MatrixXd& V = rest.positions();
    const int nrot = rotation_count(patch);

    const SparseMatrix W = weight_matrix(rest, options.weights);
    next.offsets.assign(1, 0);
    std::vector<Triplet> entries;
    std::vector<double> weight_sum(nrot, 0.0);
    for (int a = 0; a < nrot; ++a) {
        const int v = patch.vertices[a];
        for (SparseMatrix::InnerIterator it(W, v); it; ++it) {  // column v = row v: W symmetric
            if (it.value() == 0)
                continue;  // clamped away: adds nothing to E
            const int b = patch.local[it.row()];
            next.neighbors.push_back(b);
            next.weights.push_back(it.value());
            weight_sum[a] += it.value();
            entries.emplace_back(a, a, it.value());
            if (b < nrot)
                entries.emplace_back(a, b, -it.value());
        }
        next.offsets.push_back(static_cast<int>(next.neighbors.size()));
    }
    next.rest_edges.resize(3, static_cast<Eigen::Index>(next.neighbors.size()));
    for (int a = 0; a < nrot; ++a) {
        for (int h = next.offsets[a]; h < next.offsets[a + 1]; ++h) {
            next.rest_edges.col(h) =
                (V.row(patch.vertices[a]) - V.row(patch.vertices[next.neighbors[h]])).transpose();
        }
    }

    std::vector<char> is_known(nrot, 0);
    std::vector<int> known;
    for (const int h : handles) {
        known.push_back(patch.local[h]);
        is_known[known.back()] = 1;
    }
    for (int k = patch.roi_size(); k < nrot; ++k) {
        known.push_back(k);
        is_known[k] = 1;
    }
    for (int k = 0; k < patch.roi_size(); ++k) {
        if (is_known[k])
            continue;
        const int v = patch.vertices[k];
        if (rest.topology().valence(v) == 0) {
            known.push_back(k);  // isolated: stays where it is
            is_known[k] = 1;
        } else if (!(weight_sum[k] > 0)) {
            throw InvalidInputException(
                std::string(who) + ": vertex " + std::to_string(v) +
                " has no positive edge weight (its cotangent weights are all clamped to zero); "
                "use uniform weights or a positive clamp_min");
        }
    }
    next.known_values.resize(static_cast<Eigen::Index>(known.size()), 3);
    for (size_t i = 0; i < known.size(); ++i)
        next.known_values.row(i) = V.row(patch.vertices[known[i]]);
    if (static_cast<int>(known.size()) < nrot) {
        SparseMatrix Q(nrot, nrot);
        Q.setFromTriplets(entries.begin(), entries.end());
        min_quad_with_fixed_precompute(Q, known, next.system, options.backend);
    } else {
        // Nothing is free (every ROI vertex is a handle): no system to factor.
        next.system.n = nrot;
        next.system.known = std::move(known);
    }

    next.rotations.assign(nrot, Eigen::Matrix3d::Identity());
    next.positions.resize(3, patch.size());
    next.rhs = MatrixXd::Zero(nrot, 3);
    data = std::move(next);
}

ArapResult arap_solve(ArapData& data, const MatrixXd& targets, int iterations, double tolerance) {
    constexpr const char* who = "arap_solve";
    if (data.patch.layer_end.empty())
        throw InvalidInputException(std::string(who) + ": arap_precompute was not run");
    check_deformation_targets(targets, data.handles.size(), who);
    check_iterations(iterations, tolerance, who);
    if (data.guess.rows() != data.rest.rows() || data.guess.cols() != 3 ||
        !data.guess.allFinite()) {
        throw InvalidInputException(std::string(who) + ": the initial guess must be " +
                                    std::to_string(data.rest.rows()) + " by 3 and finite, got " +
                                    std::to_string(data.guess.rows()) + " by " +
                                    std::to_string(data.guess.cols()));
    }
    using Clock = std::chrono::steady_clock;
    const DeformationPatch& patch = data.patch;
    const int nrot = rotation_count(patch);
    const int h = static_cast<int>(data.handles.size());
    const bool parallel = data.options.threads == 2;
    const bool has_unknowns = !data.system.unknown.empty();

    // The guess inside the ROI, the rest pose on the rings, the handles on their targets.
    for (int k = 0; k < patch.size(); ++k) {
        const MatrixXd& from = k < patch.roi_size() ? data.guess : data.rest;
        data.positions.col(k) = from.row(patch.vertices[k]).transpose();
    }
    for (int i = 0; i < h; ++i) {
        data.positions.col(patch.local[data.handles[i]]) = targets.row(i).transpose();
        data.known_values.row(i) = targets.row(i);
    }

    auto local = [&](int b, int e) { return local_step(data, b, e); };
    auto rhs = [&](int b, int e) { return build_rhs(data, b, e); };
    ArapResult result;
    result.initial_energy = for_two_halves(nrot, parallel, local);
    double previous = result.initial_energy;
    for (int it = 0; it < iterations; ++it) {
        const auto start = Clock::now();
        if (has_unknowns) {
            for_two_halves(patch.roi_size(), parallel, rhs);
            const MatrixXd X = min_quad_with_fixed_solve(data.system, data.rhs, data.known_values);
            for (const int k : data.system.unknown)
                data.positions.col(k) = X.row(k).transpose();
        }
        result.energy.push_back(for_two_halves(nrot, parallel, local));
        result.iteration_seconds.push_back(
            std::chrono::duration<double>(Clock::now() - start).count());
        // Converged: the energy no longer falls by a relative `tolerance` (also when it is 0).
        const double energy = result.energy.back();
        if (tolerance > 0 && previous - energy <= tolerance * previous)
            break;
        previous = energy;
    }

    // Only the ROI's free vertices change, so everything else stays bit for bit.
    result.positions = data.rest;
    for (const int k : data.system.unknown)
        result.positions.row(patch.vertices[k]) = data.positions.col(k).transpose();
    for (int i = 0; i < h; ++i)
        result.positions.row(data.handles[i]) = targets.row(i);
    data.guess = result.positions;
    return result;
}

ArapResult arap_solve(ArapData& data, const MatrixXd& targets) {
    return arap_solve(data, targets, data.options.iterations, data.options.tolerance);
}

ArapResult arap_deform(const Mesh& rest, const std::vector<int>& handles,
                       const std::vector<int>& roi, const MatrixXd& targets,
                       const ArapOptions& options) {
    ArapData data;
    arap_precompute(rest, handles, roi, options, data);
    return arap_solve(data, targets, options.iterations, options.tolerance);
}

}  // namespace lapedit
