#include "engine/render/picking.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

namespace {

constexpr int kMaxLeafSize = 4;
constexpr int kBins = 16;
// Cost of visiting a node relative to one ray/triangle test (the usual SAH constant).
constexpr double kTraversalCost = 1.0;

struct Box {
    std::array<double, 3> lo{std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
    std::array<double, 3> hi{-std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};

    void grow(const double* p) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    }
    void grow(const Box& b) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], b.lo[k]);
            hi[k] = std::max(hi[k], b.hi[k]);
        }
    }
    bool valid() const { return lo[0] <= hi[0]; }
    double half_area() const {
        if (!valid())
            return 0.0;
        const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
        return dx * dy + dy * dz + dz * dx;
    }
};

void check_positions(const MatrixXd& V, const char* who) {
    if (V.cols() != 3)
        throw InvalidInputException(std::string{who} + ": positions must be #V by 3, got " +
                                    std::to_string(V.rows()) + " by " + std::to_string(V.cols()));
    if (!V.allFinite())
        throw InvalidInputException(std::string{who} + ": positions have a non-finite entry");
}

}  // namespace

Picker::Picker(const Mesh& mesh) : Picker(mesh.positions(), mesh.faces()) {
    if (mesh.has_polygons()) {
        const PolygonFaces& p = mesh.polygons();
        polygon_offsets_ = p.offsets;
        polygon_corners_ = p.corners;
        triangle_polygon_ = p.triangle_polygon;
    }
}

Picker::Picker(const MatrixXd& V, const MatrixXi& F) {
    check_positions(V, "Picker");
    if (F.cols() != 3 && F.rows() > 0)
        throw InvalidInputException("Picker: faces must be #F by 3, got " +
                                    std::to_string(F.rows()) + " by " + std::to_string(F.cols()));
    for (int f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            if (F(f, k) < 0 || F(f, k) >= V.rows())
                throw InvalidInputException("Picker: face " + std::to_string(f) +
                                            " refers to vertex " + std::to_string(F(f, k)) +
                                            ", valid ids are [0, " + std::to_string(V.rows()) +
                                            ")");

    positions_.resize(3 * V.rows());
    for (Eigen::Index i = 0; i < V.rows(); ++i)
        for (int k = 0; k < 3; ++k)
            positions_[3 * i + k] = V(i, k);
    faces_.resize(3 * F.rows());
    face_ids_.resize(F.rows());
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        face_ids_[f] = static_cast<int>(f);
        for (int k = 0; k < 3; ++k)
            faces_[3 * f + k] = F(f, k);
    }
    build();
}

