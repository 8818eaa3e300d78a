#include "engine/geometry/deform/arap.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/core/huge_pages.h"
#include "engine/geometry/deform/arap_rotation.h"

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

// Work is cut into chunks of this many vertices at fixed places; a chunk's energy is summed in
// vertex order and the chunks' sums in chunk order, so the result is the same bits whichever
// thread ran which chunk, and with one thread or two.
constexpr int kChunk = 256;
// Below this many vertices a step takes well under a millisecond and starting a thread would
// eat the gain: one thread.
constexpr int kParallelMinVertices = 8192;

// f(begin, end) for every chunk of [0, n); returns the Σ of f in chunk order. With `parallel`,
// a second thread takes chunks from the same counter, so a thread that gets no core (a shared
// machine) costs little more than its start: the other runs the remaining chunks.
template <class F>
double for_chunks(int n, bool parallel, std::vector<double>& sums, F&& f) {
    const int chunks = (n + kChunk - 1) / kChunk;
    sums.assign(chunks, 0.0);
    std::atomic<int> next{0};
    auto run = [&] {
        for (int c = next++; c < chunks; c = next++)
            sums[c] = f(c * kChunk, std::min(n, (c + 1) * kChunk));
    };
    if (parallel && n >= kParallelMinVertices && std::thread::hardware_concurrency() >= 2) {
        std::thread worker(run);
        run();
        worker.join();
    } else {
        run();
    }
    double total = 0;
    for (const double s : sums)
        total += s;
    return total;
}

// Best rotation, rotated edges and energy of rotation vertex a for the current positions.
void local_vertex(ArapData& d, int a) {
    const Eigen::Vector3d pa = d.positions.col(a);
    Eigen::Matrix3d& S = d.covariances[a];
    S.setZero();
    for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
        const Eigen::Vector3d e_new = pa - d.positions.col(d.neighbors[h]);
        S.noalias() += d.weights[h] * d.rest_edges.col(h) * e_new.transpose();
    }
}

double vertex_energy(ArapData& d, int a) {
    const Eigen::Vector3d pa = d.positions.col(a);
    const Eigen::Matrix3d& R = d.rotations[a];
    double ea = 0;
    for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
        const Eigen::Vector3d e_new = pa - d.positions.col(d.neighbors[h]);
        const Eigen::Vector3d r = R * d.rest_edges.col(h);
        d.rotated_edges.col(h) = r;  // kept for the right-hand side
        ea += d.weights[h] * (e_new - r).squaredNorm();
    }
    return ea;
}

// Local step on rotation vertices [begin, end): best rotations for the current positions, and
// their part of E with those rotations. With `reuse`, only the vertices whose one-ring moved
// (d.moved) since the last local step are recomputed: the others' covariances are the same
// bits, so their rotations and energies are too (best_rotations depends on S alone).
double local_step(ArapData& d, int begin, int end, bool reuse) {
    if (!reuse) {
        for (int a = begin; a < end; ++a)
            local_vertex(d, a);
        best_rotations(d.covariances.data() + begin, end - begin, d.rotations.data() + begin);
        for (int a = begin; a < end; ++a)
            d.vertex_energy[a] = vertex_energy(d, a);
    } else {
        for (int a = begin; a < end; ++a) {
            bool moved = d.moved[a];
            for (int h = d.offsets[a]; h < d.offsets[a + 1] && !moved; ++h)
                moved = d.moved[d.neighbors[h]];
            if (!moved)
                continue;
            local_vertex(d, a);
            best_rotations(d.covariances.data() + a, 1, d.rotations.data() + a);
            d.vertex_energy[a] = vertex_energy(d, a);
        }
    }
    double energy = 0;
    for (int a = begin; a < end; ++a)
        energy += d.vertex_energy[a];
    return energy;
}

// The global step's right-hand side on the unknown rows [begin, end), straight into the
// factor's row order: b_a − (Q_uk Y)_a with b_a = Σ_b (w_ab / 2)(R_a + R_b) e_ab. As e_ba =
// −e_ab, R_b e_ab is minus the rotated edge the local step kept for the twin half-edge b → a,
// so b_a = Σ_h (w_h / 2)(r_h − r_twin(h)): no matrix product here.
double build_rhs(ArapData& d, int begin, int end) {
    for (int i = begin; i < end; ++i) {
        const int a = d.system.unknown[i];
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h)
            b.noalias() +=
                d.weights[h] * (d.rotated_edges.col(h) - d.rotated_edges.col(d.twins[h]));
        d.rhs.row(i) = 0.5 * b.transpose() - d.known_term.row(i);
    }
    return 0;
}

