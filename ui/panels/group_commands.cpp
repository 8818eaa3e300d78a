#include "ui/panels/group_commands.h"

#include <algorithm>

namespace lapedit::ui {

std::optional<Command> select_command(const Document& doc, std::vector<int> next) {
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (next == doc.selection)
        return std::nullopt;
    return SelectCommand{.vertices = std::move(next)};
}

int selection_conflict(const Document& doc) {
    for (const int v : doc.selection) {
        if (doc.find_anchor(v) >= 0 || doc.group_of(v) >= 0)
            return v;
    }
    return -1;
}

std::optional<Command> group_from_selection_command(const Document& doc, AnchorKind kind) {
    if (doc.selection.empty() || selection_conflict(doc) >= 0)
        return std::nullopt;
    return AddGroupCommand{.vertices = doc.selection, .kind = kind};
}

Command transform_group_command(int group, const Affine34d& m) {
    return TransformGroupCommand{.group = group, .matrix = to_rows(m)};
}

Command transform_group_command(int group, const AffineParts& p, const Vector3d& pivot) {
    TransformGroupCommand c{
        .group = group, .translate = to_point(p.translate), .pivot = to_point(pivot)};
    if (p.degrees != 0 && p.axis.norm() > 1e-12)
        c.rotate = GroupRotation{.axis = to_point(p.axis), .degrees = Real(p.degrees)};
    if (p.scale.x() == p.scale.y() && p.scale.y() == p.scale.z())
        c.scale = Real(p.scale.x());
    else
        c.scale = to_point(p.scale);
    return c;
}

Command remove_group_command(int group) {
    return RemoveGroupCommand{.group = group};
}

std::vector<int> apply_selection_action(const Mesh& mesh, const Document& doc,
                                        SelectionAction action) {
    switch (action) {
        case SelectionAction::All:
            return invert_selection(mesh, {});
        case SelectionAction::None:
            return {};
        case SelectionAction::Invert:
            return invert_selection(mesh, doc.selection);
        case SelectionAction::Grow:
            return grow_selection(mesh, doc.selection);
        case SelectionAction::Shrink:
            return shrink_selection(mesh, doc.selection);
    }
    return doc.selection;
}

}  // namespace lapedit::ui