void Picker::build() {
    nodes_.clear();
    const int n = num_faces();
    if (n == 0)
        return;

    std::vector<Box> tri_box(n);
    std::vector<std::array<double, 3>> centroid(n);
    for (int f = 0; f < n; ++f) {
        for (int c = 0; c < 3; ++c)
            tri_box[f].grow(&positions_[3 * faces_[3 * f + c]]);
        for (int k = 0; k < 3; ++k)
            centroid[f][k] = 0.5 * (tri_box[f].lo[k] + tri_box[f].hi[k]);
    }

    std::vector<int> order(n);
    for (int f = 0; f < n; ++f)
        order[f] = f;

    struct Task {
        int node, begin, end;
    };
    nodes_.reserve(2 * (n / kMaxLeafSize + 1));
    nodes_.push_back({});
    std::vector<Task> stack{{0, 0, n}};
    while (!stack.empty()) {
        const Task task = stack.back();
        stack.pop_back();
        const int count = task.end - task.begin;

        Box bounds, cbounds;
        for (int i = task.begin; i < task.end; ++i) {
            bounds.grow(tri_box[order[i]]);
            cbounds.grow(centroid[order[i]].data());
        }

        auto make_leaf = [&] {
            Node& node = nodes_[task.node];
            node.first = task.begin;
            node.count = count;
        };
        if (count <= kMaxLeafSize) {
            make_leaf();
            continue;
        }

        // Binned SAH over all three axes.
        int best_axis = -1, best_split = 0;
        double best_cost = std::numeric_limits<double>::infinity();
        for (int axis = 0; axis < 3; ++axis) {
            const double extent = cbounds.hi[axis] - cbounds.lo[axis];
            if (!(extent > 0.0))
                continue;
            const double scale = kBins / extent;
            std::array<Box, kBins> bin_box;
            std::array<int, kBins> bin_count{};
            for (int i = task.begin; i < task.end; ++i) {
                const int f = order[i];
                const int b = std::min(
                    kBins - 1, static_cast<int>((centroid[f][axis] - cbounds.lo[axis]) * scale));
                bin_box[b].grow(tri_box[f]);
                ++bin_count[b];
            }
            std::array<double, kBins> right_area{};
            std::array<int, kBins> right_count{};
            Box acc;
            int acc_count = 0;
            for (int b = kBins - 1; b > 0; --b) {
                acc.grow(bin_box[b]);
                acc_count += bin_count[b];
                right_area[b] = acc.half_area();
                right_count[b] = acc_count;
            }
            acc = Box{};
            acc_count = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                acc.grow(bin_box[b]);
                acc_count += bin_count[b];
                if (acc_count == 0 || right_count[b + 1] == 0)
                    continue;
                const double cost =
                    acc.half_area() * acc_count + right_area[b + 1] * right_count[b + 1];
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = axis;
                    best_split = b + 1;
                }
            }
        }

        int mid;
        if (best_axis < 0) {
            // All centroids coincide: split the list in half so the tree stays bounded.
            mid = task.begin + count / 2;
        } else {
            const double area = bounds.half_area();
            const double leaf_cost = count;
            const double split_cost = kTraversalCost + (area > 0.0 ? best_cost / area : count);
            if (split_cost >= leaf_cost && count <= 4 * kMaxLeafSize) {
                make_leaf();
                continue;
            }
            const double lo = cbounds.lo[best_axis];
            const double scale = kBins / (cbounds.hi[best_axis] - lo);
            mid = static_cast<int>(
                std::partition(order.begin() + task.begin, order.begin() + task.end,
                               [&](int f) {
                                   const int b = std::min(
                                       kBins - 1,
                                       static_cast<int>((centroid[f][best_axis] - lo) * scale));
                                   return b < best_split;
                               }) -
                order.begin());
        }

        const int left = static_cast<int>(nodes_.size());
        nodes_.push_back({});
        nodes_.push_back({});
        nodes_[task.node].first = left;
        nodes_[task.node].count = 0;
        stack.push_back({left + 1, mid, task.end});
        stack.push_back({left, task.begin, mid});
    }

    // Store the triangles in leaf order, so a leaf reads contiguous memory.
    std::vector<int> faces(3 * n), ids(n);
    for (int i = 0; i < n; ++i) {
        ids[i] = face_ids_[order[i]];
        for (int c = 0; c < 3; ++c)
            faces[3 * i + c] = faces_[3 * order[i] + c];
    }
    faces_ = std::move(faces);
    face_ids_ = std::move(ids);
    refit_boxes();
}

void Picker::refit(const MatrixXd& V) {
    check_positions(V, "Picker::refit");
    if (V.rows() != num_vertices())
        throw InvalidInputException("Picker::refit: got " + std::to_string(V.rows()) +
                                    " positions for a mesh of " + std::to_string(num_vertices()) +
                                    " vertices");
    for (Eigen::Index i = 0; i < V.rows(); ++i)
        for (int k = 0; k < 3; ++k)
            positions_[3 * i + k] = V(i, k);
    refit_boxes();
}

void Picker::refit_boxes() {
    for (int i = static_cast<int>(nodes_.size()) - 1; i >= 0; --i) {
        Node& node = nodes_[i];
        Box box;
        if (node.count > 0) {
            for (int s = node.first; s < node.first + node.count; ++s)
                for (int c = 0; c < 3; ++c)
                    box.grow(&positions_[3 * faces_[3 * s + c]]);
        } else {
            for (int child = node.first; child < node.first + 2; ++child) {
                Box b;
                std::copy(nodes_[child].lo, nodes_[child].lo + 3, b.lo.begin());
                std::copy(nodes_[child].hi, nodes_[child].hi + 3, b.hi.begin());
                box.grow(b);
            }
        }
        std::copy(box.lo.begin(), box.lo.end(), node.lo);
        std::copy(box.hi.begin(), box.hi.end(), node.hi);
    }
}

