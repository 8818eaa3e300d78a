#include <algorithm>
#include <array>
#include <bit>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

// Same shape and the same bits (so -0.0 differs from 0.0 and NaN payloads count).
::testing::AssertionResult bit_identical(const MatrixXd& a, const MatrixXd& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols()) {
        return ::testing::AssertionFailure()
               << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x" << b.cols();
    }
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
        for (Eigen::Index k = 0; k < a.cols(); ++k) {
            if (std::bit_cast<std::uint64_t>(a(i, k)) != std::bit_cast<std::uint64_t>(b(i, k))) {
                return ::testing::AssertionFailure()
                       << "(" << i << "," << k << "): " << a(i, k) << " vs " << b(i, k);
            }
        }
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult io_contains(const std::string& text, const std::string& part) {
    if (text.find(part) != std::string::npos)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "\"" << text << "\" does not contain \"" << part << "\"";
}

MatrixXi faces(std::initializer_list<std::array<int, 3>> rows) {
    MatrixXi F(static_cast<Eigen::Index>(rows.size()), 3);
    Eigen::Index f = 0;
    for (const auto& r : rows) {
        F.row(f++) << r[0], r[1], r[2];
    }
    return F;
}

// Two triangles, an isolated vertex between them (id 3) and values that are hard to print:
// thirds, -0.0, a subnormal, huge (up to the ±1e300 the readers accept) and tiny magnitudes.
Mesh awkward_mesh() {
    MatrixXd V(6, 3);
    V << 0.1, 1.0 / 3.0, -0.0,                                     //
        1e-300, std::numeric_limits<double>::denorm_min(), 1e300,  //
        -123456.789, M_PI, 2.0 / 3.0,                              //
        42.0, -7.25, std::nextafter(1.0, 2.0),                     //
        -kMaxInputMagnitude, -1e-17, 0.0,                          //
        std::numeric_limits<double>::min(), 5.5, -std::exp(1.0);
    return Mesh(V, faces({{0, 1, 2}, {2, 4, 5}}));
}

// Writes `contents` to a temporary file called `name` and reads it with read_mesh.
Mesh read_text(const std::string& name, const std::string& contents) {
    return read_mesh(test::write_temp_file(name, contents));
}

// The IOException message read_mesh gives for `contents` in a file called `name`.
std::string read_error(const std::string& name, const std::string& contents) {
    const std::string path = test::write_temp_file(name, contents);
    try {
        const Mesh m = read_mesh(path);
        ADD_FAILURE() << name << " was read (" << m.num_vertices() << " vertices), expected an "
                      << "IOException";
    } catch (const IOException& e) {
        return e.what();
    }
    return "";
}

std::string file_contents(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> directory_entries(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) {
        names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

// Appends the bytes of `value`, little- or big-endian.
template <class T>
void put(std::string& out, T value, bool big_endian = false) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    if (big_endian)
        std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
}

// Binary STL of the triangles of `m` (float coordinates), with a header starting with "solid",
// as many exporters write it.
std::string binary_stl(const Mesh& m) {
    std::string out = "solid binary file whose header starts like ascii";
    out.resize(80, ' ');
    put(out, static_cast<std::uint32_t>(m.num_faces()));
    for (int f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k)
            put(out, 0.0f);  // normal, ignored
        for (int c = 0; c < 3; ++c) {
            for (int k = 0; k < 3; ++k) {
                put(out, static_cast<float>(m.positions()(m.faces()(f, c), k)));
            }
        }
        put(out, std::uint16_t{0});
    }
    return out;
}

std::string ascii_stl(const Mesh& m) {
    std::ostringstream out;
    out.precision(9);
    out << "solid cube\n";
    for (int f = 0; f < m.num_faces(); ++f) {
        out << "  facet normal 0 0 0\n    outer loop\n";
        for (int c = 0; c < 3; ++c) {
            out << "      vertex";
            for (int k = 0; k < 3; ++k)
                out << ' ' << m.positions()(m.faces()(f, c), k);
            out << '\n';
        }
        out << "    endloop\n  endfacet\n";
    }
    out << "endsolid cube\n";
    return out.str();
}

// Five vertices, a quad and a triangle; the PLY tests write it with extra properties and
// elements around it. Fan triangulation of the quad gives (0 1 2) (0 2 3).
const double kPlyPositions[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 2}};
MatrixXd ply_expected_V() {
    MatrixXd V(5, 3);
    for (int i = 0; i < 5; ++i)
        V.row(i) << kPlyPositions[i][0], kPlyPositions[i][1], kPlyPositions[i][2];
    return V;
}
MatrixXi ply_expected_F() {
    return faces({{0, 1, 2}, {0, 2, 3}, {1, 2, 4}});
}

