#pragma once

//! \file The commands as types: one struct per command type (docs/session-format.md lists them;
//! one struct, SettingsCommand, for the settings commands, whose arguments are the rows of
//! deform_options()), `Command` the variant of them. Panels, tools, `lap`'s translation, the
//! Editor and the jobs exchange these; JSON is the session's form of a command only: the table
//! in command_table.h (one row per command: its name and its fields) reads one with
//! command_from_json (command_read.cpp) and writes one with command_to_json
//! (command_write.cpp); command_checks.cpp holds the checks. An optional argument is a
//! std::optional, so a command read without it writes back without it, and a number keeps the
//! form it was written in (2 stays 2, 2.0 stays 2.0): a session re-saves to its own bytes.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/edit/deform_options.h"
#include "engine/edit/document.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit {

//! A number as a session wrote it. Holds its value; remembers whether JSON wrote it as an
//! integer, which a double alone cannot tell (2 and 2.0 are the same double).
struct Real {
    enum class Form : std::uint8_t { Float, Signed, Unsigned };
    double value = 0;
    Form form = Form::Float;
    std::uint64_t bits = 0;  //!< the integer as written (Signed: its two's complement)

    Real() = default;
    Real(double v) : value(v) {}               // NOLINT: implicit, a number is a Real
    operator double() const { return value; }  // NOLINT: implicit, a Real is a number
};

//! [x, y, z] with each component as written.
using Point = std::array<Real, 3>;
Vector3d to_vector(const Point& p);
Point to_point(const Vector3d& v);
//! Three rows [a0, a1, a2, c] of a transform_group's matrix.
std::vector<std::array<Real, 4>> to_rows(const Affine34d& m);

//! An enum value and the spelling it was read with (an old spelling such as "seed" for the
//! square cut writes back as it came; null: the canonical name).
template <class E>
struct Named {
    E value{};
    const char* name = nullptr;

    Named() = default;
    Named(E v) : value(v) {}  // NOLINT: implicit, the canonical spelling
    Named(E v, const char* spelling) : value(v), name(spelling) {}
    bool operator==(const Named& o) const { return value == o.value; }
};

//! Every command may carry this: the reason its background work failed when it was recorded
//! (docs/session-format.md, "Failed commands"). It is the last member of every command struct.
using FailedReason = std::optional<std::string>;

// One struct per command type, in the order of docs/session-format.md; the table in
// command_table.h gives each field's JSON name, command_checks.cpp their checks. Defaults of
// optional arguments are applied by apply_command (they may depend on the document).

struct AddAnchorCommand {
    int vertex = 0;
    Named<AnchorKind> kind{};
    std::optional<Point> position{};  //!< absent: where the vertex is
    FailedReason failed{};
};
struct MoveAnchorCommand {
    int vertex = 0;
    Point position{};
    FailedReason failed{};
};
struct RemoveAnchorCommand {
    int vertex = 0;
    FailedReason failed{};
};
struct ClearAnchorsCommand {
    FailedReason failed{};
};
//! A settings command's argument as written: a flag, a whole number, a number (its form kept)
//! or a choice's name (its spelling kept).
using SettingValue = std::variant<bool, int, Real, std::string>;

//! One argument of a settings command: the option (its row of deform_options() gives the
//! argument's name, kind and range) and its value.
struct SettingArgument {
    DeformOptionId option{};
    SettingValue value{};
};

