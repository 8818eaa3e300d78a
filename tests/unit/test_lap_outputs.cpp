// `lap`'s outputs never replace its inputs or each other, flags that do nothing in their
// combination are refused, and -spectral's default count fits the mesh.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
namespace fs = std::filesystem;

namespace {

using test::lap_cli;
using test::LapRun;

bool lap_outputs_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Everything in `dir`: each entry's kind (a link's target) and each regular file's bytes.
std::map<std::string, std::string> snapshot(const std::string& dir) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        const std::string name = entry.path().lexically_relative(dir).string();
        if (entry.is_symlink())
            files[name] = "link to " + fs::read_symlink(entry.path()).string();
        else if (entry.is_regular_file())
            files[name] = "file " + read_bytes(entry.path());
        else
            files[name] = "other";
    }
    return files;
}

// A folder with a mesh, a function, a texture and uvs: the inputs of the cases.
struct Inputs {
    std::string dir = test::temp_dir();
    std::string mesh = dir + "/m.off";
    std::string function = dir + "/f.txt";
    std::string texture = dir + "/t.png";
    std::string uv = dir + "/uv.txt";

    Inputs() {
        const Mesh m = icosphere(1);
        write_mesh(m, mesh);
        std::ofstream f(function), u(uv);
        for (int v = 0; v < m.num_vertices(); ++v) {
            f << (v == 0 ? "0" : v == 5 ? "1" : "nan") << "\n";
            u << 0.01 * v << " " << 0.02 * v << "\n";
        }
        std::ofstream(texture, std::ios::binary) << std::string("\x89PNG\r\n\x1a\n-not-read-", 18);
    }
};

// Runs `lap` and expects a refusal whose message holds every one of `words`, with every file
// of `dir` as it was.
void expect_refused(const std::string& dir, const std::vector<std::string>& args,
                    const std::vector<std::string>& words) {
    const auto before = snapshot(dir);
    const LapRun r = lap_cli(args);
    std::string line;
    for (const auto& a : args)
        line += " " + a;
    EXPECT_NE(r.code, 0) << line;
    for (const std::string& w : words)
        EXPECT_TRUE(lap_outputs_contains(r.err, w))
            << "missing '" << w << "' in: " << r.err << line;
    EXPECT_EQ(snapshot(dir), before) << line;
}

}  // namespace

// ---- outputs that are inputs ---------------------------------------------------------------

TEST(LapOutputs, an_output_onto_the_input_function_is_refused_by_path_symlink_and_hard_link) {
    const Inputs in;
    const std::string out = in.dir + "/g.txt";
    expect_refused(
        in.dir,
        {in.mesh, "-batch", "-input_function", in.function, "-output_function", in.function},
        {"-output_function", "-input_function", "is the input function", in.function});
    // The same file under another name of the same folder.
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-input_function", in.function, "-output_function",
                    in.dir + "/./f.txt"},
                   {"-output_function", "-input_function", in.dir + "/./f.txt"});
    fs::create_symlink("f.txt", in.dir + "/link.txt");
    expect_refused(
        in.dir,
        {in.mesh, "-batch", "-input_function", in.function, "-output_function",
         in.dir + "/link.txt"},
        {"-output_function", "-input_function", in.dir + "/link.txt", "is the input function"});
    fs::create_hard_link(in.function, in.dir + "/hard.txt");
    expect_refused(
        in.dir,
        {in.mesh, "-batch", "-input_function", in.function, "-output_function",
         in.dir + "/hard.txt"},
        {"-output_function", "-input_function", in.dir + "/hard.txt", "is the input function"});
    // The link given as the input and the file as the output: the same file too.
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-input_function", in.dir + "/link.txt", "-output_function",
                    in.function},
                   {"-output_function", "-input_function", in.function});
    // Another file is written as before.
    const LapRun ok =
        lap_cli({in.mesh, "-batch", "-input_function", in.function, "-output_function", out});
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_TRUE(fs::exists(out));
}

