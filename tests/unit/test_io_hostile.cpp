// Files from the wild: byte-order marks, UTF-16 text, STL facets that weld into a point, PLY
// headers with lines that are not keywords, faces listed twice, values beyond ±1e300, and every
// OBJ/OFF/PLY/STL model of Debian's assimp-testmodels (another project's importer test suite).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/mesh_statistics.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/laplacian.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
namespace fs = std::filesystem;

namespace {

bool io_hostile_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

template <class Read>
std::string io_hostile_error_of(Read&& read) {
    try {
        read();
    } catch (const Exception& e) {
        return e.what();
    }
    ADD_FAILURE() << "no exception";
    return "";
}

std::string io_hostile_read_error(const std::string& name, const std::string& contents) {
    const std::string path = test::write_temp_file(name, contents);
    return io_hostile_error_of([&] { read_mesh(path); });
}

Mesh io_hostile_read_text(const std::string& name, const std::string& contents) {
    return read_mesh(test::write_temp_file(name, contents));
}

const std::string kBom = "\xEF\xBB\xBF";

// Each character of `text` as a UTF-16 code unit after a byte-order mark (ASCII text only).
std::string utf16(const std::string& text, bool big_endian) {
    std::string out = big_endian ? "\xFE\xFF" : "\xFF\xFE";
    for (const char c : text) {
        if (big_endian) {
            out += '\0';
            out += c;
        } else {
            out += c;
            out += '\0';
        }
    }
    return out;
}

const std::string kOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
const std::string kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
const std::string kPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
    "float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
    "0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
const std::string kStl =
    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
    "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
    "endloop\nendfacet\nendsolid s\n";

struct Sample {
    const char* name;
    const std::string& text;
};
const Sample kSamples[] = {{"m.off", kOff}, {"m.obj", kObj}, {"m.ply", kPly}, {"m.stl", kStl}};

// Binary STL of the given triangles (9 floats each), normals zero.
std::string io_hostile_binary_stl(const std::vector<std::array<float, 9>>& triangles) {
    std::string out(80, ' ');
    const auto n = static_cast<std::uint32_t>(triangles.size());
    out.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : triangles) {
        out.append(12, '\0');
        out.append(reinterpret_cast<const char*>(t.data()), 36);
        out.append(2, '\0');
    }
    return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Byte-order marks and UTF-16

TEST(IoHostile, a_utf8_byte_order_mark_is_accepted_by_every_mesh_reader) {
    for (const Sample& s : kSamples) {
        SCOPED_TRACE(s.name);
        const Mesh plain = io_hostile_read_text(std::string("plain_") + s.name, s.text);
        const Mesh marked = io_hostile_read_text(std::string("bom_") + s.name, kBom + s.text);
        EXPECT_EQ(marked.positions(), plain.positions());
        EXPECT_EQ(marked.faces(), plain.faces());
        EXPECT_EQ(marked.num_faces(), 2);
    }
    // Binary PLY: the mark is before the text header.
    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty "
        "float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const unsigned char count = 3;
    const int ids[3] = {0, 1, 2};
    binary.append(reinterpret_cast<const char*>(&count), 1);
    binary.append(reinterpret_cast<const char*>(ids), sizeof ids);
    EXPECT_EQ(io_hostile_read_text("bom_binary.ply", kBom + binary).num_faces(), 1);
}

TEST(IoHostile, the_bom_off_file_of_the_issue_opens) {
    // Was: `expected an OFF header, got "OFF"`.
    const Mesh m =
        io_hostile_read_text("bom.off", kBom + "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(m.num_vertices(), 3);
    EXPECT_EQ(m.num_faces(), 1);
}

TEST(IoHostile, utf16_files_are_refused_naming_the_encoding) {
    for (const bool big_endian : {false, true}) {
        for (const Sample& s : kSamples) {
            const std::string name = std::string(big_endian ? "be_" : "le_") + s.name;
            SCOPED_TRACE(name);
            const std::string message = io_hostile_read_error(name, utf16(s.text, big_endian));
            EXPECT_TRUE(io_hostile_contains(message,
                                            name + " is UTF-16 encoded; save it as UTF-8 or ASCII"))
                << message;
        }
    }
    const std::string message =
        io_hostile_read_error("utf32.obj", std::string("\xFF\xFE\0\0", 4) + "v");
    EXPECT_TRUE(io_hostile_contains(message, "utf32.obj is UTF-32 encoded")) << message;
}

TEST(IoHostile, function_uv_and_session_files_accept_a_bom_and_name_utf16) {
    const std::string f = test::write_temp_file("f.txt", kBom + "1\n2\n3\n");
    const VectorXd values = read_vertex_function(f, 3);
    EXPECT_EQ(values, Eigen::Vector3d(1, 2, 3));
    const std::string uv = test::write_temp_file("uv.txt", kBom + "0 0\n1 0\n0 1\n");
    EXPECT_EQ(read_uv(uv, 3)(1, 0), 1.0);

    const std::string f16 = test::write_temp_file("f16.txt", utf16("1\n2\n3\n", false));
    EXPECT_TRUE(io_hostile_contains(io_hostile_error_of([&] { read_vertex_function(f16, 3); }),
                                    "read_vertex_function: " + f16 + " is UTF-16 encoded"));
    const std::string uv16 = test::write_temp_file("uv16.txt", utf16("0 0\n1 0\n0 1\n", true));
    EXPECT_TRUE(io_hostile_contains(io_hostile_error_of([&] { read_uv(uv16, 3); }),
                                    "read_uv: " + uv16 + " is UTF-16 encoded"));

    const std::string session =
        R"({"format": "lapedit-session", "version": 1, "mesh": {"path": "m.off"}, "commands": []})";
    const std::string s8 = test::write_temp_file("s8.json", kBom + session);
    EXPECT_EQ(load_session(s8).mesh.path, "m.off");
    const std::string s16 = test::write_temp_file("s16.json", utf16(session, false));
    EXPECT_TRUE(io_hostile_contains(io_hostile_error_of([&] { load_session(s16); }),
                                    "load_session: " + s16 + " is UTF-16 encoded"));
}

// ---------------------------------------------------------------------------------------------
// STL facets whose corners weld together

TEST(IoHostile, stl_facets_with_two_corners_at_one_position_are_dropped_with_a_note) {
    // Facet 1 has three equal corners (as Spider's facet 924), at a position no other facet
    // uses: dropping it must not leave an isolated vertex behind.
    const std::string binary = io_hostile_binary_stl(
        {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {5, 5, 5, 5, 5, 5, 5, 5, 5}, {1, 0, 0, 1, 1, 0, 0, 1, 0}});
    const Mesh m = io_hostile_read_text("spider.stl", binary);
    EXPECT_EQ(m.num_faces(), 2);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_TRUE(m.topology().isolated_vertices.empty());
    ASSERT_EQ(m.read_notes().size(), 1u);
    EXPECT_EQ(m.read_notes()[0],
              "1 degenerate facet dropped (two corners at the same position; first: facet 1)");

    // Ascii, two corners equal.
    const std::string ascii =
        "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 0 0\n"
        "endloop\nendfacet\n" +
        kStl.substr(std::string("solid s\n").size());
    const Mesh a = io_hostile_read_text("two_equal.stl", ascii);
    EXPECT_EQ(a.num_faces(), 2);
    ASSERT_EQ(a.read_notes().size(), 1u);
    EXPECT_TRUE(io_hostile_contains(a.read_notes()[0], "1 degenerate facet dropped"))
        << a.read_notes()[0];
    EXPECT_TRUE(io_hostile_contains(a.read_notes()[0], "first: facet 0")) << a.read_notes()[0];

    // Nothing left: refused.
    const std::string message = io_hostile_read_error(
        "all_degenerate.stl", io_hostile_binary_stl({{5, 5, 5, 5, 5, 5, 5, 5, 5}}));
    EXPECT_TRUE(
        io_hostile_contains(message, "all_degenerate.stl: every facet is degenerate (1 facet"))
        << message;
}

TEST(IoHostile, index_formats_still_refuse_a_face_that_repeats_a_vertex) {
    EXPECT_TRUE(io_hostile_contains(
        io_hostile_read_error("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"),
        "face 0 is degenerate (repeats vertex 1)"));
    EXPECT_TRUE(
        io_hostile_contains(io_hostile_read_error("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n"),
                            "face 0 is degenerate"));
}

TEST(IoHostile, mesh_notes_lists_the_readers_notes_then_mollification) {
    const Mesh m = io_hostile_read_text(
        "n.stl", io_hostile_binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0}}));
    EXPECT_EQ(mesh_notes(m), m.read_notes());
    EXPECT_EQ(mesh_notes(m).size(), 1u);
    EXPECT_TRUE(mesh_notes(icosphere(1)).empty());
    // A sliver (a zero-area face): the mollification note comes after the reader's.
    const Mesh sliver = io_hostile_read_text(
        "sliver.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 2 1 4\n");
    const std::vector<std::string> notes = mesh_notes(sliver);
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_TRUE(io_hostile_contains(notes[0], "1 duplicate face removed")) << notes[0];
    EXPECT_EQ(notes[1], mollification_note(sliver));
}

