#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "engine/edit/commands.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

std::string session_error_of(const Mesh& mesh, const json& command, Document& doc) {
    try {
        apply_command(mesh, command, doc);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

bool session_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

Session example_session(const std::string& mesh_path, const Mesh& mesh) {
    Session s;
    s.mesh = {mesh_path, mesh.num_vertices(), mesh.num_faces(), sha256_file(mesh_path)};
    s.settings.method = DeformationMethod::Arap;
    s.commands = {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", 7}, {"kind", "handle"}},
        {{"type", "move_anchor"}, {"vertex", 7}, {"position", {0.1, 0.2, 1.3}}},
        {{"type", "show_field"}, {"field", "mean_curvature"}, {"colormap", "coolwarm"}},
        {{"type", "screenshot"}, {"name", "final.png"}},
    };
    return s;
}

}  // namespace

TEST(Commands, apply_changes_the_document_and_report_effects) {
    const Mesh mesh = icosphere(1);
    Document doc;
    auto fx = apply_command(mesh, {{"type", "add_anchor"}, {"vertex", 3}, {"kind", "handle"}}, doc);
    ASSERT_EQ(doc.anchors.size(), 1u);
    EXPECT_EQ(doc.anchors[0].target, Vector3d(mesh.positions().row(3).transpose()));
    EXPECT_TRUE(fx.solve);
    fx =
        apply_command(mesh, {{"type", "move_anchor"}, {"vertex", 3}, {"position", {1, 2, 3}}}, doc);
    EXPECT_EQ(doc.anchors[0].target, Vector3d(1, 2, 3));
    fx = apply_command(mesh, {{"type", "set_constraints"}, {"live", false}}, doc);
    fx =
        apply_command(mesh, {{"type", "move_anchor"}, {"vertex", 3}, {"position", {0, 0, 0}}}, doc);
    EXPECT_FALSE(fx.solve) << "SPACE-to-update mode solves only on update";
    EXPECT_TRUE(apply_command(mesh, {{"type", "update"}}, doc).solve);
    apply_command(mesh, {{"type", "roi_paint"}, {"vertices", {5, 1, 5, 9}}}, doc);
    EXPECT_EQ(doc.roi, (std::vector<int>{1, 5, 9}));
    apply_command(mesh, {{"type", "roi_paint"}, {"vertices", {5}}, {"erase", true}}, doc);
    EXPECT_EQ(doc.roi, (std::vector<int>{1, 9}));
    apply_command(mesh, {{"type", "paint_function"}, {"vertices", {2, 4}}, {"value", 0.5}}, doc);
    ASSERT_TRUE(doc.function_values);
    EXPECT_EQ((*doc.function_values)[4], 0.5);
    EXPECT_TRUE(std::isnan((*doc.function_values)[0]));
}

TEST(Commands, bad_commands_are_named_and_change_nothing) {
    const Mesh mesh = icosphere(1);
    Document doc;
    apply_command(mesh, {{"type", "add_anchor"}, {"vertex", 3}, {"kind", "handle"}}, doc);
    const Document before = doc;
    EXPECT_TRUE(session_contains(session_error_of(mesh, {{"type", "teleport"}}, doc),
                                 "unknown command type \"teleport\""));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "move_anchor"}, {"vertex", 999}, {"position", {0, 0, 0}}},
                         doc),
        "vertex 999 is out of range"));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "move_anchor"}, {"vertex", 4}, {"position", {0, 0, 0}}},
                         doc),
        "vertex 4 is not anchored"));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "move_anchor"}, {"vertex", 3}, {"position", {0, 0}}}, doc),
        "must be [x, y, z]"));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "move_anchor"}, {"vertex", 3}, {"positon", {0, 0, 0}}},
                         doc),
        "missing argument \"position\""));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "set_weights"}, {"weights", "cotan"}}, doc),
        "\"weights\" must be one of"));
    EXPECT_TRUE(
        session_contains(session_error_of(mesh, {{"type", "clear_roi"}, {"everything", true}}, doc),
                         "unknown argument \"everything\""));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}}, doc),
        "already anchored"));
    EXPECT_TRUE(session_contains(
        session_error_of(mesh, {{"type", "screenshot"}, {"name", "../x.png"}}, doc),
        "plain file name"));
    ASSERT_EQ(doc.anchors.size(), before.anchors.size());
    EXPECT_EQ(doc.anchors[0].target, before.anchors[0].target);
}

