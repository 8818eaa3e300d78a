#pragma once

//! \file The commands as types: one struct per command type (docs/session-format.md lists them),
//! `TypedCommand` the variant of them. JSON is the session's form of a command only: the table
//! in command_types.cpp (one entry per command: its name, its fields, their checks) reads one
//! with command_from_json and writes one with command_to_json. An optional argument is a
//! std::optional, so a command read without it writes back without it, and a number keeps the
//! form it was written in (2 stays 2, 2.0 stays 2.0): a session re-saves to its own bytes.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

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
// command_types.cpp gives each field's JSON name and checks. Defaults of optional arguments are
// applied by apply_command (they may depend on the document).

struct AddAnchorCommand {
    int vertex = 0;
    Named<AnchorKind> kind;
    std::optional<Point> position;  //!< absent: where the vertex is
    FailedReason failed;
};
struct MoveAnchorCommand {
    int vertex = 0;
    Point position;
    FailedReason failed;
};
struct RemoveAnchorCommand {
    int vertex = 0;
    FailedReason failed;
};
struct ClearAnchorsCommand {
    FailedReason failed;
};
//! The four settings commands mirror their JSON; their ranges are check_setting's.
struct SetWeightsCommand {
    Named<Weights> weights;
    FailedReason failed;
};
struct SetAnchorWeightCommand {
    Real weight;
    FailedReason failed;
};
struct SetMethodCommand {
    Named<DeformationMethod> method;
    std::optional<int> iterations;  //!< absent: unchanged
    std::optional<Real> tolerance;  //!< absent: unchanged
    FailedReason failed;
};
struct SetConstraintsCommand {
    std::optional<bool> hard, handle_as_boundary, live;  //!< absent: unchanged
    FailedReason failed;
};
struct UpdateCommand {
    FailedReason failed;
};
struct ResetCommand {
    FailedReason failed;
};
struct RoiSetCommand {
    std::vector<int> vertices;
    FailedReason failed;
};
struct RoiPaintCommand {
    std::vector<int> vertices;
    std::optional<bool> erase;  //!< absent: false (add)
    FailedReason failed;
};
struct ClearRoiCommand {
    FailedReason failed;
};
struct PaintFunctionCommand {
    std::vector<int> vertices;
    Real value;
    FailedReason failed;
};
struct ClearFunctionCommand {
    FailedReason failed;
};
struct MembraneCommand {
    static constexpr int kDefaultSeed = 1;
    std::optional<int> count;   //!< absent: kDefaultMembraneSamples
    std::optional<int> seed;    //!< absent: kDefaultSeed
    std::optional<int> center;  //!< a geodesic disk's centre vertex (with `radius`)
    std::optional<Real> radius;
    FailedReason failed;
};
struct ParameterizeCommand {
    Named<ParameterizationMethod> method;
    std::optional<int> vertex;             //!< absent: 0
    std::optional<std::vector<int>> edge;  //!< [v1, v2], square cut only
    std::optional<Named<BoundaryShape>> boundary;
    FailedReason failed;
};
struct ShowFieldCommand {
    Named<FieldKind> field;
    std::optional<int> index;  //!< absent: unchanged (and so for every optional below)
    std::optional<Named<Colormap>> colormap;
    std::optional<Named<RangeMode>> range;
    std::optional<Real> percentile, min, max;
    std::optional<bool> interpolate;
    FailedReason failed;
};
struct SetViewCommand {
    std::optional<Named<bool>> mode;  //!< true: "uv", false: "3d"
    std::optional<bool> checker, wireframe;
    std::optional<Named<bool>> shading;  //!< true: "flat", false: "smooth"
    FailedReason failed;
};
struct CameraCommand {
    std::optional<Point> target;
    std::optional<Real> distance, yaw, pitch, roll, fov;
    FailedReason failed;
};
struct ScreenshotCommand {
    std::string name;
    std::optional<int> width, height;
    std::optional<std::string> beside;
    FailedReason failed;
};
//! An affine map's three rows [a0, a1, a2, c] (add_group's and transform_group's "matrix").
using AffineRows = std::vector<std::array<Real, 4>>;
struct AddGroupCommand {
    std::vector<int> vertices;
    Named<AnchorKind> kind;
    std::optional<std::string> name;  //!< absent: "handle N" / "fixed N"
    //! The group's map at the start; absent: the map that best fits the vertices' current
    //! positions (identity on the rest pose). The Editor records the one it used.
    std::optional<AffineRows> matrix;
    FailedReason failed;
};
//! transform_group's "rotate" object.
struct GroupRotation {
    Point axis;
    Real degrees;
};
struct TransformGroupCommand {
    //! Three rows [a0, a1, a2, c]; out of line, so that every command's struct stays small.
    using Matrix = AffineRows;
    int group = 0;
    std::optional<Matrix> matrix;  //!< either this or the parts below
    std::optional<Point> translate;
    std::optional<GroupRotation> rotate;
    std::optional<std::variant<Real, Point>> scale;  //!< uniform, or per axis
    std::optional<Point> pivot;                      //!< absent: the group's rest centroid
    FailedReason failed;
};
struct RemoveGroupCommand {
    int group = 0;
    FailedReason failed;
};
struct SetGroupCommand {
    int group = 0;
    std::optional<std::string> name;
    std::optional<Named<AnchorKind>> kind;
    std::optional<Point> colour;
    std::optional<bool> shown;
    FailedReason failed;
};
struct SetAnchorCommand {
    int vertex = 0;
    Named<AnchorKind> kind;
    FailedReason failed;
};
struct MoveAnchorsCommand {
    std::vector<int> vertices;
    std::vector<Point> positions;  //!< one per vertex
    FailedReason failed;
};
struct SelectCommand {
    std::vector<int> vertices;
    FailedReason failed;
};
struct ApplyShapeAsRestCommand {
    FailedReason failed;
};