// Binary PLY of that mesh: x, y, z of three different types among other vertex properties, an
// extra `edge` element between vertices and faces, a list property before the face indices,
// and an element after the faces.
std::string binary_ply(bool big_endian) {
    std::string out = "ply\n";
    out += big_endian ? "format binary_big_endian 1.0\n" : "format binary_little_endian 1.0\n";
    out +=
        "comment made by hand\n"
        "obj_info for a test\n"
        "element vertex 5\n"
        "property uchar red\n"
        "property float64 x\n"
        "property float y\n"
        "property list uint8 int32 neighbours\n"
        "property short z\n"
        "property double confidence\n"
        "element edge 2\n"
        "property int vertex1\n"
        "property int32 vertex2\n"
        "element face 2\n"
        "property list uchar float texcoord\n"
        "property list uint8 uint32 vertex_indices\n"
        "property uchar flags\n"
        "element material 1\n"
        "property list ushort char name\n"
        "end_header\n";
    const bool be = big_endian;
    for (int i = 0; i < 5; ++i) {
        put(out, std::uint8_t(200), be);
        put(out, double(kPlyPositions[i][0]), be);
        put(out, float(kPlyPositions[i][1]), be);
        put(out, std::uint8_t(i % 3), be);  // list of i % 3 neighbours
        for (int k = 0; k < i % 3; ++k)
            put(out, std::int32_t(k), be);
        put(out, std::int16_t(kPlyPositions[i][2]), be);
        put(out, 0.75, be);
    }
    for (int e = 0; e < 2; ++e) {
        put(out, std::int32_t(e), be);
        put(out, std::int32_t(e + 1), be);
    }
    const std::vector<std::vector<std::uint32_t>> polygons = {{0, 1, 2, 3}, {1, 2, 4}};
    for (const auto& polygon : polygons) {
        put(out, std::uint8_t(2 * polygon.size()), be);
        for (std::size_t k = 0; k < 2 * polygon.size(); ++k)
            put(out, 0.5f, be);
        put(out, std::uint8_t(polygon.size()), be);
        for (const std::uint32_t v : polygon)
            put(out, v, be);
        put(out, std::uint8_t(1), be);
    }
    put(out, std::uint16_t(3), be);
    out += "abc";
    return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Round trips through the writers

TEST(IoRoundTrip, every_writable_format_is_bit_exact_and_keeps_isolated_vertices) {
    const std::string dir = test::temp_dir();
    const struct {
        const char* name;
        Mesh mesh;
    } meshes[] = {{"icosphere", icosphere(2)}, {"awkward", awkward_mesh()}};
    for (const auto& m : meshes) {
        for (const char* ext : {".off", ".obj", ".ply"}) {
            SCOPED_TRACE(std::string(m.name) + ext);
            const std::string path = dir + "/" + m.name + ext;
            write_mesh(m.mesh, path);
            const Mesh back = read_mesh(path);
            EXPECT_TRUE(bit_identical(back.positions(), m.mesh.positions()));
            EXPECT_EQ(back.faces(), m.mesh.faces());
        }
    }
    EXPECT_EQ(awkward_mesh().topology().isolated_vertices, (std::vector<int>{3}));
}

// The editor's "Save mesh as": STL binary, PLY with the shown field's colours, OBJ with normals.
TEST(IoExport, binary_stl_reads_back_as_the_mesh_in_single_precision) {
    const Mesh m = icosphere(2);  // no two vertices coincide: the reader's welding keeps them all
    const std::string path = test::temp_dir() + "/sphere.stl";
    write_mesh(m, path);
    const std::string bytes = file_contents(path);
    ASSERT_EQ(bytes.size(), 84u + 50u * m.num_faces());  // binary, by the size rule
    EXPECT_NE(bytes.substr(0, 5), "solid");
    const Mesh back = read_mesh(path);
    ASSERT_EQ(back.num_vertices(), m.num_vertices());
    ASSERT_EQ(back.num_faces(), m.num_faces());
    // STL has no vertex ids: the reader numbers corners by first appearance. Map them back.
    std::vector<int> original(back.num_vertices(), -1);
    for (int f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const int b = back.faces()(f, k), a = m.faces()(f, k);
            ASSERT_TRUE(original[b] < 0 || original[b] == a) << "face " << f;
            original[b] = a;
        }
    }
    for (int v = 0; v < back.num_vertices(); ++v) {
        ASSERT_GE(original[v], 0);
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(back.positions()(v, k),
                      static_cast<double>(static_cast<float>(m.positions()(original[v], k))));
        }
    }
    // The facet normals are the faces' unit normals (outward on the sphere).
    for (int f = 0; f < m.num_faces(); f += 37) {
        float n[3];
        std::memcpy(n, bytes.data() + 84 + 50 * f, sizeof n);
        const Vector3d a = m.positions().row(m.faces()(f, 0)),
                       b = m.positions().row(m.faces()(f, 1)),
                       c = m.positions().row(m.faces()(f, 2));
        const Vector3d expected = (b - a).cross(c - a).normalized();
        EXPECT_NEAR((Vector3d(n[0], n[1], n[2]) - expected).norm(), 0.0, 1e-6);
        EXPECT_GT(expected.dot(a + b + c), 0.0);
    }
}

TEST(IoExport, ply_with_colours_and_normals_reads_back_and_holds_them) {
    const Mesh m = awkward_mesh();
    const int n = m.num_vertices();
    MatrixXd colors(n, 3), normals(n, 3);
    for (int i = 0; i < n; ++i) {
        colors.row(i) << i / double(n), 1.0 - i / double(n), i % 2 ? 1.5 : -0.25;  // clamped
        normals.row(i) = Vector3d(1.0, i, -2.0).normalized();
    }
    const std::string path = test::temp_dir() + "/field.ply";
    write_mesh(m, path, MeshAttributes{.normals = &normals, .colors = &colors});
    const Mesh back = read_mesh(path);  // the reader reads past the extra properties
    EXPECT_TRUE(bit_identical(back.positions(), m.positions()));
    EXPECT_EQ(back.faces(), m.faces());
    // The vertex lines: x y z nx ny nz red green blue, colours as bytes.
    std::istringstream text(file_contents(path));
    std::string line;
    std::vector<std::string> header;
    while (std::getline(text, line) && line != "end_header")
        header.push_back(line);
    EXPECT_NE(std::find(header.begin(), header.end(), "property uchar red"), header.end());
    EXPECT_NE(std::find(header.begin(), header.end(), "property double nx"), header.end());
    for (int i = 0; i < n; ++i) {
        ASSERT_TRUE(std::getline(text, line));
        std::istringstream row(line);
        double x[6];
        int rgb[3];
        for (double& v : x)
            row >> v;
        for (int& c : rgb)
            row >> c;
        ASSERT_TRUE(row) << line;
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(x[3 + k], normals(i, k));
            EXPECT_EQ(rgb[k], std::lround(std::clamp(colors(i, k), 0.0, 1.0) * 255));
        }
    }
}

TEST(IoExport, obj_with_normals_and_uv_reads_back) {
    const Mesh m = icosphere(1);
    MatrixXd normals = m.positions().rowwise().normalized();
    MatrixXd uv(m.num_vertices(), 2);
    for (int i = 0; i < m.num_vertices(); ++i)
        uv.row(i) << i / 7.0, -i / 3.0;
    const std::string dir = test::temp_dir();
    write_mesh(m, dir + "/n.obj", MeshAttributes{.normals = &normals});
    write_mesh(m, dir + "/nuv.obj", MeshAttributes{.uv = &uv, .normals = &normals});
    for (const char* name : {"/n.obj", "/nuv.obj"}) {
        SCOPED_TRACE(name);
        const Mesh back = read_mesh(dir + name);
        EXPECT_TRUE(bit_identical(back.positions(), m.positions()));
        EXPECT_EQ(back.faces(), m.faces());
        // One vn line per vertex, in order, with the normal's shortest exact text.
        std::istringstream text(file_contents(dir + name));
        std::string line;
        int vn = 0;
        while (std::getline(text, line)) {
            if (line.rfind("vn ", 0) != 0)
                continue;
            std::istringstream row(line.substr(3));
            Vector3d v;
            row >> v.x() >> v.y() >> v.z();
            ASSERT_LT(vn, m.num_vertices());
            EXPECT_EQ(v, Vector3d(normals.row(vn)));
            ++vn;
        }
        EXPECT_EQ(vn, m.num_vertices());
    }
    // Faces refer to the normal (and uv) of their own vertex: "f a//a ..." and "f a/a/a ...".
    for (const auto& [name, sep] : {std::pair{"/n.obj", "//"}, std::pair{"/nuv.obj", "/"}}) {
        const std::string text = file_contents(dir + name);
        const std::size_t f = text.find("\nf ");
        ASSERT_NE(f, std::string::npos);
        std::istringstream row(text.substr(f + 3, text.find('\n', f + 1) - f - 3));
        const int a = m.faces()(0, 0) + 1;
        std::string corner;
        row >> corner;
        const std::string i = std::to_string(a);
        EXPECT_EQ(corner, std::string(sep) == "//" ? i + "//" + i : i + "/" + i + "/" + i);
    }
    try {
        const MatrixXd wrong = MatrixXd::Zero(3, 3);
        write_mesh(m, dir + "/bad.ply", MeshAttributes{.colors = &wrong});
        ADD_FAILURE() << "no exception";
    } catch (const InvalidInputException& e) {
        EXPECT_TRUE(io_contains(e.what(), "write_ply: colors must be #V by 3")) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir + "/bad.ply"));
}