TEST(Session, round_trips_through_a_file) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(1);
    write_mesh(mesh, dir + "/m.off");
    const Session s = example_session(dir + "/m.off", mesh);
    save_session(s, dir + "/s.json");
    const Session t = load_session(dir + "/s.json");
    EXPECT_EQ(session_to_json(t), session_to_json(s));
    EXPECT_NO_THROW(check_session_mesh(t, mesh, dir + "/m.off", false));
    EXPECT_NO_THROW(validate_session_commands(t, mesh));
}

TEST(Session, bad_sessions_get_clear_errors) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(1);
    write_mesh(mesh, dir + "/m.off");
    const json good = session_to_json(example_session(dir + "/m.off", mesh));
    auto load_error = [&](const std::string& text) -> std::string {
        const std::string path = dir + "/bad.json";
        std::ofstream(path) << text;
        try {
            const Session s = load_session(path);
            validate_session_commands(s, mesh);
            check_session_mesh(s, mesh, dir + "/m.off", false);
        } catch (const Exception& e) {
            return e.what();
        }
        return "no error";
    };
    EXPECT_TRUE(session_contains(load_error("{ not json"), "is not valid JSON"));
    json j = good;
    j["format"] = "something-else";
    EXPECT_TRUE(session_contains(load_error(j.dump()), "\"format\" must be \"lapedit-session\""));
    j = good;
    j["version"] = 7;
    EXPECT_TRUE(session_contains(load_error(j.dump()), "version 7 is newer"));
    j = good;
    j["commands"][2]["type"] = "warp";
    EXPECT_TRUE(session_contains(load_error(j.dump()), "command 2 has unknown type \"warp\""));
    j = good;
    j["commands"][2]["vertex"] = 5000;
    EXPECT_TRUE(session_contains(
        load_error(j.dump()), "command 2: move_anchor: \"vertex\": vertex 5000 is out of range"));
    j = good;
    j["mesh"]["sha256"] = std::string(64, '0');
    EXPECT_TRUE(session_contains(load_error(j.dump()), "use --force"));
    j = good;
    j["mesh"]["vertices"] = 10;
    EXPECT_TRUE(session_contains(load_error(j.dump()), "recorded on a mesh of 10 vertices"));
    j = good;
    j["settings"]["method"] = "magic";
    EXPECT_TRUE(session_contains(load_error(j.dump()), "\"method\" must be one of") &&
                session_contains(load_error(j.dump()), "got \"magic\""));
}

TEST(Session, a_misspelt_top_level_key_is_refused_by_name) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(1);
    write_mesh(mesh, dir + "/m.off");
    json j = session_to_json(example_session(dir + "/m.off", mesh));
    auto session_error_of = [](const json& session) -> std::string {
        try {
            session_from_json(session);
        } catch (const InvalidInputException& e) {
            return e.what();
        }
        return "no error";
    };
    j["setings"] = {{"method", "arap"}};
    EXPECT_TRUE(session_contains(session_error_of(j), "unknown top-level key \"setings\""))
        << session_error_of(j);
    j.erase("setings");
    j["mesh"]["sha"] = "x";
    EXPECT_TRUE(session_contains(session_error_of(j), "unknown key of \"mesh\" \"sha\""))
        << session_error_of(j);
    j["mesh"].erase("sha");
    j["description"] = "free text for people";
    EXPECT_NO_THROW(session_from_json(j));
}

TEST(Session, saving_never_truncates_an_existing_file_on_failure) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(0);
    write_mesh(mesh, dir + "/m.off");
    EXPECT_THROW(save_session(example_session(dir + "/m.off", mesh), dir + "/missing/dir/s.json"),
                 IOException);
    save_session(example_session(dir + "/m.off", mesh), dir + "/s.json");
    std::filesystem::permissions(
        dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    const bool root = ::getuid() == 0;  // root can write anywhere: the failure cannot be staged
    if (!root) {
        EXPECT_THROW(save_session(Session{}, dir + "/s.json"), IOException);
    }
    std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
    EXPECT_NO_THROW(load_session(dir + "/s.json"));
}