// The global step with the unknown rows' right-hand side in d.rhs: their positions into
// d.positions. On the factor of exactly these known rows, one back-substitution. After a change
// of the handles (a correction of the factor, system_correction.h) it is the same arithmetic as
// min_quad_with_fixed_solve_unknowns (the same bits), fused: the right-hand side goes straight
// into the factored rows' order, the touched rows' conditions read the factor's solution where
// it is, and X = X_b + W·c is formed row block by row block as it is written out, so the
// dense columns W are read once and nothing of #n rows is copied.
void global_step(ArapData& d, bool parallel) {
    MinQuadWithFixedData& s = d.system;
    const int u = static_cast<int>(s.unknown.size());
    const SystemCorrection& c = s.correction;
    if (c.empty()) {
        const MatrixXd X = s.solver.solve(d.rhs);
        for (int i = 0; i < u; ++i)
            d.positions.col(s.unknown[i]) = X.row(i).transpose();
        return;
    }
    MatrixXd& Rb = d.factored_rhs;
    Rb.setZero(s.solver.rows(), 3);
    for (int i = 0; i < u; ++i) {
        const int k = s.slot[s.unknown[i]];
        if (k >= 0)
            Rb.row(k) = d.rhs.row(i);
    }
    const MatrixXd Xb = s.solver.solve(Rb);
    // Row r of the base solution over all #n rows (0 on the rows the factor holds known).
    auto base_row = [&](int r) -> Eigen::RowVector3d {
        const int k = s.slot[r];
        return k >= 0 ? Eigen::RowVector3d(Xb.row(k)) : Eigen::RowVector3d::Zero();
    };
    // The touched rows' conditions F (system_correction.cpp's, term for term) against their
    // values: 0 on the rows now known, the right-hand side on the rows now free.
    const int t = c.size();
    MatrixXd F(t, 3), values = MatrixXd::Zero(t, 3);
    for (int i = 0; i < t; ++i) {
        const int v = c.rows[i];
        if (c.known[i]) {
            F.row(i) = base_row(v);
            continue;
        }
        values.row(i) = d.rhs.row(s.position[v]);
        F.row(i) = c.shift[i] * base_row(v);
        for (SparseMatrix::InnerIterator it(s.Q, v); it; ++it)
            F.row(i) += it.value() * base_row(static_cast<int>(it.row()));
    }
    const MatrixXd R = c.row_scale.asDiagonal() * (values - F);
    const MatrixXd coefficients = c.lu.solve(R);
    // X = X_b + W·c on the unknown rows, a chunk of rows at a time: for each column of W its
    // part of the chunk's rows (one pass over W, sequential in memory), the sum over the
    // columns in column order as the dense product forms it, then X_b added.
    const double* W = c.W.data();
    const Eigen::Index n = c.W.rows();
    auto fuse = [&](int begin, int end) {
        double acc[3][kChunk];
        const int m = end - begin;
        for (int j = 0; j < t; ++j) {
            const double* w = W + j * n;
            const double c0 = coefficients(j, 0), c1 = coefficients(j, 1), c2 = coefficients(j, 2);
            for (int q = 0; q < m; ++q) {
                const double x = w[s.unknown[begin + q]];
                if (j == 0) {
                    acc[0][q] = x * c0;
                    acc[1][q] = x * c1;
                    acc[2][q] = x * c2;
                } else {
                    acc[0][q] += x * c0;
                    acc[1][q] += x * c1;
                    acc[2][q] += x * c2;
                }
            }
        }
        for (int q = 0; q < m; ++q) {
            const int r = s.unknown[begin + q];
            const Eigen::RowVector3d b = base_row(r);
            d.positions(0, r) = b[0] + acc[0][q];
            d.positions(1, r) = b[1] + acc[1][q];
            d.positions(2, r) = b[2] + acc[2][q];
        }
        return 0.0;
    };
    for_chunks(u, parallel, d.chunk_sums, fuse);
}

// Sizes the half-edge arrays of `d` for `count` half-edges.
void resize_half_edges(ArapData& d, size_t count) {
    resize_advised(d.neighbors, count);
    resize_advised(d.weights, count);
    d.rest_edges.resize(3, static_cast<Eigen::Index>(count));
    advise_huge_pages(d.rest_edges.data(), d.rest_edges.size() * sizeof(double));
}