TEST(IoRoundTrip, stream_writers_and_readers_agree) {
    const Mesh m = awkward_mesh();
    std::stringstream off, ply;
    write_off(m, off);
    write_ply(m, ply);
    const Mesh a = read_off(off, "stream.off");
    const Mesh b = read_ply(ply, "stream.ply");
    EXPECT_TRUE(bit_identical(a.positions(), m.positions()));
    EXPECT_TRUE(bit_identical(b.positions(), m.positions()));
    EXPECT_EQ(a.faces(), m.faces());
    EXPECT_EQ(b.faces(), m.faces());

    std::ostringstream obj;
    write_obj(m, obj);
    const std::string path = test::write_temp_file("stream.obj", obj.str());
    const Mesh c = read_obj(path);
    EXPECT_TRUE(bit_identical(c.positions(), m.positions()));
    EXPECT_EQ(c.faces(), m.faces());
}

TEST(IoRoundTrip, obj_with_uv_writes_vt_lines_that_read_back) {
    const Mesh m = icosphere(1);
    MatrixXd uv(m.num_vertices(), 2);
    for (int i = 0; i < m.num_vertices(); ++i)
        uv.row(i) << i / 7.0, -i / 3.0;
    const std::string path = test::temp_dir() + "/uv.obj";
    write_mesh(m, path, &uv);

    // vt lines, one per vertex and in vertex order, with exact values; faces "f a/a b/b c/c".
    std::istringstream text(file_contents(path));
    std::string line;
    int vt = 0, f = 0;
    while (std::getline(text, line)) {
        std::istringstream words(line);
        std::string kind;
        words >> kind;
        if (kind == "vt") {
            double u = 0, v = 0;
            words >> u >> v;
            ASSERT_LT(vt, m.num_vertices());
            EXPECT_EQ(u, uv(vt, 0));
            EXPECT_EQ(v, uv(vt, 1));
            ++vt;
        } else if (kind == "f") {
            for (int k = 0; k < 3; ++k) {
                std::string corner;
                words >> corner;
                const std::string index = std::to_string(m.faces()(f, k) + 1);
                EXPECT_EQ(corner, index + "/" + index);
            }
            ++f;
        }
    }
    EXPECT_EQ(vt, m.num_vertices());
    EXPECT_EQ(f, m.num_faces());

    const Mesh back = read_mesh(path);
    EXPECT_TRUE(bit_identical(back.positions(), m.positions()));
    EXPECT_EQ(back.faces(), m.faces());
}

TEST(IoRoundTrip, bad_uv_is_rejected_before_anything_is_written) {
    const Mesh m = icosphere(0);
    const std::string path = test::temp_dir() + "/uv.obj";
    MatrixXd wrong(m.num_vertices() - 1, 2);
    wrong.setZero();
    EXPECT_THROW(write_mesh(m, path, &wrong), InvalidInputException);
    MatrixXd nan = MatrixXd::Zero(m.num_vertices(), 2);
    nan(3, 1) = std::nan("");
    EXPECT_THROW(write_mesh(m, path, &nan), InvalidInputException);
    EXPECT_FALSE(fs::exists(path));
}

TEST(IoDispatch, extensions_are_case_insensitive_and_unknown_ones_are_named) {
    const std::string dir = test::temp_dir();
    const Mesh m = icosphere(0);
    write_mesh(m, dir + "/upper.OFF");
    write_mesh(m, dir + "/mixed.Ply");
    EXPECT_EQ(file_contents(dir + "/upper.OFF").substr(0, 4), "OFF\n");
    EXPECT_EQ(read_mesh(dir + "/upper.OFF").faces(), m.faces());
    EXPECT_EQ(read_mesh(dir + "/mixed.Ply").faces(), m.faces());

    try {
        write_mesh(m, dir + "/mesh.xyz");
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "write_mesh: unknown file extension \".xyz\""));
        EXPECT_TRUE(io_contains(e.what(), "mesh.xyz"));
    }
    EXPECT_FALSE(fs::exists(dir + "/mesh.xyz"));

    try {
        read_mesh(dir + "/mesh.xyz");
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "read_mesh: unknown file extension \".xyz\""));
    }
    try {
        read_mesh(dir + "/no_extension");
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "no file extension"));
        EXPECT_TRUE(io_contains(e.what(), "no_extension"));
    }
}

TEST(IoDispatch, missing_files_and_directories_are_reported_with_the_system_error) {
    const std::string dir = test::temp_dir();
    const std::string missing = dir + "/x.off";
    try {
        read_mesh(missing);
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_EQ(std::string(e.what()),
                  "read_mesh: cannot open \"" + missing + "\": No such file or directory");
    }
    fs::create_directory(dir + "/folder.obj");
    try {
        read_mesh(dir + "/folder.obj");
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "folder.obj\" is a directory, not a regular file"))
            << e.what();
    }
    EXPECT_THROW(read_obj(missing), IOException);
}

TEST(IoDispatch, a_mesh_the_mesh_constructor_rejects_is_an_io_error_naming_file_and_face) {
    // Face 1 repeats vertex 2 in every format.
    const std::string off = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 2 3 2\n";
    std::string message = read_error("degenerate.off", off);
    EXPECT_TRUE(io_contains(message, "degenerate.off:8:"));
    EXPECT_TRUE(io_contains(message, "face 1 is degenerate (repeats vertex 2)"));

    message = read_error("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 3\n");
    EXPECT_TRUE(io_contains(message, "degenerate.obj:5:"));
    EXPECT_TRUE(io_contains(message, "face 1 is degenerate"));

    message = read_error("degenerate.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                         "float y\nproperty float z\nelement face 2\nproperty list uchar int "
                         "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 0 1\n");
    EXPECT_TRUE(io_contains(message, "degenerate.ply:14: face 1: is degenerate"));
}

