#pragma once

//! \file Helpers shared by the unit tests: temporary files and the libcgal-demo meshes.

#include <string>
#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit::test {

//! A fresh, empty directory for one test (under the build tree), named after the test.
std::string temp_dir();

//! Writes `contents` to `name` inside temp_dir() and returns the full path.
std::string write_temp_file(const std::string& name, const std::string& contents);

//! Path of a libcgal-demo mesh, e.g. cgal_mesh_path("homer.off"). Fails the test (not skips)
//! when the data set was not unpacked: ./test.sh runs tests/fetch_cgal_meshes.sh first.
std::string cgal_mesh_path(const std::string& name);

//! Path of a file under the source tree, e.g. source_path("assets/meshes/bar.off").
std::string source_path(const std::string& relative);

//! A mesh's faces as they are (polygons, or triangles), each its corner ids in order.
std::vector<std::vector<int>> face_corner_lists(const Mesh& mesh);

//! Whether `a` and `b` have the same shape and the same bits (memcmp: -0 and 0 differ, a NaN
//! equals itself), the test for "bitwise the same".
bool same_matrix_bits(const MatrixXd& a, const MatrixXd& b);

//! A 3 by 2 grid of quads (12 vertices) with vertex 5 lifted, so the quads around it are not
//! planar.
Mesh non_planar_quad_patch();

}  // namespace lapedit::test