std::optional<PickHit> Picker::pick(const Ray& ray, double t_max) const {
    if (nodes_.empty() || !ray.origin.allFinite() || !ray.direction.allFinite() ||
        ray.direction.squaredNorm() == 0.0)
        return std::nullopt;

    const double o[3] = {ray.origin.x(), ray.origin.y(), ray.origin.z()};
    const double d[3] = {ray.direction.x(), ray.direction.y(), ray.direction.z()};
    double inv[3];
    for (int k = 0; k < 3; ++k)
        inv[k] = 1.0 / d[k];  // +-inf for an axis-parallel ray: the slab test handles it

    // Entry distance of the ray into a node's box, or +inf if it misses within [0, best].
    auto enter = [&](const Node& node, double best) {
        double t0 = 0.0, t1 = best;
        for (int k = 0; k < 3; ++k) {
            double a = (node.lo[k] - o[k]) * inv[k];
            double b = (node.hi[k] - o[k]) * inv[k];
            if (a > b)
                std::swap(a, b);
            // NaN (0·inf on a slab boundary) must not shrink the interval: max/min ignore it
            // in this argument order.
            t0 = a > t0 ? a : t0;
            t1 = b < t1 ? b : t1;
        }
        return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
    };

    double best = t_max;
    int best_slot = -1;
    double best_u = 0.0, best_v = 0.0;

    // A SAH tree can be deeper than log(#F) on skewed meshes, so the stack may grow.
    std::vector<int> stack;
    stack.reserve(64);
    if (enter(nodes_[0], best) == std::numeric_limits<double>::infinity())
        return std::nullopt;
    stack.push_back(0);
    while (!stack.empty()) {
        const Node& node = nodes_[stack.back()];
        stack.pop_back();
        if (node.count > 0) {
            for (int s = node.first; s < node.first + node.count; ++s) {
                const double* p0 = &positions_[3 * faces_[3 * s]];
                const double* p1 = &positions_[3 * faces_[3 * s + 1]];
                const double* p2 = &positions_[3 * faces_[3 * s + 2]];
                // Moller-Trumbore.
                const double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
                const double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
                const double pv[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                                      d[0] * e2[1] - d[1] * e2[0]};
                const double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
                if (det == 0.0 || !std::isfinite(det))
                    continue;
                const double inv_det = 1.0 / det;
                const double tv[3] = {o[0] - p0[0], o[1] - p0[1], o[2] - p0[2]};
                const double u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) * inv_det;
                if (u < 0.0 || u > 1.0)
                    continue;
                const double qv[3] = {tv[1] * e1[2] - tv[2] * e1[1], tv[2] * e1[0] - tv[0] * e1[2],
                                      tv[0] * e1[1] - tv[1] * e1[0]};
                const double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) * inv_det;
                if (v < 0.0 || u + v > 1.0)
                    continue;
                const double t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) * inv_det;
                if (t < 0.0 || t > best)
                    continue;
                best = t;
                best_slot = s;
                best_u = u;
                best_v = v;
            }
            continue;
        }
        const int a = node.first, b = node.first + 1;
        const double ta = enter(nodes_[a], best);
        const double tb = enter(nodes_[b], best);
        constexpr double kMiss = std::numeric_limits<double>::infinity();
        // Push the farther child first so the nearer one is visited first.
        if (ta <= tb) {
            if (tb != kMiss)
                stack.push_back(b);
            if (ta != kMiss)
                stack.push_back(a);
        } else {
            if (ta != kMiss)
                stack.push_back(a);
            if (tb != kMiss)
                stack.push_back(b);
        }
    }
    if (best_slot < 0)
        return std::nullopt;

    PickHit hit;
    hit.face = face_ids_[best_slot];
    hit.barycentric = Vector3d(1.0 - best_u - best_v, best_u, best_v);
    hit.t = best;
    hit.point = ray.at(best);
    double nearest = std::numeric_limits<double>::infinity();
    const auto take_if_nearer = [&](int vid) {
        const Eigen::Map<const Vector3d> p(&positions_[3 * vid]);
        const double dist = (p - hit.point).squaredNorm();
        if (dist < nearest) {
            nearest = dist;
            hit.vertex = vid;
        }
    };
    if (!triangle_polygon_.empty()) {
        // A polygon's fan triangle may lie nearer to a corner it does not have.
        const int polygon = triangle_polygon_[hit.face];
        for (int c = polygon_offsets_[polygon]; c < polygon_offsets_[polygon + 1]; ++c)
            take_if_nearer(polygon_corners_[c]);
    } else {
        for (int c = 0; c < 3; ++c)
            take_if_nearer(faces_[3 * best_slot + c]);
    }
    return hit;
}

}  // namespace lapedit