// The one-rings of the rotation vertices from the weight matrix (uniform and polygon weights):
// column v of W (= row v, W symmetric) in ascending rows, the zero weights left out.
void matrix_rings(const Mesh& rest, const WeightOptions& options, int nrot, ArapData& d,
                  std::vector<double>& weight_sum) {
    const DeformationPatch& patch = d.patch;
    const MatrixXd& V = rest.positions();
    const SparseMatrix W = weight_matrix(rest, options);
    d.offsets.assign(nrot + 1, 0);
    for (int a = 0; a < nrot; ++a) {
        int count = 0;
        for (SparseMatrix::InnerIterator it(W, patch.vertices[a]); it; ++it)
            count += it.value() != 0 ? 1 : 0;  // clamped away: adds nothing to E
        d.offsets[a + 1] = d.offsets[a] + count;
    }
    resize_half_edges(d, d.offsets[nrot]);
    for (int a = 0; a < nrot; ++a) {
        const int v = patch.vertices[a];
        int h = d.offsets[a];
        for (SparseMatrix::InnerIterator it(W, v); it; ++it) {
            if (it.value() == 0)
                continue;
            d.neighbors[h] = patch.local[it.row()];
            d.weights[h] = it.value();
            d.rest_edges.col(h) = (V.row(v) - V.row(it.row())).transpose();
            weight_sum[a] += it.value();
            ++h;
        }
    }
}

// The same rings for cotangent weights on triangles (or a polygon mesh's fan), straight from
// the faces into the mesh's adjacency, without the weight matrix: each face adds half its
// corner's cotangent to the opposite edge, in face order, as weight_matrix's triplet sum does,
// then the sum is clamped as there, so the weights are the same bits. False for the other
// weights (matrix_rings builds those).
bool cotangent_rings(const Mesh& rest, const WeightOptions& options, int nrot, ArapData& d,
                     std::vector<double>& weight_sum) {
    const bool polygonal = rest.has_polygons() && options.polygons == PolygonOperator::Polygon;
    if (options.weights != Weights::Cotangent || polygonal)
        return false;
    const DeformationPatch& patch = d.patch;
    const MatrixXd& V = rest.positions();
    const MatrixXi& F = rest.faces();
    const Topology& topo = rest.topology();
    const std::vector<int>& ring_start = topo.adjacency_offsets;
    const std::vector<int>& ring = topo.adjacency;
    auto slot_of = [&](int i, int j) {
        int s = ring_start[i];
        while (ring[s] != j)
            ++s;
        return s;
    };
    // Only the rotation vertices' rings are read: without an ROI, every vertex's.
    std::vector<char> wanted;
    if (!patch.whole_mesh) {
        wanted.assign(rest.num_vertices(), 0);
        for (int a = 0; a < nrot; ++a)
            wanted[patch.vertices[a]] = 1;
    }
    const MatrixXd C = face_cotangents(rest);
    std::vector<double> slot_weight;
    resize_advised(slot_weight, ring.size());
    for (int f = 0; f < F.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const int i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
            const double half = 0.5 * C(f, k);
            if (patch.whole_mesh || wanted[i])
                slot_weight[slot_of(i, j)] += half;
            if (patch.whole_mesh || wanted[j])
                slot_weight[slot_of(j, i)] += half;
        }
    }
    auto weight_at = [&](int s) {
        const double w = slot_weight[s];
        return options.clamp ? std::max(w, options.clamp_min) : w;
    };
    d.offsets.assign(nrot + 1, 0);
    for (int a = 0; a < nrot; ++a) {
        const int v = patch.vertices[a];
        int count = 0;
        for (int s = ring_start[v]; s < ring_start[v + 1]; ++s)
            count += weight_at(s) != 0 ? 1 : 0;  // clamped away: adds nothing to E
        d.offsets[a + 1] = d.offsets[a] + count;
    }
    resize_half_edges(d, d.offsets[nrot]);
    for (int a = 0; a < nrot; ++a) {
        const int v = patch.vertices[a];
        int h = d.offsets[a];
        for (int s = ring_start[v]; s < ring_start[v + 1]; ++s) {
            const double w = weight_at(s);
            if (w == 0)
                continue;
            const int u = ring[s];
            d.neighbors[h] = patch.local[u];
            d.weights[h] = w;
            d.rest_edges.col(h) = (V.row(v) - V.row(u)).transpose();
            weight_sum[a] += w;
            ++h;
        }
    }
    return true;
}