// ---------------------------------------------------------------------------------------------
// OFF

TEST(IoOff, comments_blank_lines_and_counts_on_the_header_line) {
    const Mesh a = read_text("comments.off",
                             "# leading comment\n\n   \nOFF # trailing comment\n# between\n\n"
                             "4 2 0 # counts\n0 0 0\n# inside the vertices\n1 0 0   # x axis\n"
                             "\n0 1 0\n0 0 1\n3 0 1 2 # first face\n\n3 0 2 3\n# the end\n");
    MatrixXd V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    EXPECT_TRUE(bit_identical(a.positions(), V));
    EXPECT_EQ(a.faces(), faces({{0, 1, 2}, {0, 2, 3}}));

    const Mesh b =
        read_text("sameline.off", "OFF 4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3");
    EXPECT_TRUE(bit_identical(b.positions(), V));
    EXPECT_EQ(b.faces(), a.faces());

    // Windows line ends, no edge count, no keyword (optional in geomview's spec).
    const Mesh c = read_text("crlf.off",
                             "4 2\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 1 2\r\n"
                             "3 0 2 3\r\n");
    EXPECT_EQ(c.faces(), a.faces());
}

TEST(IoOff, colour_normal_and_texture_variants_ignore_the_extra_values) {
    const std::string positions[] = {"0 0 0", "1 0 0", "1 1 0", "0 1 0", "2 0.5 1"};
    const struct {
        const char* header;
        const char* extra;  // appended to every vertex line
    } variants[] = {{"OFF", ""},
                    {"COFF", " 255 0 0 255"},
                    {"NOFF", " 0 0 1"},
                    {"CNOFF", " 0 0 1 0.5 0.5 0.5 1"},
                    {"STOFF", " 0.25 0.75"},
                    {"STCNOFF", " 0.25 0.75 1 0 0 1 0 0 1"}};
    for (const auto& v : variants) {
        SCOPED_TRACE(v.header);
        std::string text = std::string(v.header) + "\n5 2 0\n";
        for (const auto& p : positions)
            text += p + v.extra + "\n";
        // A quad and a pentagon-free triangle, each with a face colour after its indices.
        text += "4 0 1 2 3 255 0 0\n3 1 4 2 0.1 0.2 0.3 1\n";
        const Mesh m = read_text(std::string(v.header) + ".off", text);
        ASSERT_EQ(m.num_vertices(), 5);
        EXPECT_EQ(m.positions().row(4), Eigen::RowVector3d(2, 0.5, 1));
        EXPECT_EQ(m.faces(), faces({{0, 1, 2}, {0, 2, 3}, {1, 4, 2}}));
    }
}

TEST(IoOff, polygons_are_fan_triangulated) {
    std::string text = "OFF\n7 2 0\n";
    for (int i = 0; i < 7; ++i)
        text += std::to_string(i) + " " + std::to_string(i * i) + " 0\n";
    text += "5 0 1 2 3 4\n4 6 5 4 3\n";
    const Mesh m = read_text("fan.off", text);
    EXPECT_EQ(m.faces(), faces({{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {6, 5, 4}, {6, 4, 3}}));
}

TEST(IoOff, malformed_files_name_file_line_and_what_was_expected) {
    const std::string three = "0 0 0\n1 0 0\n0 1 0\n";
    const struct {
        const char* name;
        std::string text;
        std::vector<std::string> expected;
    } cases[] = {
        {"coord.off",
         "OFF\n3 1 0\n0 0 0\n1.0 abc\n0 1 0\n3 0 1 2\n",
         {"read_off: ", "coord.off:4: expected 3 vertex coordinates, got \"1.0 abc\""}},
        {"short_vertex.off",
         "OFF\n3 1 0\n0 0 0\n1 0 # only two\n0 1 0\n3 0 1 2\n",
         {"short_vertex.off:4: expected 3 vertex coordinates, got \"1 0\""}},
        {"range.off",
         "OFF\n3 1 0\n" + three + "3 0 1 120\n",
         {"range.off:6: face refers to vertex 120 but the file has 3 vertices"}},
        {"negative_index.off",
         "OFF\n3 1 0\n" + three + "3 0 -1 2\n",
         {"negative_index.off:6: face refers to vertex -1"}},
        {"truncated.off",
         [] {
             std::string t = "OFF\n100 10 0\n";
             for (int i = 0; i < 57; ++i)
                 t += "0 0 " + std::to_string(i) + "\n";
             return t;
         }(),
         {"truncated.off:59: expected 100 vertices, file ends after 57"}},
        {"truncated_faces.off",
         "OFF\n3 4 0\n" + three + "3 0 1 2\n",
         {"truncated_faces.off:6: expected 4 faces, file ends after 1"}},
        {"negative.off", "OFF\n-3 1 0\n", {"negative.off:2: negative number of vertices \"-3\""}},
        {"negative_faces.off", "OFF 3 -1 0\n", {"negative_faces.off:1: negative number of faces"}},
        {"two.off",
         "OFF\n3 1 0\n" + three + "2 0 1\n",
         {"two.off:6: face 0 has 2 vertices, expected at least 3"}},
        {"few_indices.off",
         "OFF\n3 1 0\n" + three + "4 0 1 2\n",
         {"few_indices.off:6: expected 4 vertex indices, got \"4 0 1 2\""}},
        {"bad_index.off",
         "OFF\n3 1 0\n" + three + "3 0 1 x\n",
         {"bad_index.off:6: expected 3 vertex indices"}},
        {"nan.off",
         "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n",
         {"nan.off:4: vertex 1 has a non-finite coordinate \"nan\""}},
        {"inf.off",
         "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n",
         {"inf.off:5: vertex 2 has a non-finite coordinate \"-inf\""}},
        {"overflow.off",
         "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n",
         {"overflow.off:4: expected 3 vertex coordinates"}},
        {"empty.off", "", {"empty.off: expected an OFF header, the file is empty"}},
        {"comments_only.off", "# nothing\n\n", {"comments_only.off:2: expected an OFF header"}},
        {"not_off.off", "PLY\n3 1 0\n", {"not_off.off:1: expected an OFF header, got \"PLY\""}},
        {"no_counts.off", "OFF\n", {"no_counts.off:1: expected the vertex and face counts"}},
        {"one_count.off", "OFF\n3\n", {"one_count.off:2: expected the vertex, face and edge"}},
        {"bad_count.off", "OFF\n3 x 0\n", {"bad_count.off:2: expected the number of faces"}},
        {"four_d.off", "4OFF\n1 0 0\n0 0 0 0\n", {"four_d.off:1: only 3-dimensional OFF"}},
        {"binary.off", "OFF BINARY\n", {"binary.off:1: binary OFF is not supported"}},
        {"huge.off",
         "OFF\n2000000000 2000000000 0\n0 0 0\n",
         {"huge.off:3: expected 2000000000 vertices, file ends after 1"}},
        {"too_many.off", "OFF\n99999999999 1 0\n", {"too_many.off:2: too many vertices"}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string message = read_error(c.name, c.text);
        for (const std::string& part : c.expected)
            EXPECT_TRUE(io_contains(message, part));
    }
}

TEST(IoOff, stream_reader_names_the_given_name) {
    std::istringstream in("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    try {
        read_off(in, "from_memory.off");
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "read_off: from_memory.off:6: face refers to vertex 7"));
    }
}