TEST(IoHostile, lap_prints_every_note_of_the_mesh) {
    const std::string dir = test::temp_dir();
    const std::string path = dir + "/spider.stl";
    std::ofstream(path, std::ios::binary) << io_hostile_binary_stl(
        {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}, {7, 7, 7, 7, 7, 7, 7, 7, 7}});
    const test::LapRun run =
        test::lap_cli({"-batch", "-input_mesh", path, "-curvature", dir + "/c.txt"});
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_TRUE(io_hostile_contains(
        run.out + run.err, "lap: note: " + path +
                               ": 1 degenerate facet dropped (two corners at the same position; "
                               "first: facet 2)"))
        << run.out << run.err;
}

TEST(IoHostile, replay_reports_every_note_of_the_mesh) {
    const std::string dir = test::temp_dir();
    std::ofstream(dir + "/spider.stl", std::ios::binary) << io_hostile_binary_stl(
        {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}, {7, 7, 7, 7, 7, 7, 7, 7, 7}});
    std::ofstream(dir + "/s.json")
        << R"({"format": "lapedit-session", "version": 1, "mesh": {"path": "spider.stl"},
              "commands": []})";
    const std::string command = "env -u DISPLAY " + std::string(LAPEDIT_BIN_DIR) +
                                "/lapedit replay " + dir + "/s.json --screenshots none --out " +
                                dir + "/out > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
    const auto report = nlohmann::json::parse(std::ifstream(dir + "/out/report.json"));
    ASSERT_TRUE(report.contains("notes")) << report.dump();
    EXPECT_EQ(report["notes"],
              nlohmann::json::array({"1 degenerate facet dropped (two corners at the same "
                                     "position; first: facet 2)"}));
}