//! Every command, in the order of command_types().
using TypedCommand =
    std::variant<AddAnchorCommand, MoveAnchorCommand, RemoveAnchorCommand, ClearAnchorsCommand,
                 SetWeightsCommand, SetAnchorWeightCommand, SetMethodCommand, SetConstraintsCommand,
                 UpdateCommand, ResetCommand, RoiSetCommand, RoiPaintCommand, ClearRoiCommand,
                 PaintFunctionCommand, ClearFunctionCommand, MembraneCommand, ParameterizeCommand,
                 ShowFieldCommand, SetViewCommand, CameraCommand, ScreenshotCommand,
                 AddGroupCommand, TransformGroupCommand, RemoveGroupCommand, SetGroupCommand,
                 SetAnchorCommand, MoveAnchorsCommand, SelectCommand, ApplyShapeAsRestCommand>;

//! Every command type's JSON name, in the order docs/session-format.md documents them (the
//! variant's order).
const std::vector<std::string>& command_types();

//! The JSON name of `command`'s type ("add_anchor").
const std::string& command_type(const TypedCommand& command);

//! The reason `command`'s work failed when recorded, if it did.
const FailedReason& failed_reason(const TypedCommand& command);
FailedReason& failed_reason(TypedCommand& command);

//! The command a session's JSON object describes. Checks everything the mesh and the document
//! do not decide: the type, every argument's presence, type and range, unknown arguments.
//! \throw InvalidInputException naming the command type and the argument at fault
//! ("apply_command: unknown command type \"x\"", "move_anchor: missing argument \"position\"").
TypedCommand command_from_json(const nlohmann::json& json);

//! `command` as a session's JSON object: what command_from_json read, to the same bytes.
nlohmann::json command_to_json(const TypedCommand& command);

//! What a camera command (or a session's "camera" object) sets of `camera`: orientation alone
//! keeps the automatic framing; a target or distance fixes the view.
void apply_camera(const CameraCommand& command, CameraState& camera);

//! Bytes `command` takes in memory (its struct and the capacity of its vectors and strings),
//! for the undo budget.
size_t command_bytes(const TypedCommand& command);

}  // namespace lapedit