// ---------------------------------------------------------------------------------------------
// OBJ

TEST(IoObj, keeps_vertex_order_and_isolated_vertices_and_fans_polygons) {
    const Mesh m = read_text("shapes.obj",
                             "# comment\nmtllib missing.mtl\no first\n"
                             "v 0 0 0\nv 1 0 0\nv 1 1 0   # trailing comment\nv 0 1 0\n"
                             "v 9 9 9\n"              // isolated
                             "v +0.5 .5 2e0 1 0 0\n"  // with a colour
                             "vt 0 0\nvn 0 0 1\n"
                             "usemtl nothing\nf 1/1/1 2/1/1 3/1/1 4/1/1\n"
                             "g second\n\tf 2//1 6//1 3//1\n"
                             "f -1 -6 -3\n");
    MatrixXd V(6, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 9, 9, 9, 0.5, 0.5, 2;
    EXPECT_TRUE(bit_identical(m.positions(), V));
    EXPECT_EQ(m.faces(), faces({{0, 1, 2}, {0, 2, 3}, {1, 5, 2}, {5, 0, 3}}));
    EXPECT_EQ(m.topology().isolated_vertices, (std::vector<int>{4}));
}

TEST(IoObj, a_point_cloud_is_read_but_an_empty_file_is_an_error) {
    const Mesh points = read_text("points.obj", "v 1 2 3\nv 4 5 6\n");
    EXPECT_EQ(points.num_vertices(), 2);
    EXPECT_EQ(points.num_faces(), 0);
    EXPECT_TRUE(io_contains(read_error("empty.obj", ""), "read_obj: "));
    EXPECT_TRUE(io_contains(read_error("empty.obj", ""), "empty.obj: no vertices"));
    EXPECT_TRUE(io_contains(read_error("prose.obj", "this is not\nan obj file\n"), "no vertices"));
}

TEST(IoObj, malformed_files_name_file_and_line) {
    const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const struct {
        const char* name;
        std::string text;
        std::vector<std::string> expected;
    } cases[] = {
        {"garbage.obj",
         "v 0 0 0\nv 1 abc 2\nv 0 1 0\nf 1 2 3\n",
         {"read_obj: ", "garbage.obj:2: expected 3 vertex coordinates, got \"1 abc 2\""}},
        {"two_coordinates.obj",
         "v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n",
         {"two_coordinates.obj:3: expected 3 vertex coordinates, got \"0 1\""}},
        {"trailing_garbage.obj",
         three + "v 1 2 3 x\n",
         {"trailing_garbage.obj:4: unexpected \"x\" after the vertex coordinates"}},
        {"nan.obj", "v 0 nan 0\n", {"nan.obj:1: vertex 0 has a non-finite coordinate \"nan\""}},
        {"range.obj",
         "# header\n" + three + "f 1 2 9\n",
         {"range.obj:5: face refers to vertex 9 but the file has 3 vertices"}},
        {"relative.obj",
         three + "f -1 -2 -4\n",
         {"relative.obj:4: face refers to a vertex before the first"}},
        {"two.obj", three + "f 1 2\n", {"two.obj:4: face 0 has 2 vertices, expected at least 3"}},
        // Faces in several groups and materials still map back to their lines.
        {"groups.obj",
         three + "g a\nf 1 2 3\ng b\nusemtl m\nf 1 2 3\no c\nf 3 2 7\n",
         {"groups.obj:10: face refers to vertex 7 but the file has 3 vertices"}},
        // Index 0 is not valid OBJ: refused with its line, before any narrowing.
        {"zero.obj", three + "f 0 1 2\n", {"read_obj: ", "zero.obj:4: ", "not a vertex index"}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string message = read_error(c.name, c.text);
        for (const std::string& part : c.expected)
            EXPECT_TRUE(io_contains(message, part));
    }
}

// ---------------------------------------------------------------------------------------------
// PLY

TEST(IoPly, ascii_with_extra_properties_elements_and_comments) {
    const std::string text =
        "ply\r\nformat ascii 1.0\ncomment hello\nobj_info made by hand\n"
        "element vertex 5\nproperty float32 x\nproperty float y\nproperty int8 red\n"
        "property double z\nproperty list uchar int neighbours\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
        "element face 2\nproperty uchar flags\nproperty list uint8 int32 vertex_index\n"
        "property list uchar float texcoord\n"
        "element material 1\nproperty list uchar char name\n"
        "end_header\n"
        "0 0 -1 0 2 1 2\n1 0 5 0 0\n1 1 5 0 1 7\n0 1 5 0 0\n0.5 0.5 5 2 0\n"
        "0 1\n\n"  // the edge, then a blank line
        "1 4 0 1 2 3 0\n0 3 1 2 4 6 0.5 0.5 0.5 0.5 0.5 0.5\n"
        "3 97 98 99\n";
    const Mesh m = read_text("extras.ply", text);
    EXPECT_TRUE(bit_identical(m.positions(), ply_expected_V()));
    EXPECT_EQ(m.faces(), ply_expected_F());
}

TEST(IoPly, binary_little_and_big_endian_with_extra_properties_and_elements) {
    for (const bool big : {false, true}) {
        SCOPED_TRACE(big ? "big endian" : "little endian");
        const Mesh m = read_text(big ? "big.ply" : "little.ply", binary_ply(big));
        EXPECT_TRUE(bit_identical(m.positions(), ply_expected_V()));
        EXPECT_EQ(m.faces(), ply_expected_F());
    }
}

TEST(IoPly, malformed_files_name_file_element_and_index) {
    const std::string header3 =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    // Binary with the header promising 20 vertices and the body holding 17 and a half.
    std::string truncated =
        "ply\nformat binary_little_endian 1.0\nelement vertex 20\nproperty float x\n"
        "property float y\nproperty float z\nend_header\n";
    for (int i = 0; i < 17 * 3 + 2; ++i)
        put(truncated, float(i));
    std::string huge =
        "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\n"
        "property double y\nproperty double z\nelement face 2000000000\n"
        "property list uint uint vertex_indices\nend_header\n";
    for (int i = 0; i < 3; ++i)
        put(huge, 1.0);
    std::string long_list =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\n"
        "property list uint int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i)
        put(long_list, float(i));
    put(long_list, std::uint32_t{4000000000u});
    put(long_list, std::int32_t{0});

    const struct {
        const char* name;
        std::string text;
        std::vector<std::string> expected;
    } cases[] = {
        {"b9.ply", truncated, {"read_ply: ", "/b9.ply: vertex 17: unexpected end of file"}},
        {"huge.ply", huge, {"huge.ply: vertex 1: unexpected end of file"}},
        {"long_list.ply", long_list, {"long_list.ply: face 0: list of 4000000000 vertices"}},
        {"number.ply",
         header3 + "0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n",
         {"number.ply:11: vertex 1: expected a number, got \"abc\""}},
        {"few.ply", header3 + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", {"few.ply:11: vertex 1: too few"}},
        {"extra.ply",
         header3 + "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n",
         {"extra.ply:11: vertex 1: unexpected extra values in \"1 0 0 7\""}},
        {"range.ply",
         header3 + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
         {"range.ply:13: face 0: refers to vertex 9 but the file has 3 vertices"}},
        {"two.ply",
         header3 + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
         {"two.ply:13: face 0: has 2 vertices, expected at least 3"}},
        {"ascii_eof.ply",
         header3 + "0 0 0\n1 0 0\n",
         {"ascii_eof.ply:11: vertex 2: unexpected end"}},
        {"nan.ply",
         header3 + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n",
         {"nan.ply:12: vertex 2: non-finite coordinate"}},
        {"no_end.ply",
         "ply\nformat ascii 1.0\nelement vertex 0\n",
         {"no_end.ply:3: the header has no end_header line"}},
        {"not_ply.ply", "OFF\n", {"not_ply.ply:1: expected \"ply\", got \"OFF\""}},
        {"format.ply",
         "ply\nformat binary_middle_endian 1.0\nend_header\n",
         {"format.ply:2: unknown format \"binary_middle_endian\""}},
        {"no_format.ply", "ply\nelement vertex 0\nend_header\n", {"no_format.ply:3: the header"}},
        {"no_z.ply",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "end_header\n0 0\n",
         {"no_z.ply: vertex element has no property z"}},
        {"no_vertex.ply",
         "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
         "end_header\n",
         {"no_vertex.ply: no vertex element"}},
        {"type.ply",
         "ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\nend_header\n",
         {"type.ply:4: expected \"property <type> <name>\""}},
        {"float_count.ply",
         "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nelement face 0\n"
         "property list float int vertex_indices\nend_header\n",
         {"float_count.ply:6: list vertex_indices has a non-integer count type"}},
        {"negative.ply",
         "ply\nformat ascii 1.0\nelement vertex -5\nend_header\n",
         {"negative.ply:3: element vertex has a negative count"}},
        {"orphan.ply",
         "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
         {"orphan.ply:3: property before the first element"}},
        {"keyword.ply",
         "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n",
         {"keyword.ply: no vertex element; note: 1 header line without a PLY keyword read as a "
          "comment (first: line 3 \"elemnt vertex 1\")"}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string message = read_error(c.name, c.text);
        for (const std::string& part : c.expected)
            EXPECT_TRUE(io_contains(message, part));
    }
}

// ---------------------------------------------------------------------------------------------
// STL

TEST(IoStl, binary_and_ascii_cubes_give_the_same_welded_mesh) {
    const Mesh cube_mesh = cube(1, 2.0);  // corners at +-1, two triangles per side
    ASSERT_EQ(cube_mesh.num_vertices(), 8);
    ASSERT_EQ(cube_mesh.num_faces(), 12);
    const Mesh binary = read_text("cube_binary.stl", binary_stl(cube_mesh));
    const Mesh ascii = read_text("cube_ascii.stl", ascii_stl(cube_mesh));
    EXPECT_EQ(binary.num_vertices(), 8);
    EXPECT_EQ(binary.num_faces(), 12);
    EXPECT_TRUE(bit_identical(binary.positions(), ascii.positions()));
    EXPECT_EQ(binary.faces(), ascii.faces());
    EXPECT_EQ(binary.euler_characteristic(), 2);
    EXPECT_TRUE(binary.topology().boundary_loops.empty());

    // Welded in order of first appearance: vertex ids are the order the corners first show up,
    // and every triangle has the original corners.
    std::vector<int> first_seen;
    for (int f = 0; f < 12; ++f) {
        for (int c = 0; c < 3; ++c) {
            const int v = cube_mesh.faces()(f, c);
            if (std::find(first_seen.begin(), first_seen.end(), v) == first_seen.end()) {
                first_seen.push_back(v);
            }
            EXPECT_EQ(binary.positions().row(binary.faces()(f, c)), cube_mesh.positions().row(v));
        }
    }
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(binary.positions().row(i), cube_mesh.positions().row(first_seen[i]));
    }
}

TEST(IoStl, ascii_keywords_are_case_insensitive_and_negative_zero_welds_with_zero) {
    const Mesh m = read_text("upper.stl",
                             "SOLID upper\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\n"
                             "VERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\n"
                             "facet normal 0 0 1 outer loop vertex 1 0 0 vertex 1 1 0 "
                             "vertex -0 1 -0 endloop endfacet\nENDSOLID upper\n");
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.faces(), faces({{0, 1, 2}, {1, 3, 2}}));
}

TEST(IoStl, malformed_files_name_file_and_line_or_triangle) {
    const Mesh tetra(MatrixXd::Identity(4, 3), faces({{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}));
    const std::string binary = binary_stl(tetra);  // 84 + 4 * 50 = 284 bytes
    std::string nan_binary = binary;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan_binary[84 + 50 * 2 + 12 + 4], &nan, 4);
    std::string degenerate_binary = binary;
    std::memcpy(&degenerate_binary[84 + 50 + 12 + 12], &degenerate_binary[84 + 50 + 12], 12);
    const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
    const struct {
        const char* name;
        std::string text;
        std::vector<std::string> expected;
    } cases[] = {
        {"truncated.stl",
         binary.substr(0, binary.size() - 10),
         {"read_stl: ", "truncated.stl: not ascii STL",
          "says 4 triangles, which take 284 bytes, but "
          "the file has 274 bytes"}},
        {"nan.stl", nan_binary, {"read_stl: ", "nan.stl: triangle 2: non-finite coordinate"}},
        {"degenerate.stl",
         degenerate_binary.substr(0, 80) + std::string("\x01\0\0\0", 4) +
             degenerate_binary.substr(84 + 50, 50),
         {"degenerate.stl: every facet is degenerate (1 facet"}},
        {"tiny.stl", "abc", {"tiny.stl: not ascii STL", "too short for binary STL (3 bytes"}},
        {"coordinate.stl",
         "solid s\n" + facet + "vertex 0 abc 0\nendloop\nendfacet\nendsolid s\n",
         {"coordinate.stl:6: expected a vertex coordinate, got \"abc\""}},
        {"no_endloop.stl",
         "solid s\n" + facet + "vertex 0 1 0\nendfacet\nendsolid s\n",
         {"no_endloop.stl:7: expected \"vertex\" or \"endloop\", got \"endfacet\""}},
        {"two_corners.stl",
         "solid s\n" + facet + "endloop\nendfacet\nendsolid s\n",
         {"two_corners.stl:6: facet 0 has 2 vertices, expected at least 3"}},
        {"no_endsolid.stl",
         "solid s\n" + facet + "vertex 0 1 0\nendloop\nendfacet\n",
         {"no_endsolid.stl:8: expected \"facet\" or \"endsolid\", the file ends"}},
        {"keyword.stl",
         "solid s\nfacet normal 0 0 1\nouter lop\n",
         {"keyword.stl:3: expected \"loop\", got \"lop\""}},
        {"degenerate_ascii.stl",
         "solid s\n" + facet + "vertex 1 0 0\nendloop\nendfacet\nendsolid s\n",
         {"degenerate_ascii.stl: every facet is degenerate (1 facet"}},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string message = read_error(c.name, c.text);
        for (const std::string& part : c.expected)
            EXPECT_TRUE(io_contains(message, part));
    }
}

// ---------------------------------------------------------------------------------------------
// Real meshes from Debian's libcgal-demo

namespace {

// The vertex and face counts of an OFF file's header (CGAL's files: "OFF" then "nv nf ne").
std::pair<int, int> off_header_counts(const std::string& path) {
    std::istringstream in(file_contents(path));
    std::string keyword;
    int nv = -1, nf = -1;
    in >> keyword >> nv >> nf;
    return {nv, nf};
}

}  // namespace

TEST(IoCgal, homer_off_has_the_counts_of_its_header) {
    const std::string path = test::cgal_mesh_path("homer.off");
    const auto [nv, nf] = off_header_counts(path);
    EXPECT_EQ(nv, 4930);
    const Mesh m = read_mesh(path);
    EXPECT_EQ(m.num_vertices(), nv);
    EXPECT_EQ(m.num_faces(), nf);  // all triangles
    EXPECT_EQ(m.positions().row(0), Eigen::RowVector3d(-0.260854, 0.071182, 0.127547));
    EXPECT_TRUE(m.topology().is_manifold());
    EXPECT_TRUE(m.topology().boundary_loops.empty());
    EXPECT_EQ(m.euler_characteristic(), 2);
}

TEST(IoCgal, armadillo_and_a_mesh_with_holes) {
    const std::string armadillo = test::cgal_mesh_path("armadillo.off");
    const auto [nv, nf] = off_header_counts(armadillo);
    const Mesh a = read_mesh(armadillo);
    EXPECT_EQ(a.num_vertices(), nv);
    EXPECT_EQ(a.num_faces(), nf);

    const std::string holes = test::cgal_mesh_path("elephant-with-holes.off");
    const Mesh e = read_mesh(holes);
    EXPECT_EQ(e.num_vertices(), off_header_counts(holes).first);
    EXPECT_EQ(e.num_faces(), off_header_counts(holes).second);
    EXPECT_GE(e.topology().boundary_loops.size(), 2u);
}

TEST(IoCgal, quad_and_coloured_off_files) {
    const Mesh quads = read_mesh(test::cgal_mesh_path("cube_quad.off"));  // 8 vertices, 6 quads
    EXPECT_EQ(quads.num_vertices(), 8);
    EXPECT_EQ(quads.num_faces(), 12);
    EXPECT_EQ(quads.euler_characteristic(), 2);
    const Mesh coloured = read_mesh(test::cgal_mesh_path("mesh_with_colors.off"));  // COFF
    EXPECT_EQ(coloured.num_vertices(), 8);
}

TEST(IoCgal, pig_stl_is_binary_and_welds_into_one_component) {
    const std::string path = test::cgal_mesh_path("pig.stl");
    const Mesh m = read_mesh(path);
    const auto size = static_cast<int>(fs::file_size(path));
    EXPECT_EQ(m.num_faces(), (size - 84) / 50);
    EXPECT_EQ(m.num_faces(), 16848);
    // Welded: 8642 vertices rather than 3 per triangle. The pig is not closed (it has holes and
    // non-manifold spots), but it is one piece and uses every vertex.
    EXPECT_EQ(m.num_vertices(), 8642);
    EXPECT_EQ(m.topology().num_components, 1);
    EXPECT_TRUE(m.topology().isolated_vertices.empty());
    EXPECT_FALSE(m.topology().boundary_loops.empty());
}

TEST(IoCgal, sphere_stl_welds_to_the_vertices_of_sphere_off) {
    const Mesh stl = read_mesh(test::cgal_mesh_path("sphere.stl"));
    const Mesh off = read_mesh(test::cgal_mesh_path("sphere.off"));
    EXPECT_EQ(stl.num_vertices(), off.num_vertices());
    EXPECT_EQ(stl.num_faces(), off.num_faces());
    EXPECT_EQ(stl.euler_characteristic(), 2);
    EXPECT_TRUE(stl.topology().is_manifold());
    // Same positions (STL stores floats), in a different order: STL has no vertex ids.
    const auto float_rows = [](const Mesh& m) {
        std::set<std::array<float, 3>> rows;
        for (int i = 0; i < m.num_vertices(); ++i) {
            rows.insert({float(m.positions()(i, 0)), float(m.positions()(i, 1)),
                         float(m.positions()(i, 2))});
        }
        return rows;
    };
    EXPECT_EQ(float_rows(stl), float_rows(off));
}

TEST(IoCgal, sphere_ply_and_the_b9_point_cloud) {
    const Mesh sphere = read_mesh(test::cgal_mesh_path("sphere.ply"));
    EXPECT_EQ(sphere.num_vertices(), 162);
    EXPECT_EQ(sphere.num_faces(), 320);
    EXPECT_EQ(sphere.euler_characteristic(), 2);
    EXPECT_TRUE(sphere.topology().boundary_loops.empty());
    EXPECT_EQ(sphere.positions().row(0), Eigen::RowVector3d(0, 0.5, 0));

    const Mesh b9 = read_mesh(test::cgal_mesh_path("b9.ply"));  // "element face 0"
    EXPECT_EQ(b9.num_vertices(), 22300);
    EXPECT_EQ(b9.num_faces(), 0);
    // Ascii values are read as the text says, not rounded to the declared float.
    EXPECT_EQ(b9.positions().row(1), Eigen::RowVector3d(45.25, 52.8281, -10.723));
}

TEST(IoCgal, every_cgal_mesh_reads_or_fails_with_an_io_error_naming_it) {
    const fs::path dir = fs::path(test::cgal_mesh_path("homer.off")).parent_path();
    int read = 0, failed = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string path = entry.path().string();
        SCOPED_TRACE(path);
        try {
            const Mesh m = read_mesh(path);
            EXPECT_GT(m.num_vertices(), 0);
            ++read;
        } catch (const IOException& e) {
            EXPECT_TRUE(io_contains(e.what(), entry.path().filename().string()));
            ++failed;
        }
    }
    // Debian 12's libcgal-demo has 143 meshes and none repeats a vertex in a face, so all read.
    EXPECT_GT(read, 120);
    EXPECT_EQ(failed, 0);
}

// ---------------------------------------------------------------------------------------------
// Robustness: every prefix and many corruptions of valid files read or fail cleanly.

TEST(IoRobustness, truncated_and_corrupted_files_never_crash) {
    const Mesh m = icosphere(0);
    std::ostringstream off, obj, ply;
    write_off(m, off);
    write_obj(m, obj);
    write_ply(m, ply);
    const struct {
        const char* name;
        std::string data;
    } files[] = {{"r.off", off.str()},
                 {"r.obj", obj.str()},
                 {"r.ply", ply.str()},
                 {"r_binary.ply", binary_ply(false)},
                 {"r_big.ply", binary_ply(true)},
                 {"r_binary.stl", binary_stl(m)},
                 {"r_ascii.stl", ascii_stl(m)}};
    std::mt19937 random(7);
    int errors = 0;
    for (const auto& f : files) {
        SCOPED_TRACE(f.name);
        std::vector<std::string> variants;
        for (std::size_t n = 0; n < f.data.size(); n += 1 + f.data.size() / 300) {
            variants.push_back(f.data.substr(0, n));
        }
        for (int i = 0; i < 300; ++i) {
            std::string corrupted = f.data;
            for (int k = 0; k < 3; ++k) {
                corrupted[random() % corrupted.size()] = static_cast<char>(random() % 256);
            }
            variants.push_back(corrupted);
        }
        const bool is_obj = fs::path(f.name).extension() == ".obj";
        for (const std::string& data : variants) {
            try {
                // From memory where the format allows it (files are slow on a busy disk).
                std::istringstream in(data);
                const std::string ext = fs::path(f.name).extension().string();
                const Mesh back = is_obj          ? read_text(f.name, data)
                                  : ext == ".off" ? read_off(in, f.name)
                                  : ext == ".ply" ? read_ply(in, f.name)
                                                  : read_stl(in, f.name);
                EXPECT_LE(back.num_vertices(), static_cast<int>(data.size()));
            } catch (const IOException& e) {
                ++errors;
                EXPECT_TRUE(io_contains(e.what(), f.name));
            }
        }
    }
    EXPECT_GT(errors, 1000);
}

// ---------------------------------------------------------------------------------------------
// Atomic writes

TEST(IoAtomicWrite, writes_and_replaces_keeping_permissions_and_no_temporaries) {
    const std::string dir = test::temp_dir();
    const std::string path = dir + "/file.txt";
    write_file_atomically(path, "first");
    EXPECT_EQ(file_contents(path), "first");
    ::chmod(path.c_str(), 0640);
    write_file_atomically(path, "second, longer");
    EXPECT_EQ(file_contents(path), "second, longer");
    struct stat st;
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0640u);
    write_file_atomically(path, "");
    EXPECT_EQ(file_contents(path), "");
    EXPECT_EQ(directory_entries(dir), (std::vector<std::string>{"file.txt"}));
}

