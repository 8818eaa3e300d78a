// The sanitizer trees (tests/sanitize.sh) compile each product library as unity sources: several
// .cpp files of one library concatenated into one translation unit. There, two files that both
// define the same name at file scope (in an anonymous namespace, or `static`) collide, or worse,
// become overloads of each other. This test reads the sources of every library built that way
// and fails when a file-scope name of one file is defined again in another file of the same
// library, so a collision shows up in the Release suite, not only in a sanitizer build. The ASan
// tree compiles the test files of a folder the same way, which the last test guards.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/support.h"

namespace fs = std::filesystem;

namespace {

//! The source folders whose .cpp files form one unity library each (CMakeLists.txt,
//! LAPEDIT_UNITY_BUILD); engine/render holds three small libraries, app/lap two (lapedit_cli and
//! lap) and app/lapedit four (lapedit, lapedit_bench_core, lapedit_app and the stubs), each
//! folder read as one.
const std::vector<std::string> kUnityLibraries = {"engine/geometry", "engine/edit", "engine/render",
                                                  "engine/scene",    "ui",          "app/lap",
                                                  "app/lapedit"};

//! The compiled form of a pattern, compiled once.
const std::regex& re(const char* pattern) {
    static std::map<std::string, std::regex> cache;
    auto it = cache.find(pattern);
    if (it == cache.end())
        it = cache.emplace(pattern, std::regex(pattern)).first;
    return it->second;
}

//! The source without comments, string and character literals, and preprocessor lines.
std::string strip(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        const char next = i + 1 < text.size() ? text[i + 1] : '\0';
        if (c == '/' && next == '/') {
            while (i < text.size() && text[i] != '\n')
                ++i;
            out += '\n';
        } else if (c == '/' && next == '*') {
            i += 2;
            while (i + 1 < text.size() && !(text[i] == '*' && text[i + 1] == '/'))
                ++i;
            ++i;
            out += ' ';
        } else if (c == 'R' && next == '"') {  // raw string R"d( ... )d"
            const size_t open = text.find('(', i);
            const std::string close = ")" + text.substr(i + 2, open - i - 2) + "\"";
            i = text.find(close, open) + close.size() - 1;
            out += "\"\"";
        } else if (c == '"' || (c == '\'' && !(i > 0 && std::isxdigit(text[i - 1])))) {
            ++i;
            while (i < text.size() && text[i] != c)
                i += text[i] == '\\' ? 2 : 1;
            out += "0";
        } else if (c == '#' && (out.empty() || out.find_last_not_of(" \t") == std::string::npos ||
                                out[out.find_last_not_of(" \t")] == '\n')) {
            while (i < text.size() && !(text[i] == '\n' && text[i - 1] != '\\'))
                ++i;
            out += '\n';
        } else {
            out += c;
        }
    }
    return out;
}

//! The name a declaration head declares ("" for none): `struct X`, `using X =`, a function's
//! name before its parameters, a variable's before its initializer.
std::string declared_name(std::string head) {
    head = std::regex_replace(head, re(R"(\s+)"), " ");
    head = std::regex_replace(head, re(R"(^\s*template\s*<[^{};]*?>\s*)"), "");
    head = std::regex_replace(head, re(R"(\[\[[^\]]*\]\]\s*)"), "");  // [[noreturn]], [[nodiscard]]
    std::smatch m;
    if (std::regex_search(head, m, re(R"(^\s*using\s+namespace\b)")) ||
        std::regex_search(head, m, re(R"(^\s*using\s+[\w:]+::\w+\s*$)")) ||
        std::regex_search(head, m, re(R"(^\s*(extern|friend|return)\b)")) ||
        std::regex_search(head, m, re(R"(^\s*namespace\s+\w+\s*=)")))  // an alias may repeat
        return "";
    if (std::regex_search(head, m, re(R"(^\s*using\s+(\w+)\s*=)")))
        return m[1];
    if (std::regex_search(head, m,
                          re(R"(^\s*(?:struct|class|union|enum(?:\s+class|\s+struct)?)\s+)"
                             R"((?:\[\[[^\]]*\]\]\s*)?(\w+))")))
        return m[1];
    const size_t cut = head.find_first_of("=([");
    const std::string before = head.substr(0, cut);
    if (std::regex_search(before, m, re(R"((::\s*)?(\w+)\s*$)"))) {
        if (m[1].matched)  // a member or a qualified name, defined elsewhere
            return "";
        const std::string name = m[2];
        if (name == "operator" || name == "const" || name == "noexcept" || name == "override")
            return "";
        // A macro's invocation (TEST, TEST_F, INSTANTIATE_TEST_SUITE_P) declares no name of its
        // own.
        if (cut != std::string::npos && head[cut] == '(' &&
            std::regex_match(name, re(R"([A-Z][A-Z0-9_]+)")))
            return "";
        return name;
    }
    return "";
}

