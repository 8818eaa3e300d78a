#pragma once

//! \file The commands of the Groups panel, the selection keys and the gizmo, built by pure
//! functions (no ImGui) so what a button or key sends is tested without a window.

#include <optional>
#include <vector>

#include "engine/edit/commands.h"
#include "engine/edit/groups.h"
#include "engine/edit/selection.h"

namespace lapedit::ui {

//! `select` of `next` (sorted), or nothing when it is the document's selection already (no
//! empty undo steps).
std::optional<Command> select_command(const Document& doc, std::vector<int> next);

//! `add_group` of the selection with `kind`, or nothing when the selection is empty or holds a
//! vertex that is anchored or in a group already (the panel says which).
std::optional<Command> group_from_selection_command(const Document& doc, AnchorKind kind);
//! The first selected vertex that cannot join a new group (anchored or grouped), or -1.
int selection_conflict(const Document& doc);

//! `transform_group` with `matrix` (the gizmo's result, the live preview's final value).
Command transform_group_command(int group, const Affine34d& matrix);
//! `transform_group` in the convenience form (the panel's fields).
Command transform_group_command(int group, const AffineParts& parts, const Vector3d& pivot);

Command remove_group_command(int group);

//! The selection actions of the panel and the keys, over the document's selection.
enum class SelectionAction { All, None, Invert, Grow, Shrink };
std::vector<int> apply_selection_action(const Mesh& mesh, const Document& doc,
                                        SelectionAction action);

}  // namespace lapedit::ui
