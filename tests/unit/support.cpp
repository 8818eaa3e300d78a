#include "tests/unit/support.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace lapedit::test {
namespace {

// This library is compiled once for every test program, so each program's scratch files go
// into a folder of its own name: two programs running at once never share one.
std::filesystem::path scratch_root() {
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    return std::filesystem::path(LAPEDIT_TEST_TMP) / (error ? "test" : exe.filename().string());
}

}  // namespace

std::string temp_dir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
    for (char& c : name) {
        if (c == '/')
            c = '_';
    }
    const std::filesystem::path dir = scratch_root() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string write_temp_file(const std::string& name, const std::string& contents) {
    const std::filesystem::path dir = scratch_root() / "files";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << contents;
    return path;
}

std::string cgal_mesh_path(const std::string& name) {
    const std::filesystem::path path = std::filesystem::path(LAPEDIT_CGAL_MESHES) / name;
    if (!std::filesystem::exists(path)) {
        ADD_FAILURE() << "libcgal-demo mesh " << path
                      << " is missing: run tests/fetch_cgal_meshes.sh (./test.sh does)";
    }
    return path.string();
}

std::string source_path(const std::string& relative) {
    return (std::filesystem::path(LAPEDIT_SOURCE_DIR) / relative).string();
}

std::vector<std::vector<int>> face_corner_lists(const Mesh& mesh) {
    std::vector<int> offsets, corners;
    face_lists(mesh, offsets, corners);
    std::vector<std::vector<int>> faces;
    for (std::size_t p = 0; p + 1 < offsets.size(); ++p)
        faces.emplace_back(corners.begin() + offsets[p], corners.begin() + offsets[p + 1]);
    return faces;
}

Mesh non_planar_quad_patch() {
    MatrixXd V(12, 3);
    for (int j = 0; j < 3; ++j) {
        for (int i = 0; i < 4; ++i)
            V.row(4 * j + i) << i, j, 0.0;
    }
    V(5, 2) = 0.3;  // non-planar quads around vertex 5
    std::vector<int> offsets{0}, corners;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 3; ++i) {
            const int a = 4 * j + i;
            corners.insert(corners.end(), {a, a + 1, a + 5, a + 4});
            offsets.push_back(static_cast<int>(corners.size()));
        }
    }
    return polygon_mesh(V, offsets, corners);
}

bool same_matrix_bits(const MatrixXd& a, const MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

}  // namespace lapedit::test