//! The names a source declares at namespace scope, each prefixed by its enclosing named
//! namespaces, and whether it has internal linkage (in an anonymous namespace, or `static`).
std::map<std::string, bool> namespace_scope_names(const std::string& source) {
    const std::string text = strip(source);
    std::map<std::string, bool> names;
    // The open scopes: "ns NAME", "anon" or "" (a class, function or initializer body).
    std::vector<std::string> scopes;
    std::string head;
    auto at_namespace_scope = [&] {
        for (const auto& s : scopes)
            if (s.empty())
                return false;
        return true;
    };
    auto prefix = [&] {
        std::string p;
        for (const auto& s : scopes)
            if (s != "anon")
                p += s.substr(3) + "::";
        return p;
    };
    auto declare = [&] {
        if (!at_namespace_scope())
            return;
        const bool anonymous = !scopes.empty() && scopes.back() == "anon";
        const bool is_static = std::regex_search(head, re(R"(^\s*static\b)"));
        const std::string name = declared_name(head);
        if (name.empty())
            return;
        names[prefix() + name] |= anonymous || is_static;
        // The further declarators of `int a = 1, b = 2;`: a name after a top-level comma.
        int depth = 0;
        for (size_t i = 0; i < head.size(); ++i) {
            const char c = head[i];
            depth += (c == '(' || c == '<' || c == '[') - (c == ')' || c == '>' || c == ']');
            std::smatch m;
            const std::string rest = head.substr(i + 1);
            if (c == ',' && depth == 0 && std::regex_search(rest, m, re(R"(^\s*(\w+)\s*(=|$))")))
                names[prefix() + std::string(m[1])] |= anonymous || is_static;
        }
    };
    for (const char c : text) {
        if (c == '{') {
            std::smatch m;
            if (at_namespace_scope() &&
                std::regex_search(head, m, re(R"((?:^|\s)namespace(\s+[\w:]+)?\s*$)"))) {
                scopes.push_back(
                    m[1].matched ? "ns " + std::regex_replace(std::string(m[1]), re(R"(\s)"), "")
                                 : "anon");
            } else {
                declare();
                scopes.push_back("");
            }
            head.clear();
        } else if (c == '}') {
            if (!scopes.empty())
                scopes.pop_back();
            head.clear();
        } else if (c == ';') {
            declare();
            head.clear();
        } else {
            head += c;
        }
    }
    return names;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(UnityNames, the_scanner_finds_namespace_scope_names_and_their_linkage) {
    const std::string source = R"(
#include <string>
#define NOT_A_NAME 1
namespace lapedit {
namespace {
constexpr const char* kWho = "read_off; {";  // a comment with kHidden;
template <class F>
void for_each(int n, F&& f) { int local = 0; }
struct Welder { int member_; void add(); };
using Rows = std::vector<int>;
std::vector<int> known_rows(const Mesh& m, int k = 3) { return {}; }
const std::map<int, int> kTable = {{1, 2}};
constexpr double kLeft = 330, kTop = 20;
namespace fs = std::filesystem;
TEST(Suite, a_test) { EXPECT_TRUE(true); }
}  // namespace
void Welder::add() {}
static int counter = 0;
int public_function() { static int inside = 1; return inside; }
namespace io_detail {
namespace {
void write_text() {}
}  // namespace
}  // namespace io_detail
}  // namespace lapedit
)";
    const std::map<std::string, bool> expected = {{"lapedit::kWho", true},
                                                  {"lapedit::for_each", true},
                                                  {"lapedit::Welder", true},
                                                  {"lapedit::Rows", true},
                                                  {"lapedit::known_rows", true},
                                                  {"lapedit::kTable", true},
                                                  {"lapedit::kLeft", true},
                                                  {"lapedit::kTop", true},
                                                  {"lapedit::counter", true},
                                                  {"lapedit::public_function", false},
                                                  {"lapedit::io_detail::write_text", true}};
    EXPECT_EQ(namespace_scope_names(source), expected);
}

