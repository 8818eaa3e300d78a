// The typed commands (engine/edit/command_types.h): every command reads from and writes to its
// session JSON through one table, to the same bytes, and every refusal names the command type
// and the argument.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/edit/command_types.h"
#include "engine/edit/commands.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

//! Every command type with every argument it takes, and with none of its optional ones; numbers
//! written both as integers and as decimals, old spellings, a recorded failure.
const std::vector<json>& examples() {
    static const std::vector<json> list = {
        {{"type", "add_anchor"}, {"vertex", 3}, {"kind", "handle"}},
        {{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}, {"position", {1, 2.0, -0.5}}},
        {{"type", "move_anchor"}, {"vertex", 0}, {"position", {0.1, 0, 3}}},
        {{"type", "remove_anchor"}, {"vertex", 7}},
        {{"type", "clear_anchors"}},
        {{"type", "set_weights"}, {"weights", "uniform"}},
        {{"type", "set_anchor_weight"}, {"weight", 1000}},
        {{"type", "set_anchor_weight"}, {"weight", 2.5}},
        {{"type", "set_method"}, {"method", "arap"}},
        {{"type", "set_method"}, {"method", "arap"}, {"iterations", 5}, {"tolerance", 0.001}},
        {{"type", "set_constraints"}},
        {{"type", "set_constraints"},
         {"hard", true},
         {"handle_as_boundary", false},
         {"live", false}},
        {{"type", "update"}},
        {{"type", "reset"}},
        {{"type", "roi_set"}, {"vertices", {5, 1, 9}}},
        {{"type", "roi_paint"}, {"vertices", {2}}},
        {{"type", "roi_paint"}, {"vertices", {2, 3}}, {"erase", true}},
        {{"type", "clear_roi"}},
        {{"type", "paint_function"}, {"vertices", {1, 2}}, {"value", 0.5}},
        {{"type", "paint_function"}, {"vertices", json::array()}, {"value", 1}},
        {{"type", "clear_function"}},
        {{"type", "membrane"}},
        {{"type", "membrane"}, {"count", 10}, {"seed", 3}},
        {{"type", "membrane"}, {"center", 4}, {"radius", 1}},
        {{"type", "membrane"}, {"center", 4}, {"radius", 0.25}},
        {{"type", "parameterize"}, {"method", "seed"}, {"vertex", 0}},
        {{"type", "parameterize"}, {"method", "square_cut"}, {"edge", {0, 1}}},
        {{"type", "parameterize"}, {"method", "harmonic"}, {"boundary", "circle"}},
        {{"type", "parameterize"}, {"method", "lscm"}},
        {{"type", "show_field"}, {"field", "none"}},
        {{"type", "show_field"},
         {"field", "eigenvector"},
         {"index", 3},
         {"colormap", "coolwarm"},
         {"range", "manual"},
         {"percentile", 2},
         {"min", -1},
         {"max", 1.5},
         {"interpolate", false}},
        {{"type", "set_view"}},
        {{"type", "set_view"},
         {"mode", "uv"},
         {"checker", true},
         {"wireframe", false},
         {"shading", "flat"}},
        {{"type", "camera"}, {"yaw", 0}, {"pitch", 0}},
        {{"type", "camera"},
         {"target", {0, 0, 2.0}},
         {"distance", 6},
         {"yaw", 30.5},
         {"pitch", -15},
         {"roll", 1e-3},
         {"fov", 45}},
        {{"type", "screenshot"}, {"name", "a.png"}},
        {{"type", "screenshot"},
         {"name", "b.png"},
         {"width", 320},
         {"height", 240},
         {"beside", "a.png"}},
        {{"type", "add_group"}, {"vertices", {5, 6, 7}}, {"kind", "handle"}},
        {{"type", "add_group"}, {"vertices", {8}}, {"kind", "fixed"}, {"name", "foot"}},
        {{"type", "transform_group"},
         {"group", 0},
         {"matrix", {{1, 0, 0, 0.5}, {0, 1.0, 0, 0}, {0, 0, 1, 0}}}},
        {{"type", "transform_group"},
         {"group", 1},
         {"translate", {0, 0.2, 0}},
         {"rotate", {{"axis", {0, 0, 1}}, {"degrees", 45}}},
         {"scale", 2},
         {"pivot", {4, 0, -0.5}}},
        {{"type", "transform_group"}, {"group", 1}, {"scale", {1, 2.0, 0.5}}},
        {{"type", "remove_group"}, {"group", 2}},
        {{"type", "set_group"}, {"group", 0}},
        {{"type", "set_group"},
         {"group", 0},
         {"name", "hand"},
         {"kind", "fixed"},
         {"colour", {1, 0.5, 0}},
         {"shown", false}},
        {{"type", "set_anchor"}, {"vertex", 6}, {"kind", "fixed"}},
        {{"type", "move_anchors"}, {"vertices", {1, 2}}, {"positions", {{0, 0, 0}, {0.5, 1, 2.0}}}},
        {{"type", "select"}, {"vertices", json::array()}},
        {{"type", "select"}, {"vertices", {4, 2}}},
        {{"type", "apply_shape_as_rest"}},
        {{"type", "roi_set"}, {"vertices", {1}}, {"failed", "bilaplacian_precompute: no handle"}},
        {{"type", "membrane"}, {"failed", "cancelled"}},
    };
    return list;
}