TEST(LapOutputs, curvature_parameterize_and_image_onto_an_input_are_refused) {
    const Inputs in;
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-input_function", in.function, "-output_function",
                    in.dir + "/g.txt", "-curvature", in.function},
                   {"-curvature", "-input_function", "is the input function", in.function});
    fs::create_hard_link(in.uv, in.dir + "/uv_hard.txt");
    for (const std::string& uv_out : {in.uv, in.dir + "/uv_hard.txt"}) {
        expect_refused(in.dir,
                       {in.mesh, "-batch", "-parameterize", uv_out, "-textureMapping", in.texture,
                        in.uv, "-output_image", in.dir + "/out.png"},
                       {"-parameterize", "-textureMapping", "is the texture coordinates", uv_out});
    }
    fs::create_symlink(in.texture, in.dir + "/t_link.png");
    for (const std::string& image : {in.texture, in.dir + "/t_link.png"}) {
        expect_refused(in.dir,
                       {in.mesh, "-textureMapping", in.texture, in.uv, "-output_image", image},
                       {"-output_image", "-textureMapping", "is the texture image", image});
    }
    // The mesh itself, through a hard link and a symbolic link (from another folder).
    fs::create_hard_link(in.mesh, in.dir + "/m_hard.off");
    fs::create_directory(in.dir + "/sub");
    fs::create_symlink("../m.off", in.dir + "/sub/m.off");
    for (const std::string& mesh_out : {in.dir + "/m_hard.off", in.dir + "/sub/m.off"}) {
        expect_refused(in.dir, {in.mesh, "-batch", "-output_mesh", mesh_out},
                       {"-output_mesh", "-input_mesh", "is the input mesh", mesh_out});
        expect_refused(in.dir, {in.mesh, "-batch", "-spectral_filter", "3", mesh_out},
                       {"-spectral_filter", "is the input mesh", mesh_out});
    }
}

// ---- two outputs to one file ---------------------------------------------------------------

TEST(LapOutputs, two_outputs_to_one_file_are_refused_whether_it_exists_or_not) {
    const Inputs in;
    const std::string c = in.dir + "/c.txt";
    // Not there yet: the same path (also spelled otherwise).
    expect_refused(in.dir, {in.mesh, "-batch", "-curvature", c, "-curvature_naive", c},
                   {"-curvature", "-curvature_naive", "are one file", c});
    expect_refused(
        in.dir, {in.mesh, "-batch", "-curvature", c, "-curvature_naive", in.dir + "/sub/../c.txt"},
        {"-curvature", "-curvature_naive", "are one file"});
    EXPECT_FALSE(fs::exists(c));
    // There already (a file of the user's), and through a hard link.
    std::ofstream(c) << "the user's\n";
    fs::create_hard_link(c, in.dir + "/c_hard.txt");
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-curvature", c, "-curvature_naive", in.dir + "/c_hard.txt"},
                   {"-curvature", "-curvature_naive", "are one file", in.dir + "/c_hard.txt"});
    const std::string o = in.dir + "/o.off";
    expect_refused(in.dir, {in.mesh, "-batch", "-output_mesh", o, "-curvature", o},
                   {"-output_mesh", "-curvature", "are one file", o});
    // -spectral's and -dump_matrices' files count too.
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-spectral", in.dir + "/s", "-eigs", "4", "-curvature",
                    in.dir + "/svalues.txt"},
                   {"-spectral", "-curvature", "are one file", in.dir + "/svalues.txt"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-anchor", "0", "0", "0", "1", "-dump_matrices",
                    in.dir + "/dump", "-curvature", in.dir + "/dump/L.mtx"},
                   {"-dump_matrices", "-curvature", "are one file"});
    EXPECT_FALSE(fs::exists(in.dir + "/dump"));
    // Different files: written.
    const LapRun ok =
        lap_cli({in.mesh, "-batch", "-curvature", c, "-curvature_naive", in.dir + "/n.txt"});
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(read_bytes(c), "the user's\n");
}

// ---- flags that do nothing -------------------------------------------------------------------

