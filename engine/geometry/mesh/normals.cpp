#include "engine/geometry/mesh/normals.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"

namespace lapedit {
namespace {

Vector3d twice_area_normal(const Mesh& mesh, int f) {
    const MatrixXi& F = mesh.faces();
    const MatrixXd& V = mesh.positions();
    const Vector3d a = row3(V, F(f, 0)), b = row3(V, F(f, 1)), c = row3(V, F(f, 2));
    return (b - a).cross(c - a);
}

void normalize_rows(MatrixXd& N) {
    for (int i = 0; i < N.rows(); ++i) {
        const double length = N.row(i).norm();
        if (length > 0.0)
            N.row(i) /= length;
    }
}

// Two threads only from this many vertices: below, a frame takes well under a millisecond, and
// starting a thread (more on a loaded machine) would eat the gain.
constexpr int kNormalParallelMinVertices = 8192;
// Work items (vertices or faces) a thread takes at a time.
constexpr int kNormalChunk = 4096;

struct Phase {
    int count = 0;
    std::function<void(int begin, int end)> run;
};

// Runs the phases in order. With `parallel` two threads take each phase's chunks of [0, count)
// from one counter, and a phase starts only once every chunk of the one before is done; a
// thread that gets no core (a shared machine) holds up at most the chunk it took, and one that
// starts late finds the earlier phases done. Every item's work is the same whoever runs it,
// so the split cannot change a bit.
void run_phases(const std::vector<Phase>& phases, bool parallel) {
    if (!parallel) {
        for (const Phase& p : phases)
            p.run(0, p.count);
        return;
    }
    struct Counters {
        std::atomic<int> next{0}, done{0};
    };
    const std::unique_ptr<Counters[]> counters(new Counters[phases.size()]);
    auto work = [&] {
        for (size_t k = 0; k < phases.size(); ++k) {
            const Phase& p = phases[k];
            Counters& c = counters[k];
            const int chunks = (p.count + kNormalChunk - 1) / kNormalChunk;
            for (int i = c.next.fetch_add(1); i < chunks; i = c.next.fetch_add(1)) {
                p.run(i * kNormalChunk, std::min(p.count, (i + 1) * kNormalChunk));
                c.done.fetch_add(1, std::memory_order_release);
            }
            while (c.done.load(std::memory_order_acquire) < chunks)
                std::this_thread::yield();
        }
    };
    std::thread worker(work);
    work();
    worker.join();
}

// Interleaves the 21 low bits of x with two zero bits each (bit i goes to bit 3i).
std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

// Vertex ids in the order of a Morton curve through the bounding box of V (ties by id).
std::vector<int> morton_order(const MatrixXd& V) {
    const int n = static_cast<int>(V.rows());
    std::vector<int> order(n);
    for (int v = 0; v < n; ++v)
        order[v] = v;
    if (n == 0)
        return order;
    const Eigen::RowVector3d lo = V.colwise().minCoeff();
    const double extent = (V.colwise().maxCoeff() - lo).maxCoeff();
    const double scale = extent > 0.0 ? 2097151.0 / extent : 0.0;
    std::vector<std::uint64_t> key(n);
    for (int v = 0; v < n; ++v) {
        std::uint64_t k = 0;
        for (int a = 0; a < 3; ++a) {
            const double t = std::clamp((V(v, a) - lo[a]) * scale, 0.0, 2097151.0);
            k |= spread_bits(static_cast<std::uint64_t>(t)) << a;
        }
        key[v] = k;
    }
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
    return order;
}

}  // namespace

// Unit normals need no units: a mesh with a frame (frame.h) is measured in it, where the cross
// products neither overflow nor underflow.
MatrixXd face_normals(const Mesh& mesh) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return face_normals(frame.local(mesh));
    MatrixXd N(mesh.num_faces(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
        N.row(f) = twice_area_normal(mesh, f).transpose();
    normalize_rows(N);
    return N;
}

MatrixXd vertex_normals(const Mesh& mesh) {
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return vertex_normals(frame.local(mesh));
    const MatrixXi& F = mesh.faces();
    MatrixXd N = MatrixXd::Zero(mesh.num_vertices(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        // Unnormalized: the cross product already weights by area.
        const Vector3d n = twice_area_normal(mesh, f);
        for (int k = 0; k < 3; ++k)
            N.row(F(f, k)) += n.transpose();
    }
    normalize_rows(N);
    return N;
}

MatrixXd vertex_normals(const Mesh& mesh, const MatrixXd& positions) {
    const int n = mesh.num_vertices();
    if (positions.rows() != n || positions.cols() != 3) {
        throw InvalidInputException("vertex_normals: expected " + std::to_string(n) +
                                    " by 3 positions, got " + std::to_string(positions.rows()) +
                                    " by " + std::to_string(positions.cols()));
    }
    if (const GeometryFrame frame = frame_of(positions); !frame.identity())
        return vertex_normals(mesh, frame.to_local(positions));
    // Accumulated interleaved (one cache line per vertex, not three column strides), in the
    // same face order as above, so every sum is the same.
    const MatrixXi& F = mesh.faces();
    std::vector<double> sum(static_cast<size_t>(n) * 3, 0.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vector3d a = row3(positions, F(f, 0)), b = row3(positions, F(f, 1)),
                       c = row3(positions, F(f, 2));
        const Vector3d normal = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) {
            double* s = &sum[static_cast<size_t>(F(f, k)) * 3];
            s[0] += normal[0];
            s[1] += normal[1];
            s[2] += normal[2];
        }
    }
    MatrixXd N(n, 3);
    for (int i = 0; i < n; ++i) {
        const Eigen::RowVector3d v(sum[3 * i], sum[3 * i + 1], sum[3 * i + 2]);
        const double length = v.norm();
        N.row(i) = length > 0.0 ? Eigen::RowVector3d(v / length) : v;
    }
    return N;
}

void vertex_normals_precompute(const Mesh& mesh, VertexNormalsData& data) {
    const int n = mesh.num_vertices(), nf = mesh.num_faces();
    const MatrixXi& F = mesh.faces();
    VertexNormalsData d;
    d.num_vertices = n;
    d.local.resize(n);
    const std::vector<int> order = morton_order(mesh.positions());
    for (int i = 0; i < n; ++i)
        d.local[order[i]] = i;
    // Faces by their smallest local corner (a counting sort, stable in face index).
    std::vector<int> first(nf), start(static_cast<size_t>(n) + 1, 0);
    for (int f = 0; f < nf; ++f) {
        first[f] = std::min({d.local[F(f, 0)], d.local[F(f, 1)], d.local[F(f, 2)]});
        ++start[first[f] + 1];
    }
    for (int v = 0; v < n; ++v)
        start[v + 1] += start[v];
    std::vector<int> local_face(nf);
    d.faces.resize(nf);
    for (int f = 0; f < nf; ++f) {
        const int g = start[first[f]]++;
        local_face[f] = g;
        d.faces[g] = {d.local[F(f, 0)], d.local[F(f, 1)], d.local[F(f, 2)]};
    }
    // Each local vertex's faces, filled in increasing original face index.
    d.offsets.assign(static_cast<size_t>(n) + 1, 0);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            ++d.offsets[d.local[F(f, k)] + 1];
    for (int v = 0; v < n; ++v)
        d.offsets[v + 1] += d.offsets[v];
    d.incident.resize(d.offsets[n]);
    std::vector<int> fill(d.offsets.begin(), d.offsets.end() - 1);
    for (int f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k)
            d.incident[fill[d.local[F(f, k)]]++] = local_face[f];
    data = std::move(d);
}

MatrixXd vertex_normals(VertexNormalsData& data, const MatrixXd& positions, int threads) {
    const int n = data.num_vertices;
    if (positions.rows() != n || positions.cols() != 3) {
        throw InvalidInputException("vertex_normals: expected " + std::to_string(n) +
                                    " by 3 positions, got " + std::to_string(positions.rows()) +
                                    " by " + std::to_string(positions.cols()));
    }
    if (threads != 1 && threads != 2) {
        throw InvalidInputException("vertex_normals: threads must be 1 or 2, got " +
                                    std::to_string(threads));
    }
    const int nf = static_cast<int>(data.faces.size());
    data.scratch.resize(static_cast<size_t>(n) * 3);
    data.face_scratch.resize(static_cast<size_t>(nf) * 3);
    double* local = data.scratch.data();
    double* face = data.face_scratch.data();
    MatrixXd N(n, 3);
    const std::vector<Phase> phases = {
        // The positions, interleaved in local order.
        {n,
         [&](int begin, int end) {
             for (int i = begin; i < end; ++i) {
                 double* p = local + 3 * static_cast<size_t>(data.local[i]);
                 p[0] = positions(i, 0);
                 p[1] = positions(i, 1);
                 p[2] = positions(i, 2);
             }
         }},
        // Each face's (v1 − v0) × (v2 − v0), as the serial pass computes it.
        {nf,
         [&](int begin, int end) {
             for (int f = begin; f < end; ++f) {
                 const std::array<int, 3>& c = data.faces[f];
                 const Vector3d a = Eigen::Map<const Vector3d>(local + 3 * size_t(c[0]));
                 const Vector3d b = Eigen::Map<const Vector3d>(local + 3 * size_t(c[1]));
                 const Vector3d d = Eigen::Map<const Vector3d>(local + 3 * size_t(c[2]));
                 Eigen::Map<Vector3d>(face + 3 * size_t(f)) = (b - a).cross(d - a);
             }
         }},
        // Per local vertex the sum of its faces' normals in increasing face index, from
        // zero, normalized as the serial pass does; written over the positions (read by the
        // phase before only).
        {n,
         [&](int begin, int end) {
             for (int v = begin; v < end; ++v) {
                 double s0 = 0.0, s1 = 0.0, s2 = 0.0;
                 for (int i = data.offsets[v]; i < data.offsets[v + 1]; ++i) {
                     const double* q = face + 3 * static_cast<size_t>(data.incident[i]);
                     s0 += q[0];
                     s1 += q[1];
                     s2 += q[2];
                 }
                 const Eigen::RowVector3d sum(s0, s1, s2);
                 const double length = sum.norm();
                 const Eigen::RowVector3d u = length > 0.0 ? Eigen::RowVector3d(sum / length) : sum;
                 double* out = local + 3 * static_cast<size_t>(v);
                 out[0] = u[0];
                 out[1] = u[1];
                 out[2] = u[2];
             }
         }},
        // Back to the vertex order.
        {n,
         [&](int begin, int end) {
             for (int i = begin; i < end; ++i) {
                 const double* u = local + 3 * static_cast<size_t>(data.local[i]);
                 N(i, 0) = u[0];
                 N(i, 1) = u[1];
                 N(i, 2) = u[2];
             }
         }},
    };
    run_phases(phases, threads == 2 && n >= kNormalParallelMinVertices &&
                           std::thread::hardware_concurrency() >= 2);
    // Products beyond the double range (a mesh of size beyond ~1e75 or below ~1e-75) leave
    // normals that are not unit (NaN, zero, unnormalized): measured again in the positions'
    // frame, where the unit normals are the same. Otherwise only an isolated vertex or a fan of
    // zero area has no unit normal.
    bool suspect = false;
    for (int i = 0; i < n && !suspect; ++i)
        suspect = !(std::abs(N.row(i).squaredNorm() - 1.0) < 1e-6);
    if (suspect) {
        if (const GeometryFrame frame = frame_of(positions); !frame.identity())
            return vertex_normals(data, frame.to_local(positions), threads);
    }
    return N;
}

}  // namespace lapedit
