#include "ui/panels/group_commands.h"

#include <algorithm>

namespace lapedit::ui {

using nlohmann::json;

std::optional<Command> select_command(const Document& doc, std::vector<int> next) {
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (next == doc.selection)
        return std::nullopt;
    return Command{{"type", "select"}, {"vertices", next}};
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
    return Command{{"type", "add_group"},
                   {"vertices", doc.selection},
                   {"kind", kind == AnchorKind::Handle ? "handle" : "fixed"}};
}

namespace {

json vec(const Vector3d& v) {
    return json::array({v.x(), v.y(), v.z()});
}

}  // namespace

Command transform_group_command(int group, const Affine34d& m) {
    json rows = json::array();
    for (int r = 0; r < 3; ++r)
        rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    return {{"type", "transform_group"}, {"group", group}, {"matrix", rows}};
}

Command transform_group_command(int group, const AffineParts& p, const Vector3d& pivot) {
    Command c{{"type", "transform_group"},
              {"group", group},
              {"translate", vec(p.translate)},
              {"pivot", vec(pivot)}};
    if (p.degrees != 0 && p.axis.norm() > 1e-12)
        c["rotate"] = {{"axis", vec(p.axis)}, {"degrees", p.degrees}};
    if (p.scale.x() == p.scale.y() && p.scale.y() == p.scale.z())
        c["scale"] = p.scale.x();
    else
        c["scale"] = vec(p.scale);
    return c;
}

Command remove_group_command(int group) {
    return {{"type", "remove_group"}, {"group", group}};
}

Command set_group_command(int group, const char* key, json value) {
    return {{"type", "set_group"}, {"group", group}, {key, std::move(value)}};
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
