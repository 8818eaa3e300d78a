#pragma once

//! \file Input checks shared by every solver, each in one place (with check_vertex_ids in
//! mesh.h): no id given twice, and every connected component holding a fixed vertex.
//! Implemented in mesh.cpp.

#include <optional>
#include <span>
#include <string>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! Checks that no id appears twice (the one duplicate-id check of the anchor, handle and known
//! lists). \throw InvalidInputException "<who>: vertex <id> is <what> twice".
void check_distinct_ids(std::span<const int> ids, const char* who, const char* what);

//! Checks that `targets` is #count by 3 and finite (the one target-shape check of the editing
//! solvers). \throw InvalidInputException "<who>: expected <count> by 3 <what> targets, got ..."
//! or "<who>: the <what> targets must be finite ...".
void check_targets(const MatrixXd& targets, size_t count, const char* who, const char* what);

//! The "every component has a fixed vertex" check of every solver: the lowest connected
//! component that holds none of `fixed` (components without a face count only if
//! `isolated_too`), or nullopt. Callers throw their own message around describe_component.
std::optional<int> component_without(const Mesh& mesh, std::span<const int> fixed,
                                     bool isolated_too = false);

//! "connected component c (n vertices, e.g. vertex v)", for the callers' messages.
std::string describe_component(const Mesh& mesh, int component);

}  // namespace lapedit