// Q = Σ_ab w_ab (e_a − e_b)(e_a − e_b)ᵀ over the rotation vertices' half-edges, straight into
// compressed columns: column a holds Σ_b w_ab on the diagonal and −w_ab for each neighbour
// b < nrot (W symmetric, so column a is row a). The diagonal is `weight_sum[a]`, the same sum
// in the same order as summing the half-edges' entries, so the matrix is the same bits as a
// triplet assembly of them; a vertex without a weighted half-edge has no entry.
SparseMatrix arap_system_matrix(const ArapData& d, const std::vector<double>& weight_sum,
                                int nrot) {
    SparseMatrix Q(nrot, nrot);
    std::vector<int> outer(nrot + 1, 0);
    for (int a = 0; a < nrot; ++a) {
        int count = d.offsets[a + 1] > d.offsets[a] ? 1 : 0;
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h)
            count += d.neighbors[h] < nrot ? 1 : 0;
        outer[a + 1] = outer[a] + count;
    }
    Q.resizeNonZeros(outer[nrot]);
    advise_huge_pages(Q.valuePtr(), sizeof(double) * outer[nrot]);
    advise_huge_pages(Q.innerIndexPtr(), sizeof(int) * outer[nrot]);
    std::copy(outer.begin(), outer.end(), Q.outerIndexPtr());
    int* rows = Q.innerIndexPtr();
    double* values = Q.valuePtr();
    for (int a = 0; a < nrot; ++a) {
        if (d.offsets[a + 1] == d.offsets[a])
            continue;
        // Insertion into the column's ascending rows: a one-ring is a handful of entries.
        int end = outer[a];
        auto insert = [&](int row, double value) {
            int k = end++;
            for (; k > outer[a] && rows[k - 1] > row; --k) {
                rows[k] = rows[k - 1];
                values[k] = values[k - 1];
            }
            rows[k] = row;
            values[k] = value;
        };
        insert(a, weight_sum[a]);
        for (int h = d.offsets[a]; h < d.offsets[a + 1]; ++h) {
            if (d.neighbors[h] < nrot)
                insert(d.neighbors[h], -d.weights[h]);
        }
    }
    return Q;
}

// The global step's known rows: the handles (in order), then ring 1, then the ROI's isolated
// vertices (they stay where they are). A free vertex without a positive weight is an error.
std::vector<int> known_rows(const Mesh& rest, const DeformationPatch& patch,
                            const std::vector<int>& handles, const std::vector<double>& weight_sum,
                            const char* who) {
    const int nrot = rotation_count(patch);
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
            known.push_back(k);
            is_known[k] = 1;
        } else if (!(weight_sum[k] > 0)) {
            throw InvalidInputException(
                std::string(who) + ": vertex " + std::to_string(v) +
                " has no positive edge weight (its cotangent weights are all clamped to zero); "
                "use uniform weights or a positive clamp_min");
        }
    }
    return known;
}

void fill_known_values(ArapData& d, const MatrixXd& V) {
    d.known_values.resize(static_cast<Eigen::Index>(d.system.known.size()), 3);
    for (size_t i = 0; i < d.system.known.size(); ++i)
        d.known_values.row(i) = V.row(d.patch.vertices[d.system.known[i]]);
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
    std::vector<double> weight_sum(nrot, 0.0);
    if (!cotangent_rings(rest, options.weights, nrot, next, weight_sum))
        matrix_rings(rest, options.weights, nrot, next, weight_sum);

    // The twin of half-edge a → b is b → a. Every neighbour of an unknown (ROI) vertex is a
    // rotation vertex, so only the ROI's half-edges need one (the rest get -1, never read).
    next.twins.assign(next.neighbors.size(), -1);
    for (int a = 0; a < patch.roi_size(); ++a) {
        for (int h = next.offsets[a]; h < next.offsets[a + 1]; ++h) {
            const int b = next.neighbors[h];
            for (int g = next.offsets[b]; g < next.offsets[b + 1]; ++g) {
                if (next.neighbors[g] == a) {  // a ring holds each neighbour once
                    next.twins[h] = g;
                    break;
                }
            }
        }
    }

    const std::vector<int> known = known_rows(rest, patch, handles, weight_sum, who);
    if (static_cast<int>(known.size()) < nrot) {
        SparseMatrix Q = arap_system_matrix(next, weight_sum, nrot);
        // The global step sweeps this factor on every iteration; the system keeps Q.
        min_quad_with_fixed_precompute(std::move(Q), known, next.system, options.backend,
                                       SweepLayout::AutoFrames);
    } else {
        // Nothing is free (every ROI vertex is a handle): no system to factor.
        next.system.n = nrot;
        next.system.known = known;
    }
    fill_known_values(next, V);

    // Sized, not filled: the first solve's local step is a full one (local_valid is false) and
    // writes every rotation, covariance, rotated edge and energy before anything reads them,
    // and build_rhs writes every row of rhs.
    resize_advised(next.rotations, nrot);
    resize_advised(next.covariances, nrot);
    next.rotated_edges.resize(3, next.rest_edges.cols());
    advise_huge_pages(next.rotated_edges.data(), next.rotated_edges.size() * sizeof(double));
    next.vertex_energy.resize(nrot);
    next.moved.assign(patch.size(), 1);
    next.positions.resize(3, patch.size());
    next.rhs.resize(static_cast<Eigen::Index>(next.system.unknown.size()), 3);
    data = std::move(next);
}