TEST(LapFlags, deformation_options_the_method_does_not_read_are_refused) {
    const Inputs in;
    const std::string out = in.dir + "/o.off";
    const std::vector<std::string> base = {
        in.mesh, "-batch", "-output_mesh", out, "-anchor", "0", "0", "0", "1"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = base;
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    expect_refused(in.dir, with({"-tolerance", "1e-3"}),
                   {"-tolerance needs -method arap", "-method laplacian does not read it"});
    expect_refused(in.dir, with({"-iterations", "5", "-method", "bilaplacian"}),
                   {"-iterations needs -method arap", "-method bilaplacian does not read it"});
    expect_refused(in.dir, with({"-hard", "-method", "arap"}),
                   {"-hard needs -method laplacian without -roi", "-method arap"});
    expect_refused(in.dir, with({"-hard", "-roi", "0", "0.5"}),
                   {"-hard needs -method laplacian without -roi", "-method laplacian -roi"});
    expect_refused(in.dir, with({"-hard", "-anchor_weight", "5"}),
                   {"-anchor_weight needs", "-method laplacian -hard does not read it"});
    expect_refused(in.dir, with({"-method", "arap", "-roi", "0", "0.5", "-roi_handle_boundary"}),
                   {"-roi_handle_boundary needs -method laplacian -roi"});
    // What they read: accepted.
    for (const auto& extra : std::vector<std::vector<std::string>>{
             {"-method", "arap", "-iterations", "3", "-tolerance", "0"},
             {"-hard"},
             {"-method", "laplacian", "-anchor_weight", "5"},
             {"-roi", "0", "0.7", "-roi_handle_boundary", "-anchor_weight", "50"}}) {
        const LapRun r = lap_cli(with(extra));
        EXPECT_EQ(r.code, 0) << extra[0] << ": " << r.err;
    }
}

TEST(LapFlags, flags_of_a_step_that_does_not_run_are_refused) {
    const Inputs in;
    const std::string m = in.dir + "/o.off";
    expect_refused(in.dir, {in.mesh, "-batch", "-output_mesh", m, "-seed", "3"},
                   {"-seed", "needs -membrane"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-output_mesh", m, "-membrane", "-seed", "3", "-anchor", "0",
                    "0", "0", "1", "-anchor", "5", "1", "0", "0"},
                   {"-seed", "without -anchor or -roi"});
    const std::vector<std::string> membrane = {
        in.mesh, "-batch", "-output_mesh", m,   "-membrane", "-anchor", "0", "0",
        "0",     "1",      "-anchor",      "5", "1",         "0",       "0"};
    auto plus = [](std::vector<std::string> args, std::vector<std::string> extra) {
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    expect_refused(in.dir, plus(membrane, {"-hard"}),
                   {"-hard is an option of the deformation", "does nothing with -membrane"});
    expect_refused(in.dir, plus(membrane, {"-method", "arap"}),
                   {"-method is an option of the deformation", "does nothing with -membrane"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-parameterize", in.dir + "/p.txt", "-anchor", "0", "0", "0",
                    "0", "-method", "arap"},
                   {"-method", "does nothing with -parameterize"});
    expect_refused(
        in.dir,
        {in.mesh, "-batch", "-curvature", in.dir + "/c.txt", "-method", "arap", "-tolerance", "0"},
        {"-method is an option of the deformation", "none is asked for"});
    expect_refused(
        in.dir, {in.mesh, "-batch", "-curvature", in.dir + "/c.txt", "-param_boundary", "circle"},
        {"-param_boundary needs -parameterize"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-curvature", in.dir + "/c.txt", "-param_method", "lscm"},
                   {"-param_method needs -parameterize"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-parameterize", in.dir + "/p.txt", "-param_method", "lscm",
                    "-param_boundary", "circle"},
                   {"-param_boundary", "needs -param_method harmonic", "lscm does not read it"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-input_function", in.function, "-output_function",
                    in.dir + "/g.txt", "-anchor", "0", "0", "0", "1"},
                   {"-anchor does nothing with -input_function"});
    expect_refused(in.dir, {in.mesh, "-batch", "-input_function", in.function, "-output_mesh", m},
                   {"-input_function needs -output_function or -output_image"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-input_function", in.function, "-output_function",
                    in.dir + "/g.txt", "-drawReds"},
                   {"-drawReds", "-output_image"});
    expect_refused(
        in.dir,
        {in.mesh, "-batch", "-curvature", in.dir + "/c.txt", "-textureMapping", in.texture, in.uv},
        {"-textureMapping needs -output_image"});
    expect_refused(in.dir, {in.mesh, "-batch", "-output_mesh", m, "-umbrella", "-cotangent"},
                   {"-umbrella and -cotangent exclude each other"});
    // Without -batch lap opens the editor, which writes none of these.
    expect_refused(in.dir, {in.mesh, "-output_mesh", m, "-anchor", "0", "0", "0", "1"},
                   {"-output_mesh writes its file with -batch"});
    // The seed's membrane over sampled vertices with its seed, and over anchors: accepted.
    EXPECT_EQ(lap_cli({in.mesh, "-batch", "-output_mesh", m, "-membrane", "-seed", "3"}).code, 0);
    const LapRun anchored = lap_cli(membrane);
    EXPECT_EQ(anchored.code, 0) << anchored.err;
    const LapRun harmonic = lap_cli({in.mesh, "-batch", "-parameterize", in.dir + "/p.txt",
                                     "-param_method", "harmonic", "-param_boundary", "circle"});
    EXPECT_EQ(harmonic.code, 0) << harmonic.err;
}

TEST(LapFlags, a_second_input_mesh_or_a_repeated_flag_is_refused) {
    const Inputs in;
    const std::string other = in.dir + "/other.off";
    write_mesh(icosphere(0), other);
    const std::string c = in.dir + "/c.txt";
    expect_refused(in.dir,
                   {"-batch", "-input_mesh", in.mesh, "-input_mesh", other, "-curvature", c},
                   {"-input_mesh: the input mesh is already " + in.mesh});
    expect_refused(in.dir, {in.mesh, "-batch", "-input_mesh", other, "-curvature", c},
                   {"-input_mesh: the input mesh is already " + in.mesh});
    expect_refused(in.dir, {"-batch", "-input_mesh", in.mesh, other, "-curvature", c},
                   {"unexpected argument '" + other + "'"});
    expect_refused(in.dir, {in.mesh, "-batch", "-curvature", c, "-curvature", in.dir + "/d.txt"},
                   {"-curvature is given twice"});
    expect_refused(in.dir,
                   {in.mesh, "-batch", "-parameterize", c, "parameterize", in.dir + "/d.txt"},
                   {"parameterize is given twice"});
    // -anchor adds anchors.
    const LapRun two = lap_cli({in.mesh, "-batch", "-output_mesh", in.dir + "/o.off", "-anchor",
                                "0", "0", "0", "1", "-anchor", "5", "1", "0", "0"});
    EXPECT_EQ(two.code, 0) << two.err;
}

// ---- -spectral's default count --------------------------------------------------------------

TEST(LapFlags, spectral_on_a_small_mesh_computes_every_pair_unless_eigs_asks_for_more) {
    const std::string dir = test::temp_dir();
    const Mesh small = icosphere(0);  // 12 vertices
    ASSERT_LT(small.num_vertices(), 100);
    write_mesh(small, dir + "/s.off");
    const LapRun r = lap_cli({dir + "/s.off", "-batch", "-spectral", dir + "/sp"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::ifstream values(dir + "/spvalues.txt");
    int lines = 0;
    for (std::string line; std::getline(values, line);)
        ++lines;
    EXPECT_EQ(lines, small.num_vertices());
    const LapRun filter =
        lap_cli({dir + "/s.off", "-batch", "-spectral_filter", "12", dir + "/f.off"});
    ASSERT_EQ(filter.code, 0) << filter.err;
    EXPECT_LT((read_mesh(dir + "/f.off").positions() - small.positions()).cwiseAbs().maxCoeff(),
              1e-9);
    // An -eigs beyond the mesh is the user's: the message names it.
    const LapRun more = lap_cli({dir + "/s.off", "-batch", "-spectral", dir + "/x", "-eigs", "13"});
    EXPECT_EQ(more.code, 1);
    EXPECT_TRUE(lap_outputs_contains(more.err, "-eigs 13 is more than the mesh's 12 vertices"))
        << more.err;
    EXPECT_FALSE(fs::exists(dir + "/xvalues.txt"));
    // -spectral_filter computes its K pairs: an -eigs beside it alone would do nothing.
    const LapRun filter_eigs =
        lap_cli({dir + "/s.off", "-batch", "-spectral_filter", "3", dir + "/g.off", "-eigs", "5"});
    EXPECT_EQ(filter_eigs.code, 1);
    EXPECT_TRUE(lap_outputs_contains(filter_eigs.err, "-eigs needs -spectral")) << filter_eigs.err;
    EXPECT_FALSE(fs::exists(dir + "/g.off"));
}
