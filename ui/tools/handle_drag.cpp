// The Select tool: clicks add and select anchors, a drag on a handle edits live, a CTRL-drag
// places a handle where the cursor is released.
#include <algorithm>

#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui::detail {

namespace {

//! A click on `vertex` (-1: empty space): select it; add a handle (fixed anchor with shift)
//! when it has no anchor yet.
void click_vertex(const EditorView& view, UiState& ui, UiActions& out, int vertex, bool shift) {
    ui.selected_vertex = vertex;
    if (vertex < 0 || view.doc().find_anchor(vertex) >= 0)
        return;
    out.emit(
        AddAnchorCommand{.vertex = vertex, .kind = shift ? AnchorKind::Fixed : AnchorKind::Handle});
}

//! The anchors of `doc`'s selection other than `vertex`, if `vertex` is selected: they move
//! with it (several handles at once, the modeller's "move these together").
void drag_along(const Document& doc, int vertex, DragState& d) {
    if (!std::binary_search(doc.selection.begin(), doc.selection.end(), vertex))
        return;
    for (const int v : doc.selection) {
        const int i = doc.find_anchor(v);
        if (v == vertex || i < 0)
            continue;
        d.others.push_back(v);
        d.others_start.push_back(doc.anchors[i].target);
    }
}

void begin_drag(UiState& ui, int vertex, const Vector3d& start, bool placing, const Pointer& p) {
    DragState& d = ui.tools.drag;
    d = DragState{};
    d.active = true;
    d.placing = placing;
    d.vertex = vertex;
    d.start = start;
    d.target = start;
    d.grab_x = d.last_x = p.cursor.x();
    d.grab_y = d.last_y = p.cursor.y();
    ui.selected_vertex = vertex;
}

}  // namespace

void begin_select_press(const EditorView& view, UiState& ui, const Pointer& p) {
    const Document& doc = view.doc();
    const std::optional<PickHit> hit = pick_at(view, p.cursor);
    if (p.ctrl) {
        // CTRL-drag from a vertex places an anchor; from empty space it orbits as usual.
        if (hit)
            begin_drag(ui, hit->vertex, row3(view.positions(), hit->vertex), true, p);
        else
            begin_camera_drag(ui, CameraDrag::Mode::Orbit, 0, p.cursor);
        return;
    }
    if (!p.shift) {
        // The marker the person aims at first (markers sit at the targets and are drawn on top:
        // a handle's, then a fixed anchor's, which drags too), then an anchor on the picked
        // vertex. A press without motion stays a click (it selects the anchor).
        int anchor = handle_near_cursor(doc, ui.camera, p.cursor, p.grab_radius);
        if (anchor < 0)
            anchor = handle_near_cursor(doc, ui.camera, p.cursor, p.grab_radius, AnchorKind::Fixed);
        if (anchor < 0 && hit && doc.find_anchor(hit->vertex) >= 0)
            anchor = hit->vertex;
        if (anchor >= 0) {
            begin_drag(ui, anchor, doc.anchors[doc.find_anchor(anchor)].target, false, p);
            drag_along(doc, anchor, ui.tools.drag);
            return;
        }
    }
    PendingClick& c = ui.tools.click;
    c.active = true;
    c.shift = p.shift;
    c.vertex = hit ? hit->vertex : -1;
    c.x = p.cursor.x();
    c.y = p.cursor.y();
}

void continue_handle_drag(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p) {
    DragState& d = ui.tools.drag;
    const Eigen::Vector2d grab(d.grab_x, d.grab_y);
    if (p.valid && !d.moved && (p.cursor - grab).norm() > p.slop)
        d.moved = true;
    const bool motion = p.valid && (p.cursor.x() != d.last_x || p.cursor.y() != d.last_y);
    if (d.moved && motion)
        d.target = point_on_view_plane(ui.camera, d.start, p.cursor.x(), p.cursor.y());
    if (p.valid) {
        d.last_x = p.cursor.x();
        d.last_y = p.cursor.y();
    }

    if (p.down[0]) {
        // Live edit: a preview for every frame the cursor moved (CTRL placement only draws).
        if (d.moved && motion && !d.placing) {
            out.preview = PreviewMove{d.vertex, d.target, d.others, {}};
            for (const Vector3d& s : d.others_start)
                out.preview->other_targets.push_back(s + (d.target - d.start));
        }
        return;
    }

    // Released.
    const Document& doc = view.doc();
    const bool anchored = doc.find_anchor(d.vertex) >= 0;
    if (d.moved) {
        if (d.placing && !anchored) {
            out.emit(AddAnchorCommand{
                .vertex = d.vertex, .kind = AnchorKind::Handle, .position = to_point(d.target)});
        } else if (anchored && d.others.empty()) {
            out.emit(MoveAnchorCommand{.vertex = d.vertex, .position = to_point(d.target)});
        } else if (anchored) {
            // Several anchors: one step, one solve, every one moved by the same offset.
            MoveAnchorsCommand c{.vertices = {d.vertex}, .positions = {to_point(d.target)}};
            for (size_t k = 0; k < d.others.size(); ++k) {
                c.vertices.push_back(d.others[k]);
                c.positions.push_back(to_point(d.others_start[k] + (d.target - d.start)));
            }
            out.emit(std::move(c));
        }
    } else if (d.placing) {
        // A CTRL-click without motion is a plain click.
        click_vertex(view, ui, out, d.vertex, false);
    }
    ui.selected_vertex = d.vertex;
    d = DragState{};
}

void continue_click(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p) {
    PendingClick& c = ui.tools.click;
    const Eigen::Vector2d press(c.x, c.y);
    if (p.valid && (p.cursor - press).norm() > p.slop) {
        // Not a click: an orbit from the press, so no motion is lost.
        c = PendingClick{};
        begin_camera_drag(ui, CameraDrag::Mode::Orbit, 0, press);
        continue_camera_drag(ui, p);
        return;
    }
    if (p.down[0])
        return;
    const PendingClick done = c;
    c = PendingClick{};
    click_vertex(view, ui, out, done.vertex, done.shift);
}

}  // namespace lapedit::ui::detail
