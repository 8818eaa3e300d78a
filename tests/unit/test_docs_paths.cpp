// The docs a newcomer starts from name the tree's files: docs/architecture.md is its map, the
// README and the reference pages point into the code. A file renamed or moved without its docs
// leaves a pointer to nothing. This test reads those pages and fails for every path they name
// that does not exist in the source tree, with the page and line.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/support.h"

namespace fs = std::filesystem;

namespace {

//! The folders of the repository a rooted path starts with.
const std::vector<std::string> kRoots = {"engine/", "ui/", "app/", "tests/", "docs/"};

//! Where a path relative to a folder of the tree (architecture.md's `mesh/mesh.h`,
//! `jobs/jobs.h`) may start.
const std::vector<std::string> kBases = {
    "engine/geometry/", "engine/edit/", "engine/", "ui/", "app/", "tests/", ""};

bool is_path_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '/' ||
           c == '-';
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_source_name(const std::string& s) {
    return ends_with(s, ".h") || ends_with(s, ".cpp");
}

//! What the tree holds: every path below the source folder (relative, '/'-separated, folders
//! with and without their trailing '/') and the names of its .h and .cpp files.
struct Tree {
    std::set<std::string> paths;
    std::set<std::string> source_names;

    bool has(const std::string& p) const { return paths.count(p) > 0; }
};

Tree read_tree(const fs::path& root) {
    Tree t;
    for (const std::string& top : {"engine", "ui", "app", "tests", "docs"}) {
        const fs::path dir = root / top;
        if (!fs::is_directory(dir))
            continue;
        t.paths.insert(top);
        t.paths.insert(top + "/");
        for (const auto& e : fs::recursive_directory_iterator(dir)) {
            const std::string rel = fs::relative(e.path(), root).generic_string();
            t.paths.insert(rel);
            if (e.is_directory())
                t.paths.insert(rel + "/");
            else if (is_source_name(e.path().filename().string()))
                t.source_names.insert(e.path().filename().string());
        }
    }
    return t;
}

//! Every path `text` names that is not in `tree`, as "line N: path". A path is a run of path
//! characters that starts with a folder of kRoots, or a .h / .cpp name, alone or under a folder
//! of kBases. Skipped: a pattern (followed by `*`, `{`, `<` or `…`, or holding `..`) and the
//! made-up files of a worked example (`foo.h`).
std::vector<std::string> missing_paths(const std::string& text, const Tree& tree,
                                       int* checked = nullptr) {
    std::vector<std::string> missing;
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        for (size_t i = 0; i < line.size();) {
            if (!is_path_char(line[i])) {
                ++i;
                continue;
            }
            size_t end = i;
            while (end < line.size() && is_path_char(line[end]))
                ++end;
            std::string token = line.substr(i, end - i);
            const char before = i > 0 ? line[i - 1] : ' ';
            const std::string after = line.substr(end, 3);
            i = end;
            while (!token.empty() && (token.back() == '.' || token.back() == '-'))
                token.pop_back();
            // A pattern's parts: `bench*.cpp`, `test_<area>.cpp`, `editing_methods.{h,cpp}`.
            const bool pattern =
                std::string(">}*").find(before) != std::string::npos ||
                (!after.empty() && std::string("*{<").find(after[0]) != std::string::npos) ||
                starts_with(after, "\u2026") || token.find("..") != std::string::npos;
            if (token.empty() || pattern || !std::isalnum(static_cast<unsigned char>(token[0])) ||
                starts_with(token, "foo"))
                continue;
            bool rooted = false;
            for (const std::string& r : kRoots)
                rooted = rooted || starts_with(token, r);
            bool found = false;
            if (rooted) {
                found = tree.has(token);
            } else if (is_source_name(token) && token.find('/') == std::string::npos) {
                found = tree.source_names.count(token) > 0;
            } else if (is_source_name(token) && token.front() != '/') {
                for (const std::string& b : kBases)
                    found = found || tree.has(b + token);
            } else {
                continue;  // not a path of the tree (a build folder, a command's argument)
            }
            if (checked)
                ++*checked;
            if (!found)
                missing.push_back("line " + std::to_string(number) + ": " + token);
        }
    }
    return missing;
}

std::string docs_read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in) << "cannot read " << path;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const Tree& source_tree() {
    static const Tree tree = read_tree(lapedit::test::source_path(""));
    return tree;
}

}  // namespace

TEST(DocsPaths, the_checker_finds_a_missing_path_and_skips_patterns) {
    const std::string text =
        "The map: `engine/geometry/mesh/mesh.h`, engine/edit/no_such_file.h and\n"
        "`app/lapedit/bench*.cpp`, engine/edit/editing_methods.{h,cpp}, "
        "tests/unit/test_<area>.cpp,\n"
        "(mesh/mesh.h, mesh/no_such.h), editor.cpp, nowhere.cpp, foo.cpp, build/bin/lap.\n"
        "A folder: `ui/panels/` and ui/nothing/.\n";
    int checked = 0;
    const std::vector<std::string> missing = missing_paths(text, source_tree(), &checked);
    EXPECT_EQ(missing, (std::vector<std::string>{"line 1: engine/edit/no_such_file.h",
                                                 "line 3: mesh/no_such.h", "line 3: nowhere.cpp",
                                                 "line 4: ui/nothing/"}));
    EXPECT_EQ(checked, 8);
}

TEST(DocsPaths, every_path_the_docs_name_exists) {
    // The map names many files: far fewer found means the checker stopped reading it.
    const std::vector<std::pair<std::string, int>> pages = {{"docs/architecture.md", 100},
                                                            {"README.md", 20},
                                                            {"docs/cli.md", 5},
                                                            {"docs/editor.md", 5},
                                                            {"docs/session-format.md", 5}};
    for (const auto& [page, at_least] : pages) {
        SCOPED_TRACE(page);
        int checked = 0;
        const std::vector<std::string> missing = missing_paths(
            docs_read_text(lapedit::test::source_path(page)), source_tree(), &checked);
        for (const std::string& m : missing)
            ADD_FAILURE() << page << " " << m << " does not exist in the source tree";
        EXPECT_GE(checked, at_least) << page << ": too few paths found";
    }
}
