// The editor's layout, headless: the side panel's width follows a drag of its edge, the 3D view
// takes the rest of the window, and the next editor opens with the width the person left.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/headless_editor.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using test::HeadlessEditor;

AppOptions editor_layout_options_for(const std::string& state_dir) {
    AppOptions o;
    o.mesh_path = test::source_path("assets/meshes/bar.off");
    o.state_dir = state_dir;
    o.autosave = false;
    return o;
}

TEST(EditorLayout, the_panel_width_follows_its_edge_and_the_next_editor_opens_with_it) {
    const std::string state = test::temp_dir() + "/state";
    const std::filesystem::path prefs = std::filesystem::path(state) / "preferences.json";
    {
        HeadlessEditor h(editor_layout_options_for(state));
        h.io().BackendFlags |= ImGuiBackendFlags_HasMouseCursors;  // as the GLFW backend sets
        h.frames(3);
        EXPECT_FLOAT_EQ(h.app().ui().panel_width, ui::kSidePanelWidth);
        EXPECT_EQ(h.app().ui().camera.width(), 1280 - static_cast<int>(ui::kSidePanelWidth));
        EXPECT_FALSE(std::filesystem::exists(prefs)) << "nothing changed: nothing to remember";
        // Drag the panel's right edge 100 to the right.
        const float edge = ui::kSidePanelWidth - 1;
        h.io().MousePos = ImVec2(edge, 400);
        h.frames(2);
        h.io().MouseDown[0] = true;
        h.frame();
        for (int i = 1; i <= 10; ++i) {
            h.io().MousePos = ImVec2(edge + 10.0f * i, 400);
            h.frame();
            if (i == 5)
                EXPECT_FALSE(std::filesystem::exists(prefs)) << "written while dragging";
        }
        h.io().MouseDown[0] = false;
        h.frames(3);
        EXPECT_NEAR(h.app().ui().panel_width, ui::kSidePanelWidth + 100, 2.0);
        // The 3D view is the rest of the window, and the drag edited nothing.
        EXPECT_EQ(h.app().ui().camera.width(), 1280 - static_cast<int>(h.app().ui().panel_width));
        EXPECT_FALSE(h.app().editor().can_undo());
        ASSERT_TRUE(std::filesystem::exists(prefs));
        std::ifstream in(prefs);
        const nlohmann::json j = nlohmann::json::parse(in);
        EXPECT_FLOAT_EQ(j.at("panel_width").get<float>(), h.app().ui().panel_width);
    }
    {
        HeadlessEditor next(editor_layout_options_for(state));
        next.frames(2);
        EXPECT_NEAR(next.app().ui().panel_width, ui::kSidePanelWidth + 100, 2.0);
    }
    // A damaged file is no error: the default width serves.
    std::ofstream(prefs) << "{ not json";
    HeadlessEditor third(editor_layout_options_for(state));
    third.frames(2);
    EXPECT_FLOAT_EQ(third.app().ui().panel_width, ui::kSidePanelWidth);
}

}  // namespace
}  // namespace lapedit