TEST(IoAtomicWrite, a_missing_directory_throws_and_leaves_nothing) {
    const std::string dir = test::temp_dir();
    const std::string path = dir + "/missing/mesh.off";
    try {
        write_mesh(icosphere(0), path);
        ADD_FAILURE() << "no exception";
    } catch (const IOException& e) {
        EXPECT_TRUE(io_contains(e.what(), "write_file_atomically: cannot write \"" + path + "\""));
        EXPECT_TRUE(io_contains(e.what(), "No such file or directory"));
    }
    EXPECT_TRUE(directory_entries(dir).empty());
}

TEST(IoAtomicWrite, a_failing_write_keeps_the_old_file) {
    const std::string dir = test::temp_dir();
    const std::string path = dir + "/mesh.off";
    write_mesh(icosphere(0), path);
    const std::string old_contents = file_contents(path);

    // Make write(2) fail part-way with EFBIG: limit the file size this process may write (this
    // works as root too, unlike a read-only directory) and ignore the SIGXFSZ it raises.
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto saved_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string error;
    try {
        write_mesh(icosphere(4), path);  // about 200 kB
    } catch (const IOException& e) {
        error = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, saved_handler);

    EXPECT_TRUE(io_contains(error, "write_file_atomically: cannot write \"" + path + "\""));
    EXPECT_TRUE(io_contains(error, "File too large"));
    EXPECT_EQ(file_contents(path), old_contents);
    EXPECT_EQ(directory_entries(dir), (std::vector<std::string>{"mesh.off"}));
}

TEST(IoAtomicWrite, a_directory_in_the_way_throws_and_leaves_no_temporary) {
    const std::string dir = test::temp_dir();
    fs::create_directory(dir + "/taken.off");
    EXPECT_THROW(write_mesh(icosphere(0), dir + "/taken.off"), IOException);
    EXPECT_EQ(directory_entries(dir), (std::vector<std::string>{"taken.off"}));
}