// ---------------------------------------------------------------------------------------------
// PLY header lines without a keyword

TEST(IoHostile, a_ply_header_line_without_a_keyword_is_a_comment_with_a_note) {
    std::string blender = kPly;
    blender.insert(std::string("ply\nformat ascii 1.0\n").size(),
                   "Created by Blender3D 247 - www.blender.org, source file: \n");
    const Mesh m = io_hostile_read_text("blender.ply", blender);
    EXPECT_EQ(m.num_faces(), 2);
    ASSERT_EQ(m.read_notes().size(), 1u);
    EXPECT_EQ(m.read_notes()[0],
              "1 header line without a PLY keyword read as a comment (first: line 3 \"Created by "
              "Blender3D 247 - www.blender.org, source file:\")");

    // A misspelt keyword is read as a comment too, and the refusal that follows says so.
    const std::string message = io_hostile_read_error(
        "keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n");
    EXPECT_TRUE(io_hostile_contains(message,
                                    "keyword.ply: no vertex element; note: 1 header line without a "
                                    "PLY keyword read as a comment (first: line 3 \"elemnt vertex "
                                    "1\")"))
        << message;
    // Binary garbage in the header is still refused.
    const std::string garbage =
        io_hostile_read_error("garbage.ply", "ply\nformat ascii 1.0\n\x01\x02\x03\nend_header\n");
    EXPECT_TRUE(io_hostile_contains(garbage, "garbage.ply:3: unexpected header line")) << garbage;
    // And malformed keyword lines too.
    EXPECT_TRUE(io_hostile_contains(
        io_hostile_read_error("e.ply", "ply\nformat ascii 1.0\nelement vertex\nend_header\n"),
        "e.ply:3: expected \"element <name> <count>\""));
}

// ---------------------------------------------------------------------------------------------
// Faces listed twice

TEST(IoHostile, duplicate_faces_are_found_in_either_orientation) {
    MatrixXi F(5, 3);
    F << 0, 1, 2,  //
        1, 3, 2,   //
        2, 1, 0,   // face 0 reversed
        0, 1, 2,   // face 0 again
        3, 2, 1;   // face 1 rotated
    EXPECT_EQ(duplicate_faces(F), (std::vector<int>{2, 3, 4}));
    const Mesh m(MatrixXd::Random(4, 3), F);
    EXPECT_EQ(mesh_statistics(m).duplicate_faces, 3);
    EXPECT_EQ(mesh_statistics(grid(3, 3)).duplicate_faces, 0);
}

