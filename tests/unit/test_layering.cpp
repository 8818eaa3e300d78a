// engine/geometry is pure C++ + Eigen: no GL, GLFW, ImGui, EGL or GLM include may appear in it
// (DESIGN.md). This test reads the sources, so it fails the moment one is added.
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

TEST(Layering, geometry_includes_no_gl_or_ui_header) {
    const std::regex forbidden(
        R"(#\s*include\s*[<"](GL/|GLFW/|imgui|glad|EGL/|glm/|engine/render|engine/edit|ui/))");
    const fs::path dir = fs::path(LAPEDIT_SOURCE_DIR) / "engine" / "geometry";
    int files = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const auto ext = entry.path().extension();
        if (ext != ".h" && ext != ".cpp")
            continue;
        ++files;
        std::ifstream in(entry.path());
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            EXPECT_FALSE(std::regex_search(line, forbidden))
                << entry.path() << ":" << number << ": " << line;
        }
    }
    EXPECT_GT(files, 3) << "engine/geometry sources not found in " << dir;
}
