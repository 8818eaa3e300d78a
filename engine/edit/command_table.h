#pragma once

//! \file The commands' table, internal to engine/edit's command_*.cpp files: each command
//! struct's JSON name and its fields in reading order. The files give the fields their
//! meanings by visiting them with for_each_field: command_read.cpp reads them from JSON,
//! command_checks.cpp checks a struct's values, command_write.cpp writes them to JSON and
//! command_types.cpp counts their bytes. A visitor is called `f(key, member)`, with the enum's
//! names for a Named member and the count of vertices for a list of one entry per vertex.

#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "engine/edit/command_types.h"
#include "engine/edit/deform_options.h"
#include "engine/geometry/core/enum_names.h"

namespace lapedit::command_table {

//! One field of a command struct: its JSON key, its member, and what a visitor needs besides
//! (`Extra`): nothing, the function giving a Named member's names (anchor_kind_names), or the
//! member holding the vertices that a list has one entry per.
template <class C, class M, class Extra = std::nullptr_t>
struct Field {
    const char* key;
    M C::*member;
    Extra extra;
};
template <class C, class M>
constexpr Field<C, M> field(const char* key, M C::*member) {
    return {key, member, nullptr};
}
template <class C, class M, class Extra>
constexpr Field<C, M, Extra> field(const char* key, M C::*member, Extra extra) {
    return {key, member, extra};
}

//! A command's row: its JSON name (null for SettingsCommand, whose names and arguments are the
//! rows of deform_options()) and its fields.
template <class... Fields>
struct Row {
    const char* name;
    std::tuple<Fields...> fields;
};
template <class... Fields>
constexpr Row<Fields...> row(const char* name, Fields... fields) {
    return {name, {fields...}};
}

//! set_view's "mode" and "shading": a flag under a name for each value.
inline const NameTable<bool>& view_mode_names() {
    static const NameTable<bool> t = {{false, "3d"}, {true, "uv"}};
    return t;
}
inline const NameTable<bool>& shading_names() {
    static const NameTable<bool> t = {{false, "smooth"}, {true, "flat"}};
    return t;
}

// ---- the table: one row per command struct, the fields in the order they are read --------
// A std::optional member is an optional argument. A field's key is its member's name.

template <class C>
inline constexpr auto kRow = nullptr;  // a command struct without a row does not compile

// clang-format off
template <> inline constexpr auto kRow<AddAnchorCommand> = row("add_anchor",
    field("vertex", &AddAnchorCommand::vertex),
    field("kind", &AddAnchorCommand::kind, &anchor_kind_names),
    field("position", &AddAnchorCommand::position));
template <> inline constexpr auto kRow<MoveAnchorCommand> = row("move_anchor",
    field("vertex", &MoveAnchorCommand::vertex), field("position", &MoveAnchorCommand::position));
template <> inline constexpr auto kRow<RemoveAnchorCommand> = row("remove_anchor",
    field("vertex", &RemoveAnchorCommand::vertex));
template <> inline constexpr auto kRow<ClearAnchorsCommand> = row("clear_anchors");
template <> inline constexpr auto kRow<SettingsCommand> = row(nullptr);
template <> inline constexpr auto kRow<UpdateCommand> = row("update");
template <> inline constexpr auto kRow<ResetCommand> = row("reset");
template <> inline constexpr auto kRow<RoiSetCommand> = row("roi_set",
    field("vertices", &RoiSetCommand::vertices));
template <> inline constexpr auto kRow<RoiPaintCommand> = row("roi_paint",
    field("vertices", &RoiPaintCommand::vertices), field("erase", &RoiPaintCommand::erase));
template <> inline constexpr auto kRow<ClearRoiCommand> = row("clear_roi");
template <> inline constexpr auto kRow<PaintFunctionCommand> = row("paint_function",
    field("vertices", &PaintFunctionCommand::vertices),
    field("value", &PaintFunctionCommand::value));
template <> inline constexpr auto kRow<ClearFunctionCommand> = row("clear_function");
template <> inline constexpr auto kRow<MembraneCommand> = row("membrane",
    field("count", &MembraneCommand::count), field("seed", &MembraneCommand::seed),
    field("center", &MembraneCommand::center), field("radius", &MembraneCommand::radius));
template <> inline constexpr auto kRow<ParameterizeCommand> = row("parameterize",
    field("method", &ParameterizeCommand::method, &parameterization_method_names),
    field("vertex", &ParameterizeCommand::vertex), field("edge", &ParameterizeCommand::edge),
    field("boundary", &ParameterizeCommand::boundary, &boundary_shape_names));
template <> inline constexpr auto kRow<ShowFieldCommand> = row("show_field",
    field("field", &ShowFieldCommand::field, &field_kind_names),
    field("index", &ShowFieldCommand::index),
    field("colormap", &ShowFieldCommand::colormap, &colormap_names),
    field("range", &ShowFieldCommand::range, &range_mode_names),
    field("percentile", &ShowFieldCommand::percentile), field("min", &ShowFieldCommand::min),
    field("max", &ShowFieldCommand::max), field("interpolate", &ShowFieldCommand::interpolate));
template <> inline constexpr auto kRow<SetViewCommand> = row("set_view",
    field("mode", &SetViewCommand::mode, &view_mode_names),
    field("checker", &SetViewCommand::checker), field("wireframe", &SetViewCommand::wireframe),
    field("shading", &SetViewCommand::shading, &shading_names));
template <> inline constexpr auto kRow<CameraCommand> = row("camera",
    field("target", &CameraCommand::target), field("distance", &CameraCommand::distance),
    field("yaw", &CameraCommand::yaw), field("pitch", &CameraCommand::pitch),
    field("roll", &CameraCommand::roll), field("fov", &CameraCommand::fov));
template <> inline constexpr auto kRow<ScreenshotCommand> = row("screenshot",
    field("name", &ScreenshotCommand::name), field("beside", &ScreenshotCommand::beside),
    field("width", &ScreenshotCommand::width), field("height", &ScreenshotCommand::height));
template <> inline constexpr auto kRow<AddGroupCommand> = row("add_group",
    field("vertices", &AddGroupCommand::vertices),
    field("kind", &AddGroupCommand::kind, &anchor_kind_names),
    field("name", &AddGroupCommand::name), field("matrix", &AddGroupCommand::matrix));
template <> inline constexpr auto kRow<TransformGroupCommand> = row("transform_group",
    field("group", &TransformGroupCommand::group), field("matrix", &TransformGroupCommand::matrix),
    field("translate", &TransformGroupCommand::translate),
    field("rotate", &TransformGroupCommand::rotate), field("scale", &TransformGroupCommand::scale),
    field("pivot", &TransformGroupCommand::pivot));
template <> inline constexpr auto kRow<RemoveGroupCommand> = row("remove_group",
    field("group", &RemoveGroupCommand::group));
template <> inline constexpr auto kRow<SetGroupCommand> = row("set_group",
    field("group", &SetGroupCommand::group), field("name", &SetGroupCommand::name),
    field("colour", &SetGroupCommand::colour), field("shown", &SetGroupCommand::shown),
    field("kind", &SetGroupCommand::kind, &anchor_kind_names));
template <> inline constexpr auto kRow<SetAnchorCommand> = row("set_anchor",
    field("vertex", &SetAnchorCommand::vertex),
    field("kind", &SetAnchorCommand::kind, &anchor_kind_names));
template <> inline constexpr auto kRow<MoveAnchorsCommand> = row("move_anchors",
    field("vertices", &MoveAnchorsCommand::vertices),
    field("positions", &MoveAnchorsCommand::positions, &MoveAnchorsCommand::vertices));
template <> inline constexpr auto kRow<SelectCommand> = row("select",
    field("vertices", &SelectCommand::vertices));
template <> inline constexpr auto kRow<ApplyShapeAsRestCommand> = row("apply_shape_as_rest");
// clang-format on

//! The JSON names, in the variant's order (SettingsCommand's null).
template <size_t... I>
constexpr auto type_names(std::index_sequence<I...>) {
    return std::array<const char*, sizeof...(I)>{
        kRow<std::variant_alternative_t<I, Command>>.name...};
}
inline constexpr auto kTypeNames =
    type_names(std::make_index_sequence<std::variant_size_v<Command>>());

//! SettingsCommand's index in the variant.
template <size_t I = 0>
constexpr size_t settings_index() {
    if constexpr (std::is_same_v<std::variant_alternative_t<I, Command>, SettingsCommand>)
        return I;
    else
        return settings_index<I + 1>();
}
inline constexpr size_t kSettingsIndex = settings_index();

//! Calls `f` on `c`'s field `d` (with its extra, if any).
template <class F, class C, class Of, class M, class Extra>
void visit_field(F& f, C& c, const Field<Of, M, Extra>& d) {
    if constexpr (std::is_same_v<Extra, std::nullptr_t>)
        f(d.key, c.*d.member);
    else if constexpr (std::is_member_object_pointer_v<Extra>)
        f(d.key, c.*d.member, (c.*d.extra).size());
    else
        f(d.key, c.*d.member, d.extra());
}

//! Calls `f` on every field of `c` (const or not), in the table's order; a settings command's
//! fields are its given arguments, each under its row's argument name.
template <class F, class C>
void for_each_field(F& f, C& c) {
    using Plain = std::remove_const_t<C>;
    if constexpr (std::is_same_v<Plain, SettingsCommand>) {
        for (auto& a : c.arguments)
            f(deform_option(a.option).argument, a.value);
    } else {
        std::apply([&](const auto&... d) { (visit_field(f, c, d), ...); }, kRow<Plain>.fields);
    }
}

}  // namespace lapedit::command_table
