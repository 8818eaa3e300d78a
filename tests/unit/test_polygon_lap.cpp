// Polygon meshes through the front ends: `lap -batch` on a quad patch gives its quads back, the
// `-polygons` option, the STL note, the settings row, and the quad bar demo session replayed.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/edit/deform_options.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using test::lap_cli;
using test::LapRun;

bool polygon_lap_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// The example: a 3 by 3 vertex patch of 4 quads.
const char* const kQuadPatch =
    "OFF\n9 4 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n2 2 0\n"
    "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n4 4 5 8 7\n";

TEST(PolygonLap, a_deformed_quad_patch_comes_back_with_its_quads) {
    const std::string in = test::write_temp_file("quad.off", kQuadPatch);
    const std::string dir = std::filesystem::path(in).parent_path().string();
    const Mesh input = read_mesh(in);
    for (const char* ext : {".off", ".obj", ".ply"}) {
        SCOPED_TRACE(ext);
        const std::string out = dir + "/out" + ext;
        const LapRun r = lap_cli({"-batch",  "-input_mesh", in,        "-output_mesh",
                                  out,       "-anchor",     "0",       "0",
                                  "0",       "0",           "-anchor", "8",
                                  "2",       "2",           "1",       "-anchor",
                                  "2",       "2",           "0",       "0",
                                  "-anchor", "6",           "0",       "2",
                                  "0"});
        ASSERT_EQ(r.code, 0) << r.err;
        const Mesh back = read_mesh(out);
        ASSERT_TRUE(back.has_polygons());
        EXPECT_EQ(lapedit::test::face_corner_lists(back), lapedit::test::face_corner_lists(input));
        EXPECT_GT(back.positions()(4, 2), 0.05);  // the middle rose with the lifted corner
    }
}

TEST(PolygonLap, the_polygons_option_and_the_stl_note) {
    const std::string in = test::write_temp_file("quad.off", kQuadPatch);
    const std::string dir = std::filesystem::path(in).parent_path().string();
    const auto run = [&](const std::string& polygons, const std::string& out) {
        return lap_cli({"-batch", "-input_mesh", in, "-output_mesh", out, "-polygons", polygons,
                        "-anchor", "0", "0", "0", "0", "-anchor", "8", "2", "2", "1"});
    };
    const LapRun p = run("polygon", dir + "/p.off"), f = run("fan", dir + "/f.off");
    ASSERT_EQ(p.code, 0) << p.err;
    ASSERT_EQ(f.code, 0) << f.err;
    EXPECT_NE(read_mesh(dir + "/p.off").positions(), read_mesh(dir + "/f.off").positions());
    EXPECT_NE(run("square", dir + "/x.off").code, 0);

    const LapRun s = run("polygon", dir + "/p.stl");
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_TRUE(
        polygon_lap_contains(s.out,
                             "STL holds triangles only; the 4 polygons are written as their 8 "
                             "fan triangles"))
        << s.out;
}

TEST(PolygonLap, the_settings_row) {
    DeformSettings s;
    EXPECT_EQ(s.polygons, PolygonOperator::Polygon);
    const auto j = settings_to_json(s);
    EXPECT_EQ(j.at("polygons"), "polygon");
    auto k = j;
    k["polygons"] = "fan";
    EXPECT_EQ(settings_from_json(k).polygons, PolygonOperator::Fan);
    k["polygons"] = "quads";
    EXPECT_THROW(settings_from_json(k), InvalidInputException);
}

TEST(PolygonLap, the_quad_bar_demo_session_saves_its_quads) {
    const std::string dir = test::temp_dir() + "/replay";
    const std::string session = test::source_path("assets/sessions/quad_bar_arap.json");
    const std::string command = "env -u DISPLAY " + std::string(LAPEDIT_BIN_DIR) +
                                "/lapedit replay " + session + " --out " + dir +
                                " --screenshots none > " + dir + ".log 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::string final_off;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        if (entry.path().filename() == "final.off")
            final_off = entry.path().string();
    }
    ASSERT_FALSE(final_off.empty());
    const Mesh bent = read_mesh(final_off);
    const Mesh rest = read_mesh(test::source_path("assets/meshes/quad_bar.off"));
    ASSERT_TRUE(bent.has_polygons());
    EXPECT_EQ(bent.num_polygons(), 200);
    EXPECT_EQ(lapedit::test::face_corner_lists(bent), lapedit::test::face_corner_lists(rest));
    EXPECT_EQ(lapedit::test::face_corner_lists(rest),
              lapedit::test::face_corner_lists(quad_bar(24)));
    // The handle went where the session put it.
    EXPECT_NEAR((bent.positions().row(201) - Eigen::RowVector3d(1.5, 0.5, 3.5)).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace lapedit