//! name -> (file, internal linkage) of every file of one unity scope that declares it.
using DeclaredNames = std::map<std::string, std::vector<std::pair<std::string, bool>>>;

//! Fails for every name of `declared` that two files declare and one of them at file scope.
void report_collisions(const std::string& scope, const DeclaredNames& declared,
                       const std::string& why) {
    for (const auto& [name, where] : declared) {
        const bool internal =
            std::any_of(where.begin(), where.end(), [](const auto& w) { return w.second; });
        if (where.size() < 2 || !internal)
            continue;
        std::string list;
        for (const auto& [file, is_internal] : where)
            list += " " + file + (is_internal ? " (file scope)" : " (public)");
        ADD_FAILURE() << scope << ": " << name << " is declared in" << list << "; " << why
                      << ", where they collide: rename the file-scope one";
    }
}

// A name of internal linkage may appear in one file of a library only: in a unity source a
// second definition is a redefinition or an overload, and a public function of the same name
// in another file is hidden from the calls in the anonymous namespace (or hides it).
TEST(UnityNames, no_file_scope_name_of_a_unity_library_is_declared_in_another_of_its_files) {
    const fs::path root = lapedit::test::source_path("");
    int files = 0;
    for (const std::string& library : kUnityLibraries) {
        ASSERT_TRUE(fs::is_directory(root / library)) << library;
        std::vector<fs::path> sources;
        for (const auto& entry : fs::recursive_directory_iterator(root / library))
            if (entry.is_regular_file() && entry.path().extension() == ".cpp")
                sources.push_back(entry.path());
        std::sort(sources.begin(), sources.end());
        // name -> (file, internal linkage) of every file that declares it
        DeclaredNames declared;
        for (const fs::path& p : sources) {
            ++files;
            for (const auto& [name, internal] : namespace_scope_names(read_file(p)))
                declared[name].emplace_back(fs::relative(p, root).string(), internal);
        }
        report_collisions(library, declared,
                          "the sanitizer trees compile the library as unity sources");
    }
    EXPECT_GT(files, 50);
}

//! The test folders whose test_*.cpp files the ASan tree compiles as unity sources, several
//! test files of one folder in one translation unit (tests/CMakeLists.txt, LAPEDIT_UNITY_TESTS).
const std::vector<std::string> kUnityTestFolders = {"tests/unit", "tests/render", "tests/app"};

//! The last component of a qualified name.
std::string unqualified(const std::string& name) {
    const size_t colon = name.rfind("::");
    return colon == std::string::npos ? name : name.substr(colon + 2);
}

// The test files of a folder share one unity source in any grouping, and each opens its own
// namespaces (`using namespace`, `lapedit::test`), so a file-scope name of one test file may
// appear in no other test file of its folder under any namespace.
TEST(UnityNames, no_file_scope_name_of_a_test_file_is_declared_in_another_test_file) {
    const fs::path root = lapedit::test::source_path("");
    int files = 0;
    for (const std::string& folder : kUnityTestFolders) {
        ASSERT_TRUE(fs::is_directory(root / folder)) << folder;
        std::vector<fs::path> sources;
        for (const auto& entry : fs::directory_iterator(root / folder))
            if (entry.is_regular_file() && entry.path().extension() == ".cpp" &&
                entry.path().filename().string().rfind("test_", 0) == 0)
                sources.push_back(entry.path());
        std::sort(sources.begin(), sources.end());
        // unqualified name -> (file, internal linkage) of every file that declares it
        DeclaredNames declared;
        for (const fs::path& p : sources) {
            ++files;
            std::map<std::string, bool> in_file;
            for (const auto& [name, internal] : namespace_scope_names(read_file(p)))
                in_file[unqualified(name)] |= internal;
            for (const auto& [name, internal] : in_file)
                declared[name].emplace_back(fs::relative(p, root).string(), internal);
        }
        report_collisions(folder, declared,
                          "the ASan tree compiles the test files as unity sources");
    }
    EXPECT_GT(files, 60);
}

}  // namespace
