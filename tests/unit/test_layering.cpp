// The engine's layers, read from the sources: engine/geometry is pure C++ + Eigen (no GL, GLFW,
// ImGui, EGL or GLM), split into floor folders that include only the floors below them, and
// engine/edit is GL-free. The test reads every file, so it fails the moment a wrong include,
// an unknown folder or a file outside the floors appears. It also keeps every product source
// under 800 lines.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

//! Each floor of engine/geometry and the floors it may include (besides itself).
const std::map<std::string, std::set<std::string>>& floors() {
    static const std::map<std::string, std::set<std::string>> table = {
        {"core", {}},
        {"linalg", {"core"}},
        {"mesh", {"core"}},
        {"io", {"core", "mesh"}},
        {"operators", {"core", "mesh", "io", "linalg"}},
        {"deform", {"core", "mesh", "linalg", "operators"}},
        {"param", {"core", "mesh", "io", "linalg", "operators"}},
    };
    return table;
}

bool is_source(const fs::path& p) {
    return p.extension() == ".h" || p.extension() == ".cpp";
}

//! Calls f(line number, line) for every line of a file.
template <class F>
void for_each_line(const fs::path& p, F f) {
    std::ifstream in(p);
    std::string line;
    int number = 0;
    while (std::getline(in, line))
        f(++number, line);
}

//! Expects no line of a source file under `dir` to match `forbidden`; returns how many files
//! were read.
int count_sources_without(const fs::path& dir, const std::regex& forbidden) {
    int files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file() || !is_source(entry.path()))
            continue;
        ++files;
        for_each_line(entry.path(), [&](int number, const std::string& line) {
            EXPECT_FALSE(std::regex_search(line, forbidden))
                << entry.path() << ":" << number << ": " << line;
        });
    }
    return files;
}

}  // namespace

TEST(Layering, geometry_includes_no_gl_ui_or_upper_layer) {
    const std::regex forbidden(
        R"(#\s*include\s*[<"](GL/|GLFW/|imgui|glad|EGL/|glm/|engine/render|engine/edit|engine/scene|ui/|app/))");
    const fs::path dir = fs::path(LAPEDIT_SOURCE_DIR) / "engine" / "geometry";
    EXPECT_GT(count_sources_without(dir, forbidden), 40)
        << "engine/geometry sources not found in " << dir;
}

TEST(Layering, geometry_floors_include_only_the_floors_below) {
    const fs::path dir = fs::path(LAPEDIT_SOURCE_DIR) / "engine" / "geometry";
    const std::regex include(R"re(#\s*include\s*"engine/geometry/([^"]*)")re");
    std::map<std::string, int> files_per_floor;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file() || !is_source(entry.path()))
            continue;
        const fs::path rel = fs::relative(entry.path(), dir);
        ASSERT_EQ(std::distance(rel.begin(), rel.end()), 2)
            << rel << ": every geometry source sits in one floor folder";
        const std::string floor = rel.begin()->string();
        ASSERT_TRUE(floors().count(floor)) << rel << ": unknown floor folder " << floor;
        ++files_per_floor[floor];
        const auto& below = floors().at(floor);
        for_each_line(entry.path(), [&](int number, const std::string& line) {
            std::smatch m;
            if (!std::regex_search(line, m, include))
                return;
            const fs::path target(m[1].str());
            const std::string to = target.begin()->string();
            EXPECT_TRUE(fs::exists(dir / target)) << rel << ":" << number << ": " << line;
            EXPECT_TRUE(to == floor || below.count(to))
                << rel << ":" << number << ": floor " << floor << " may not include " << to;
        });
    }
    for (const auto& [floor, below] : floors())
        EXPECT_GT(files_per_floor[floor], 0) << "floor folder " << floor << " is empty";
}

TEST(Layering, edit_is_gl_free_and_below_scene_ui_and_app) {
    const std::regex forbidden(
        R"(#\s*include\s*[<"](GL/|GLFW/|imgui|glad|EGL/|glm/|engine/render/renderer|engine/scene|ui/|app/))");
    const fs::path dir = fs::path(LAPEDIT_SOURCE_DIR) / "engine" / "edit";
    EXPECT_GT(count_sources_without(dir, forbidden), 20)
        << "engine/edit sources not found in " << dir;
}

TEST(Layering, no_product_source_is_over_800_lines) {
    // A file a newcomer can read whole: past this, split it by job.
    constexpr int max_lines = 800;
    int files = 0;
    for (const char* top : {"engine", "ui", "app"}) {
        const fs::path dir = fs::path(LAPEDIT_SOURCE_DIR) / top;
        ASSERT_TRUE(fs::is_directory(dir)) << dir;
        for (const auto& entry : fs::recursive_directory_iterator(dir)) {
            if (!entry.is_regular_file() || !is_source(entry.path()))
                continue;
            ++files;
            int lines = 0;
            for_each_line(entry.path(), [&](int number, const std::string&) { lines = number; });
            EXPECT_LE(lines, max_lines)
                << fs::relative(entry.path(), LAPEDIT_SOURCE_DIR).string() << " has " << lines
                << " lines; split it by job (at most " << max_lines << ")";
        }
    }
    EXPECT_GT(files, 200) << "product sources not found under " << LAPEDIT_SOURCE_DIR;
}