bool arap_change_handles(const Mesh& rest, ArapData& data, const std::vector<int>& handles,
                         int max_touched) {
    constexpr const char* who = "arap_change_handles";
    if (data.patch.layer_end.empty())
        throw InvalidInputException(std::string(who) + ": arap_precompute was not run");
    if (rest.num_vertices() != data.rest.rows() || data.system.slot.empty())
        return false;
    const DeformationPatch& patch = data.patch;
    // The same checks as precompute; the patch depends on the ROI only, which must not change.
    if (!deformation_patch_unchanged(rest, patch, handles, 2, who))
        return false;
    const int nrot = rotation_count(patch);
    std::vector<double> weight_sum(nrot, 0.0);
    for (int a = 0; a < nrot; ++a) {
        for (int h = data.offsets[a]; h < data.offsets[a + 1]; ++h)
            weight_sum[a] += data.weights[h];
    }
    const std::vector<int> known = known_rows(rest, patch, handles, weight_sum, who);
    if (static_cast<int>(known.size()) >= nrot)
        return false;  // nothing free: precompute handles it
    if (!min_quad_with_fixed_change_known(data.system, known, max_touched))
        return false;
    // The warm start (guess, rotations, positions) stays: the last shape goes on from here.
    data.handles = handles;
    fill_known_values(data, data.rest);
    data.rhs.resize(static_cast<Eigen::Index>(data.system.unknown.size()), 3);
    return true;
}

ArapResult arap_solve(ArapData& data, const MatrixXd& targets, int iterations, double tolerance,
                      Progress* progress) {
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

    // The guess inside the ROI, the rest pose on the rings, the handles on their targets;
    // `moved` marks what differs (in any bit) from the positions of the last local step.
    auto place = [&](int k, const Eigen::Vector3d& p) {
        data.moved[k] =
            !data.local_valid || std::memcmp(p.data(), data.positions.col(k).data(), sizeof p) != 0;
        data.positions.col(k) = p;
    };
    std::vector<char> is_handle(patch.size(), 0);
    for (int i = 0; i < h; ++i) {
        const int k = patch.local[data.handles[i]];
        is_handle[k] = 1;
        place(k, targets.row(i).transpose());
        data.known_values.row(i) = targets.row(i);
    }
    for (int k = 0; k < patch.size(); ++k) {
        if (is_handle[k])
            continue;
        const MatrixXd& from = k < patch.roi_size() ? data.guess : data.rest;
        place(k, from.row(patch.vertices[k]).transpose());
    }

    bool reuse = data.local_valid;  // the first local step of a drag frame: the moved part
    auto local = [&](int b, int e) { return local_step(data, b, e, reuse); };
    auto rhs = [&](int b, int e) { return build_rhs(data, b, e); };
    const int u = static_cast<int>(data.system.unknown.size());
    if (has_unknowns)  // the known rows' part of the right-hand side: fixed during a solve
        data.known_term.noalias() = data.system.Q_uk * data.known_values;
    ArapResult result;
    result.initial_energy = for_chunks(nrot, parallel, data.chunk_sums, local);
    reuse = false;
    double previous = result.initial_energy;
    for (int it = 0; it < iterations; ++it) {
        // Here the rotations are those of the current positions, so a cancellation leaves the
        // warm-start workspaces consistent (data.guess is not touched).
        if (progress) {
            report_progress(
                progress, "arap", double(it) / iterations,
                "iteration " + std::to_string(it + 1) + " of " + std::to_string(iterations));
        }
        const auto start = Clock::now();
        if (has_unknowns) {
            for_chunks(u, parallel, data.chunk_sums, rhs);
            global_step(data, parallel);
        }
        const auto solved = Clock::now();
        result.energy.push_back(for_chunks(nrot, parallel, data.chunk_sums, local));
        const auto end = Clock::now();
        result.iteration_seconds.push_back(std::chrono::duration<double>(end - start).count());
        result.global_seconds.push_back(std::chrono::duration<double>(solved - start).count());
        result.local_seconds.push_back(std::chrono::duration<double>(end - solved).count());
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
    data.local_valid = true;
    if (progress)  // done: a cancellation now changes nothing
        progress->report("arap", 1.0, std::to_string(result.energy.size()) + " iterations");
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
