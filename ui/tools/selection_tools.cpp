// The Region tool: vertex selection by click (shift adds, ctrl removes), box, lasso or brush
// (the brush is brush.cpp's stroke, emitting a `select`). Hidden vertices are left out unless
// ToolState::through; visibility is the brushes' per-vertex pick through the vertex's own pixel.
#include <algorithm>
#include <functional>

#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

//! Whether q is inside the polygon (even-odd rule; the polygon closes itself).
bool inside_polygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
    bool in = false;
    const size_t n = poly.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Eigen::Vector2d& a = poly[i];
        const Eigen::Vector2d& b = poly[j];
        if ((a.y() > q.y()) != (b.y() > q.y()) &&
            q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
            in = !in;
        }
    }
    return in;
}

//! The displayed vertices whose projection passes `test`, visible unless `through`.
std::vector<int> collect(const EditorView& view, const Camera& camera, bool through,
                         const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                         const std::function<bool(const Eigen::Vector2d&)>& test) {
    std::vector<double> xy;
    detail::project_all(camera, view.positions(), xy);
    std::vector<int> ids;
    const int n = static_cast<int>(view.positions().rows());
    for (int v = 0; v < n; ++v) {
        const Eigen::Vector2d q(xy[2 * v], xy[2 * v + 1]);
        // NaN (clipped) fails these compares and is skipped.
        if (!(q.x() >= lo.x() && q.x() <= hi.x() && q.y() >= lo.y() && q.y() <= hi.y()))
            continue;
        if (!test(q))
            continue;
        if (through || detail::visible_through(view, camera, v, q))
            ids.push_back(v);
    }
    return ids;
}

SelectOp op_of(const detail::Pointer& p) {
    return p.ctrl ? SelectOp::Remove : p.shift ? SelectOp::Add : SelectOp::Set;
}

}  // namespace

std::vector<int> box_select_vertices(const EditorView& view, const Camera& camera,
                                     const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                     bool through) {
    return collect(view, camera, through, a.cwiseMin(b), a.cwiseMax(b),
                   [](const Eigen::Vector2d&) { return true; });
}

std::vector<int> lasso_select_vertices(const EditorView& view, const Camera& camera,
                                       const std::vector<Eigen::Vector2d>& polygon, bool through) {
    if (polygon.size() < 3)
        return {};
    Eigen::Vector2d lo = polygon[0], hi = polygon[0];
    for (const Eigen::Vector2d& q : polygon) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
    }
    return collect(view, camera, through, lo, hi,
                   [&](const Eigen::Vector2d& q) { return inside_polygon(polygon, q); });
}

namespace detail {

void emit_selection(const EditorView& view, UiActions& out, const std::vector<int>& ids,
                    SelectOp op) {
    std::vector<int> next = combine_selection(view.doc().selection, ids, op);
    if (next != view.doc().selection)
        out.emit(SelectCommand{.vertices = std::move(next)});
}

void begin_region_press(const EditorView& view, UiState& ui, int button, const Pointer& p) {
    ToolState& t = ui.tools;
    if (t.select_shape == SelectShape::Brush) {
        begin_stroke(view, ui, button, p.ctrl || button == 1, p);
        return;
    }
    SelectionDrag& d = t.select_drag;
    d = SelectionDrag{};
    d.active = true;
    d.op = op_of(p);
    d.button = button;
    d.path = {p.cursor};
}

void continue_region_drag(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p) {
    ToolState& t = ui.tools;
    SelectionDrag& d = t.select_drag;
    if (p.valid) {
        if (!d.dragging && (p.cursor - d.path.front()).norm() > p.slop)
            d.dragging = true;
        if (d.dragging && (p.cursor - d.path.back()).norm() >= 1.0) {
            if (t.select_shape == SelectShape::Box && d.path.size() > 1)
                d.path.back() = p.cursor;
            else
                d.path.push_back(p.cursor);
        }
    }
    if (p.down[d.button])
        return;
    const SelectionDrag done = std::move(d);
    d = SelectionDrag{};
    if (!done.dragging) {
        // A click: the vertex under the cursor; on empty space a plain click selects nothing.
        const std::optional<PickHit> hit = pick_at(view, done.path.front());
        std::vector<int> ids;
        if (hit)
            ids.push_back(hit->vertex);
        if (hit)
            ui.selected_vertex = hit->vertex;
        emit_selection(view, out, ids, done.op);
        return;
    }
    const std::vector<int> ids =
        t.select_shape == SelectShape::Lasso
            ? lasso_select_vertices(view, ui.camera, done.path, t.through)
            : box_select_vertices(view, ui.camera, done.path.front(), done.path.back(), t.through);
    emit_selection(view, out, ids, done.op);
}

}  // namespace detail

}  // namespace lapedit::ui