void expect_round_trip(const json& j, const std::string& where) {
    const Command c = command_from_json(j);
    EXPECT_EQ(command_type(c), j["type"].get<std::string>()) << where;
    EXPECT_EQ(command_to_json(c).dump(), j.dump()) << where;
    // And again from what it wrote: the struct is all there is.
    EXPECT_EQ(command_to_json(command_from_json(command_to_json(c))).dump(), j.dump()) << where;
}

std::string typed_commands_error_of(const json& j) {
    try {
        command_from_json(j);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(TypedCommands, every_type_round_trips_to_the_same_bytes) {
    std::set<std::string> seen;
    for (const json& j : examples()) {
        expect_round_trip(j, j.dump());
        seen.insert(j["type"].get<std::string>());
    }
    // Every type of the table has an example (a new command needs one here).
    for (const std::string& type : command_types())
        EXPECT_TRUE(seen.count(type)) << "no example of " << type;
    EXPECT_EQ(seen.size(), command_types().size());
}

TEST(TypedCommands, the_variant_follows_command_types) {
    // One struct per type, but one for all the settings commands (the option table names them).
    ASSERT_EQ(command_types().size(),
              std::variant_size_v<Command> - 1 + settings_command_types().size());
    EXPECT_EQ(settings_command_types(),
              (std::vector<std::string>{"set_weights", "set_anchor_weight", "set_method",
                                        "set_constraints"}));
    EXPECT_EQ(command_type(SettingsCommand{.type = "set_method"}), "set_method");
    EXPECT_EQ(command_type(AddAnchorCommand{}), "add_anchor");
    EXPECT_EQ(command_type(ApplyShapeAsRestCommand{}), "apply_shape_as_rest");
    EXPECT_EQ(command_type(MembraneCommand{}), "membrane");
}

TEST(TypedCommands, every_session_under_tests_round_trips_byte_for_byte) {
    int sessions = 0, commands = 0;
    for (const char* folder : {"tests", "assets/sessions"}) {
        for (const auto& entry :
             std::filesystem::recursive_directory_iterator(test::source_path(folder))) {
            if (entry.path().extension() != ".json")
                continue;
            std::ifstream in(entry.path());
            std::stringstream text;
            text << in.rdbuf();
            const json file = json::parse(text.str(), nullptr, false);
            if (!file.is_object() || !file.contains("commands"))
                continue;
            ++sessions;
            for (size_t i = 0; i < file["commands"].size(); ++i, ++commands) {
                expect_round_trip(file["commands"][i],
                                  entry.path().string() + ": command " + std::to_string(i));
            }
        }
    }
    EXPECT_GE(sessions, 13);
    EXPECT_GE(commands, 100);
}

TEST(TypedCommands, numbers_and_names_keep_their_spelling) {
    const Command c = command_from_json(json::parse(
        R"({"type": "move_anchor", "vertex": 1, "position": [0, 2.0, 18446744073709551615]})"));
    const Point& p = std::get<MoveAnchorCommand>(c).position;
    EXPECT_EQ(p[0].form, Real::Form::Unsigned);  // the parser reads 0 as unsigned
    EXPECT_EQ(p[1].form, Real::Form::Float);
    EXPECT_EQ(p[2].value, 18446744073709551615.0);
    EXPECT_EQ(command_to_json(c).dump(),
              R"({"position":[0,2.0,18446744073709551615],"type":"move_anchor","vertex":1})");
    const Command seed = command_from_json({{"type", "parameterize"}, {"method", "seed"}});
    EXPECT_EQ(std::get<ParameterizeCommand>(seed).method.value, ParameterizationMethod::SquareCut);
    EXPECT_EQ(command_to_json(seed)["method"], "seed");
    // Built in code: the canonical name, numbers as doubles.
    ParameterizeCommand built;
    built.method = ParameterizationMethod::SquareCut;
    built.vertex = 4;
    EXPECT_EQ(command_to_json(built).dump(),
              R"({"method":"square_cut","type":"parameterize","vertex":4})");
    AddAnchorCommand anchor{
        .vertex = 2, .kind = AnchorKind::Fixed, .position = to_point({1, 0, 0})};
    EXPECT_EQ(command_to_json(anchor).dump(),
              R"({"kind":"fixed","position":[1.0,0.0,0.0],"type":"add_anchor","vertex":2})");
}

TEST(TypedCommands, every_kind_of_refusal_names_the_type_and_the_argument) {
    const std::pair<json, std::string> bad[] = {
        {json::array(), "apply_command: a command must be an object with a \"type\""},
        {{{"type", "teleport"}}, "apply_command: unknown command type \"teleport\""},
        {{{"type", "move_anchor"}, {"vertex", 3}}, "move_anchor: missing argument \"position\""},
        {{{"type", "clear_roi"}, {"everything", true}},
         "clear_roi: unknown argument \"everything\""},
        {{{"type", "remove_anchor"}, {"vertex", "3"}},
         "remove_anchor: \"vertex\" must be an integer in [-2147483648, 2147483647], got \"3\""},
        {{{"type", "remove_anchor"}, {"vertex", 4294967296}},
         "remove_anchor: \"vertex\" must be an integer in [-2147483648, 2147483647], got "
         "4294967296"},
        {{{"type", "set_anchor_weight"}, {"weight", "heavy"}},
         "set_anchor_weight: \"weight\" must be a number"},
        {{{"type", "paint_function"}, {"vertices", {1}}, {"value", std::nan("")}},
         "paint_function: \"value\" must be finite"},
        {{{"type", "camera"}, {"yaw", 1e308 * 10}}, "camera: \"yaw\" must be finite"},
        {{{"type", "camera"}, {"yaw", nullptr}}, "camera: \"yaw\" must be a number"},
        {{{"type", "set_constraints"}, {"live", 1}},
         "set_constraints: \"live\" must be true or false"},
        {{{"type", "screenshot"}, {"name", 3}}, "screenshot: \"name\" must be a string"},
        {{{"type", "set_weights"}, {"weights", "cotan"}},
         "set_weights: \"weights\" must be one of uniform, cotangent, got \"cotan\""},
        {{{"type", "move_anchor"}, {"vertex", 3}, {"position", {0, 0}}},
         "move_anchor: \"position\" must be [x, y, z]"},
        {{{"type", "roi_set"}, {"vertices", 3}},
         "roi_set: \"vertices\" must be an array of vertex ids"},
        {{{"type", "roi_set"}, {"vertices", {1.5}}}, "roi_set: \"vertices\" must hold integers"},
        {{{"type", "membrane"}, {"count", 0}}, "membrane: \"count\" must be at least 1"},
        {{{"type", "membrane"}, {"seed", -1}}, "membrane: \"seed\" must not be negative"},
        {{{"type", "membrane"}, {"center", 1}}, "membrane: missing argument \"radius\""},
        {{{"type", "membrane"}, {"radius", 1}}, "membrane: unknown argument \"radius\""},
        {{{"type", "set_method"}, {"method", "arap"}, {"iterations", 0}},
         "set_method: \"iterations\""},
        {{{"type", "set_anchor_weight"}, {"weight", -1}}, "set_anchor_weight: \"anchor_weight\""},
        {{{"type", "show_field"}, {"field", "none"}, {"percentile", 50}},
         "show_field: \"percentile\" must be in [0, 50)"},
        {{{"type", "select"}, {"vertices", {4, 4}}},
         "select: \"vertices\": vertex 4 is listed twice"},
        {{{"type", "transform_group"},
          {"group", 0},
          {"rotate", {{"axis", {0, 0, 1}}, {"degrees", 10}, {"radians", 1}}}},
         "transform_group: \"rotate\": unknown argument \"radians\""},
        {{{"type", "transform_group"}, {"group", 0}, {"scale", "big"}},
         "transform_group: \"scale\" must be a number or [sx, sy, sz]"},
        {{{"type", "move_anchors"}, {"vertices", {1, 2}}, {"positions", {{0, 0, 0}}}},
         "move_anchors: \"positions\" must hold one [x, y, z] per vertex (2)"},
        {{{"type", "update"}, {"failed", 3}},
         "update: \"failed\" must be a string (the reason the command's work failed)"},
    };
    for (const auto& [command, message] : bad) {
        const std::string error = typed_commands_error_of(command);
        EXPECT_EQ(error.substr(0, message.size()), message) << command.dump();
    }
}

TEST(TypedCommands, the_mesh_and_document_checks_are_apply_commands) {
    const Mesh mesh = icosphere(1);
    Document doc;
    // Well-formed, so command_from_json takes it; the mesh has no vertex 999.
    const json far = {{"type", "add_anchor"}, {"vertex", 999}, {"kind", "fixed"}};
    EXPECT_NO_THROW(command_from_json(far));
    try {
        apply_command(mesh, command_from_json(far), doc);
        ADD_FAILURE() << "vertex 999 accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_EQ(std::string(e.what()),
                  "add_anchor: \"vertex\": vertex 999 is out of range (the mesh has " +
                      std::to_string(mesh.num_vertices()) + " vertices)");
    }
    EXPECT_TRUE(doc.anchors.empty());
    apply_command(mesh, AddAnchorCommand{.vertex = 4, .kind = AnchorKind::Handle}, doc);
    ASSERT_EQ(doc.anchors.size(), 1u);
    EXPECT_EQ(doc.anchors[0].target, mesh.positions().row(4).transpose());
}

// A struct built in code (a panel's, `lap`'s) is refused as its JSON would be, with the same
// message, and the document is left as it was.
TEST(TypedCommands, the_typed_door_refuses_what_reading_would) {
    const Mesh mesh = icosphere(1);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    SettingsCommand wrong_argument = setting_command(DeformOptionId::Iterations, 5);
    wrong_argument.type = "set_weights";
    const std::vector<std::pair<Command, std::string>> bad = {
        {MembraneCommand{.count = 0}, "membrane: \"count\" must be at least 1"},
        {MembraneCommand{.radius = Real(1.0)}, "membrane: unknown argument \"radius\""},
        {MoveAnchorCommand{.vertex = 1, .position = to_point(Vector3d(0, nan, 0))},
         "move_anchor: \"position\" must hold three finite numbers"},
        {PaintFunctionCommand{.vertices = {1}, .value = Real(nan)},
         "paint_function: \"value\" must be finite"},
        {ShowFieldCommand{.field = FieldKind::None, .colormap = static_cast<Colormap>(99)},
         "show_field: \"colormap\" must be one of viridis, coolwarm, reds, three_channel"},
        {ShowFieldCommand{.field = FieldKind::None, .percentile = Real(50.0)},
         "show_field: \"percentile\" must be in [0, 50)"},
        {MoveAnchorsCommand{.vertices = {1, 2}, .positions = {to_point(Vector3d::Zero())}},
         "move_anchors: \"positions\" must hold one [x, y, z] per vertex (2)"},
        {setting_command(DeformOptionId::Iterations, 0), "set_method: missing argument \"method\""},
        {setting_command(DeformOptionId::AnchorWeight, -1.0),
         "set_anchor_weight: \"anchor_weight\" must be in (0, 1e+12]"},
        {setting_command(DeformOptionId::Weights, std::string("cotan")),
         "set_weights: \"weights\" must be one of uniform, cotangent, got \"cotan\""},
        {wrong_argument, "set_weights: unknown argument \"iterations\""},
        {setting_command(DeformOptionId::Hard, 1),
         "set_constraints: \"hard\" must be true or false"},
        {ScreenshotCommand{.name = "../x.png"}, "screenshot: \"name\" must be a plain file name"},
    };
    for (const auto& [command, message] : bad) {
        Document doc;
        std::string error = "accepted";
        try {
            apply_command(mesh, command, doc);
        } catch (const InvalidInputException& e) {
            error = e.what();
        }
        EXPECT_EQ(error.substr(0, message.size()), message) << command_to_json(command).dump();
        EXPECT_TRUE(doc.anchors.empty());
    }
    // The same commands as their JSON: refused by reading, with the same words.
    EXPECT_EQ(typed_commands_error_of(command_to_json(MembraneCommand{.count = 0})),
              "membrane: \"count\" must be at least 1");
    EXPECT_EQ(
        typed_commands_error_of(command_to_json(setting_command(DeformOptionId::Iterations, 0))),
        "set_method: missing argument \"method\"");
}

TEST(TypedCommands, the_membrane_count_defaults_to_the_named_constant) {
    const Mesh mesh = icosphere(3);
    const Document doc;
    const MembraneRequest r = membrane_request(doc, MembraneCommand{}, mesh.positions());
    EXPECT_EQ(r.count, kDefaultMembraneSamples);
    EXPECT_EQ(r.random_seed, static_cast<unsigned>(MembraneCommand::kDefaultSeed));
}

TEST(TypedCommands, bytes_count_what_the_command_holds) {
    std::printf("sizeof(Command) = %zu bytes\n", sizeof(Command));
    RoiSetCommand small{.vertices = {1}};
    RoiSetCommand large;
    large.vertices.assign(10000, 1);
    EXPECT_GE(command_bytes(small), sizeof(Command));
    EXPECT_GE(command_bytes(large), sizeof(Command) + 10000 * sizeof(int));
    ScreenshotCommand shot{.name = std::string(300, 'x')};
    EXPECT_GE(command_bytes(shot), sizeof(Command) + 300);
    ClearRoiCommand failed{.failed = std::string(1000, 'e')};
    EXPECT_GE(command_bytes(failed), sizeof(Command) + 1000);
}