TEST(IoHostile, a_face_listed_twice_is_removed_with_a_note_and_curvature_stays_flat) {
    // A flat 2x2 grid; face 3 is listed again reversed: kept, it would give a vertex
    // curvature 1.414.
    const Mesh flat = grid(2, 2);
    for (const bool reversed : {false, true}) {
        SCOPED_TRACE(reversed);
        std::string off = "OFF\n" + std::to_string(flat.num_vertices()) + " " +
                          std::to_string(flat.num_faces() + 1) + " 0\n";
        for (int v = 0; v < flat.num_vertices(); ++v) {
            off += std::to_string(flat.positions()(v, 0)) + " " +
                   std::to_string(flat.positions()(v, 1)) + " 0\n";
        }
        for (int f = 0; f < flat.num_faces(); ++f) {
            off += "3 " + std::to_string(flat.faces()(f, 0)) + " " +
                   std::to_string(flat.faces()(f, 1)) + " " + std::to_string(flat.faces()(f, 2)) +
                   "\n";
        }
        const Eigen::Vector3i again = flat.faces().row(3);
        off += reversed ? "3 " + std::to_string(again[2]) + " " + std::to_string(again[1]) + " " +
                              std::to_string(again[0]) + "\n"
                        : "3 " + std::to_string(again[0]) + " " + std::to_string(again[1]) + " " +
                              std::to_string(again[2]) + "\n";
        const Mesh m = io_hostile_read_text("twice.off", off);
        EXPECT_EQ(m.faces(), flat.faces());
        ASSERT_EQ(m.read_notes().size(), 1u);
        EXPECT_EQ(m.read_notes()[0],
                  "1 duplicate face removed (the vertices of an earlier face, in either "
                  "orientation; first: face " +
                      std::to_string(flat.num_faces()) + " of the triangulated file)");
        EXPECT_LT(mean_curvature(m).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_TRUE(m.topology().is_manifold());
    }
}

TEST(IoHostile, two_million_copies_of_one_triangle_read_as_one_face) {
    const int copies = 2'000'000;
    std::string off = "OFF\n3 " + std::to_string(copies) + " 0\n0 0 0\n1 0 0\n0 1 0\n";
    off.reserve(off.size() + 8 * std::size_t(copies));
    for (int f = 0; f < copies; ++f)
        off += (f % 2) ? "3 2 1 0\n" : "3 0 1 2\n";
    const Mesh m = io_hostile_read_text("copies.off", off);
    EXPECT_EQ(m.num_faces(), 1);
    ASSERT_EQ(m.read_notes().size(), 1u);
    EXPECT_TRUE(io_hostile_contains(m.read_notes()[0], "1999999 duplicate faces removed"))
        << m.read_notes()[0];
}

// ---------------------------------------------------------------------------------------------
// Values beyond ±1e300

TEST(IoHostile, coordinates_beyond_1e300_are_refused_naming_file_line_and_value) {
    EXPECT_TRUE(io_hostile_contains(
        io_hostile_read_error("big.off", "OFF\n3 1 0\n0 0 0\n1e301 0 0\n0 1 0\n3 0 1 2\n"),
        "big.off:4: vertex 1 has a coordinate \"1e301\" outside ±1e300"));
    EXPECT_TRUE(io_hostile_contains(
        io_hostile_read_error("big.obj", "v 0 0 0\nv 1 0 0\nv 0 -2e300 0\nf 1 2 3\n"),
        "big.obj:3: vertex 2 has a coordinate \"-2e300\" outside ±1e300"));
    std::string ply = kPly;
    ply.replace(ply.find("1 1 0\n"), 6, "1 1 1e305\n");
    EXPECT_TRUE(io_hostile_contains(io_hostile_read_error("big.ply", ply),
                                    "big.ply:13: vertex 3: coordinate 1e+305 outside ±1e300"));
    std::string stl = kStl;
    stl.replace(stl.find("vertex 0 1 0"), 12, "vertex 0 1e301 0");
    EXPECT_TRUE(io_hostile_contains(io_hostile_read_error("big.stl", stl),
                                    "big.stl:7: facet 0: coordinate 1e+301 outside ±1e300"));
    // ±1e300 itself is inside.
    EXPECT_EQ(
        io_hostile_read_text("edge.off", "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 -1e300 0\n3 0 1 2\n")
            .num_faces(),
        1);
}

TEST(IoHostile, function_and_uv_values_beyond_1e300_are_refused) {
    const std::string f = test::write_temp_file("f.txt", "1\n1e308\n3\n");
    EXPECT_TRUE(
        io_hostile_contains(io_hostile_error_of([&] { read_vertex_function(f, 3); }),
                            "read_vertex_function: " + f + ":2: value \"1e308\" outside ±1e300"));
    const std::string uv = test::write_temp_file("uv.txt", "0 0\n1 -1e301\n0 1\n");
    EXPECT_TRUE(io_hostile_contains(io_hostile_error_of([&] { read_uv(uv, 3); }),
                                    "read_uv: " + uv + ":2: value \"-1e301\" outside ±1e300"));
    const std::string edge = test::write_temp_file("edge.txt", "1e300\n-1e300\nnan\n");
    const VectorXd values = read_vertex_function(edge, 3);
    EXPECT_EQ(values[0], 1e300);
    EXPECT_TRUE(std::isnan(values[2]));
}

// ---------------------------------------------------------------------------------------------
// assimp-testmodels: every OBJ, OFF, PLY and STL model

namespace {

fs::path assimp_models() {
    return fs::path(LAPEDIT_BIN_DIR).parent_path() / "assimp-data" / "models";
}

std::vector<fs::path> assimp_mesh_files() {
    std::vector<fs::path> files;
    if (!fs::is_directory(assimp_models()))
        return files;
    for (const auto& entry : fs::recursive_directory_iterator(assimp_models())) {
        std::string ext = entry.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (entry.is_regular_file() &&
            (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl"))
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace

TEST(AssimpModels, every_model_opens_or_is_refused_naming_the_file) {
    const std::vector<fs::path> files = assimp_mesh_files();
    ASSERT_EQ(files.size(), 47u) << "run tests/fetch_assimp_models.sh build/assimp-data "
                                    "(./test.sh does)";
    int opened = 0, refused = 0;
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        try {
            const Mesh mesh = read_mesh(file.string());
            ++opened;
            std::cout << "opened  " << fs::relative(file, assimp_models()).string() << ": "
                      << mesh.num_vertices() << " vertices, " << mesh.num_faces() << " faces";
            for (const std::string& note : mesh_notes(mesh))
                std::cout << "; " << note;
            std::cout << "\n";
            if (mesh.num_faces() == 0)
                continue;
            const SparseMatrix L = symmetric_laplacian(mesh);
            ASSERT_TRUE(L.isApprox(L.transpose()));
            const VectorXd sums = L * VectorXd::Ones(L.cols());
            double scale = 0;
            bool finite = true;
            for (int k = 0; k < L.outerSize(); ++k) {
                for (SparseMatrix::InnerIterator it(L, k); it; ++it) {
                    scale = std::max(scale, std::abs(it.value()));
                    finite = finite && std::isfinite(it.value());
                }
            }
            EXPECT_TRUE(finite);
            EXPECT_LE(sums.cwiseAbs().maxCoeff(), 1e-9 * std::max(scale, 1.0));
        } catch (const Exception& e) {
            ++refused;
            std::cout << "refused " << fs::relative(file, assimp_models()).string() << ": "
                      << e.what() << "\n";
            EXPECT_TRUE(io_hostile_contains(e.what(), file.string())) << e.what();
            EXPECT_TRUE(dynamic_cast<const IOException*>(&e) ||
                        dynamic_cast<const InvalidInputException*>(&e))
                << e.what();
        }
    }
    std::cout << opened << " opened, " << refused << " refused\n";
}

TEST(AssimpModels, the_files_the_issue_names) {
    if (!fs::is_directory(assimp_models()))
        FAIL() << "run tests/fetch_assimp_models.sh build/assimp-data";
    for (const char* name : {"STL/Spider_ascii.stl", "STL/Spider_binary.stl"}) {
        SCOPED_TRACE(name);
        const Mesh spider = read_mesh((assimp_models() / name).string());
        EXPECT_GT(spider.num_faces(), 1000);
        ASSERT_FALSE(spider.read_notes().empty());
        EXPECT_TRUE(io_hostile_contains(spider.read_notes()[0], "first: facet 924"))
            << spider.read_notes()[0];
    }
    const Mesh wuson = read_mesh((assimp_models() / "PLY/Wuson.ply").string());
    EXPECT_EQ(wuson.num_vertices(), 11184);
    ASSERT_FALSE(wuson.read_notes().empty());
    EXPECT_TRUE(io_hostile_contains(wuson.read_notes()[0], "\"Created by Blender3D 247"));

    const std::string box = (assimp_models() / "OBJ/box_UTF16BE.obj").string();
    EXPECT_TRUE(io_hostile_contains(io_hostile_error_of([&] { read_mesh(box); }),
                                    box + " is UTF-16 encoded; save it as UTF-8 or ASCII"));
}