//! The settings commands (set_weights, set_anchor_weight, set_method, set_constraints, named by
//! the `command` of the rows of deform_options()): one struct for all of them, read, written
//! and applied through the rows that name the command, so that an option's row alone makes it
//! an argument of its command.
struct SettingsCommand {
    const char* type = nullptr;                //!< a row's `command` ("set_method")
    std::vector<SettingArgument> arguments{};  //!< the given ones, in the table's order
    FailedReason failed{};
};
struct UpdateCommand {
    FailedReason failed{};
};
struct ResetCommand {
    FailedReason failed{};
};
struct RoiSetCommand {
    std::vector<int> vertices{};
    FailedReason failed{};
};
struct RoiPaintCommand {
    std::vector<int> vertices{};
    std::optional<bool> erase{};  //!< absent: false (add)
    FailedReason failed{};
};
struct ClearRoiCommand {
    FailedReason failed{};
};
struct PaintFunctionCommand {
    std::vector<int> vertices{};
    Real value{};
    FailedReason failed{};
};
struct ClearFunctionCommand {
    FailedReason failed{};
};
struct MembraneCommand {
    static constexpr int kDefaultSeed = 1;
    std::optional<int> count{};   //!< absent: kDefaultMembraneSamples
    std::optional<int> seed{};    //!< absent: kDefaultSeed
    std::optional<int> center{};  //!< a geodesic disk's centre vertex (with `radius`)
    std::optional<Real> radius{};
    FailedReason failed{};
};
struct ParameterizeCommand {
    Named<ParameterizationMethod> method{};
    std::optional<int> vertex{};             //!< absent: 0
    std::optional<std::vector<int>> edge{};  //!< [v1, v2], square cut only
    std::optional<Named<BoundaryShape>> boundary{};
    FailedReason failed{};
};
struct ShowFieldCommand {
    Named<FieldKind> field{};
    std::optional<int> index{};  //!< absent: unchanged (and so for every optional below)
    std::optional<Named<Colormap>> colormap{};
    std::optional<Named<RangeMode>> range{};
    std::optional<Real> percentile{}, min{}, max{};
    std::optional<bool> interpolate{};
    FailedReason failed{};
};
struct SetViewCommand {
    std::optional<Named<bool>> mode{};  //!< true: "uv", false: "3d"
    std::optional<bool> checker{}, wireframe{};
    std::optional<Named<bool>> shading{};  //!< true: "flat", false: "smooth"
    FailedReason failed{};
};
struct CameraCommand {
    std::optional<Point> target{};
    std::optional<Real> distance{}, yaw{}, pitch{}, roll{}, fov{};
    FailedReason failed{};
};
struct ScreenshotCommand {
    std::string name{};
    std::optional<int> width{}, height{};
    std::optional<std::string> beside{};
    FailedReason failed{};
};
//! An affine map's three rows [a0, a1, a2, c] (add_group's and transform_group's "matrix").
using AffineRows = std::vector<std::array<Real, 4>>;
struct AddGroupCommand {
    std::vector<int> vertices{};
    Named<AnchorKind> kind{};
    std::optional<std::string> name{};  //!< absent: "handle N" / "fixed N"
    //! The group's map at the start; absent: the map that best fits the vertices' current
    //! positions (identity on the rest pose). The Editor records the one it used.
    std::optional<AffineRows> matrix{};
    FailedReason failed{};
};
//! transform_group's "rotate" object.
struct GroupRotation {
    Point axis{};
    Real degrees{};
};
struct TransformGroupCommand {
    //! Three rows [a0, a1, a2, c]; out of line, so that every command's struct stays small.
    using Matrix = AffineRows;
    int group = 0;
    std::optional<Matrix> matrix{};  //!< either this or the parts below
    std::optional<Point> translate{};
    std::optional<GroupRotation> rotate{};
    std::optional<std::variant<Real, Point>> scale{};  //!< uniform, or per axis
    std::optional<Point> pivot{};                      //!< absent: the group's rest centroid
    FailedReason failed{};
};
struct RemoveGroupCommand {
    int group = 0;
    FailedReason failed{};
};
struct SetGroupCommand {
    int group = 0;
    std::optional<std::string> name{};
    std::optional<Named<AnchorKind>> kind{};
    std::optional<Point> colour{};
    std::optional<bool> shown{};
    FailedReason failed{};
};
struct SetAnchorCommand {
    int vertex = 0;
    Named<AnchorKind> kind{};
    FailedReason failed{};
};
struct MoveAnchorsCommand {
    std::vector<int> vertices{};
    std::vector<Point> positions{};  //!< one per vertex
    FailedReason failed{};
};
struct SelectCommand {
    std::vector<int> vertices{};
    FailedReason failed{};
};
struct ApplyShapeAsRestCommand {
    FailedReason failed{};
};

//! Every command, in the order of command_types().
using Command =
    std::variant<AddAnchorCommand, MoveAnchorCommand, RemoveAnchorCommand, ClearAnchorsCommand,
                 SettingsCommand, UpdateCommand, ResetCommand, RoiSetCommand, RoiPaintCommand,
                 ClearRoiCommand, PaintFunctionCommand, ClearFunctionCommand, MembraneCommand,
                 ParameterizeCommand, ShowFieldCommand, SetViewCommand, CameraCommand,
                 ScreenshotCommand, AddGroupCommand, TransformGroupCommand, RemoveGroupCommand,
                 SetGroupCommand, SetAnchorCommand, MoveAnchorsCommand, SelectCommand,
                 ApplyShapeAsRestCommand>;

//! A command in its session form (a JSON object with a "type"): what a session file, the
//! recovery file and replay's report hold, read with command_from_json, written with
//! command_to_json.
using CommandJson = nlohmann::json;

//! Every command type's JSON name, in the order docs/session-format.md documents them (the
//! variant's order, with SettingsCommand's place taken by settings_command_types()).
const std::vector<std::string>& command_types();

//! The JSON name of `command`'s type ("add_anchor").
const std::string& command_type(const Command& command);

//! The reason `command`'s work failed when recorded, if it did.
const FailedReason& failed_reason(const Command& command);
FailedReason& failed_reason(Command& command);

//! The command a session's JSON object describes. Checks everything the mesh and the document
//! do not decide: the type, every argument's presence, type and range, unknown arguments.
//! \throw InvalidInputException naming the command type and the argument at fault
//! ("apply_command: unknown command type \"x\"", "move_anchor: missing argument \"position\"").
Command command_from_json(const nlohmann::json& json);

//! The checks of command_from_json that a struct built in code can fail (a number not finite or
//! out of range, arguments that exclude each other, a settings command without its required
//! argument): a front end's command is refused as its JSON would be. apply_command runs it.
//! \throw InvalidInputException as command_from_json, naming the command type and argument.
void check_command(const Command& command);

//! `command` as a session's JSON object: what command_from_json read, to the same bytes.
nlohmann::json command_to_json(const Command& command);

//! The settings command of option `id` (its row's `command`) with `next`'s values of every
//! argument of that command: applying it makes the document's settings equal `next` in those
//! options. What the panel widgets emit.
SettingsCommand option_command(const DeformSettings& next, DeformOptionId id);
//! The settings command of option `id` with that one argument, set to `value` (a command with
//! another required argument then lacks it: apply_command refuses it).
SettingsCommand setting_command(DeformOptionId id, const OptionValue& value);

//! A setting's value as the option table moves it (a Real as its double), and back (unset:
//! none).
OptionValue option_value(const SettingValue& value);
std::optional<SettingValue> setting_value(const OptionValue& value);

//! What a camera command (or a session's "camera" object) sets of `camera`: orientation alone
//! keeps the automatic framing; a target or distance fixes the view.
void apply_camera(const CameraCommand& command, CameraState& camera);
//! The camera command that sets all of `camera` (what the window records before a screenshot).
CameraCommand camera_command(const CameraState& camera);

//! Bytes `command` takes in memory (its struct and the capacity of its vectors and strings),
//! for the undo budget.
size_t command_bytes(const Command& command);

}  // namespace lapedit
