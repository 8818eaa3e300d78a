#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "app/lap/lap_batch.h"
#include "app/lap/lap_options.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"
#include "engine/geometry/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using namespace lapedit::lap;

namespace {

struct LapRun {
    int code;
    std::string out, err;
};

LapRun lap_cli(const std::vector<std::string>& args) {
    std::ostringstream out, err;
    const int code = lap_main(args, out, err);
    return {code, out.str(), err.str()};
}

std::string parse_error(const std::vector<std::string>& args) {
    try {
        parse_lap_options(args);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(LapOptions, parses_the_seed_command_lines) {
    const LapOptions o = parse_lap_options(
        {"-batch", "-input_mesh", "cheetah.off", "-output_mesh", "out.off", "-anchor", "0", "0",
         "0", "0", "-anchor", "542", "1.02685", "3.40965", "-1e-005", "-v", "-umbrella"});
    EXPECT_TRUE(o.batch);
    EXPECT_TRUE(o.verbose);
    EXPECT_TRUE(o.umbrella);
    EXPECT_EQ(o.input_mesh, "cheetah.off");
    ASSERT_EQ(o.anchors.size(), 2u);
    EXPECT_EQ(o.anchors[1].vertex, 542);
    EXPECT_DOUBLE_EQ(o.anchors[1].z, -1e-5);

    const LapOptions p = parse_lap_options({"bird.off", "-input_function", "f.txt", "-noInterp",
                                            "-drawReds", "parameterize", "uv.txt"});
    EXPECT_EQ(p.input_mesh, "bird.off");
    EXPECT_TRUE(p.no_interp && p.draw_reds);
    EXPECT_EQ(p.parameterize, "uv.txt");
    EXPECT_FALSE(p.batch);
}

TEST(LapOptions, names_the_flag_and_what_it_expects) {
    EXPECT_NE(
        parse_error({"-anchor", "1", "2"}).find("-anchor expects 4 values (vertexID x y z), got 2"),
        std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1", "2", "x", "3"}).find("'x' is not a finite number"),
              std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1.5", "2", "2", "3"}).find("'1.5' is not an integer"),
              std::string::npos);
    EXPECT_NE(parse_error({"-output_mesh", "-v"}).find("-output_mesh expects 1 value"),
              std::string::npos);
    EXPECT_NE(parse_error({"-frobnicate"}).find("unknown option -frobnicate"), std::string::npos);
    EXPECT_NE(parse_error({"-anchor_weight", "0"}).find("must be positive"), std::string::npos);
    EXPECT_NE(parse_error({"-method", "fem"}).find("expected laplacian|bilaplacian|arap"),
              std::string::npos);
    EXPECT_NE(parse_error({"a.off", "b.off"}).find("unexpected argument 'b.off'"),
              std::string::npos);
    EXPECT_NE(parse_error({"-anchor", "1", "nan", "0", "0"}).find("not a finite number"),
              std::string::npos);
}

TEST(LapBatch, reconstructs_translated_with_one_anchor_and_deforms_with_several) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(3);
    write_mesh(mesh, dir + "/in.off");
    const LapRun one = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh",
                                dir + "/out.off", "-anchor", "0", "1", "2", "3"});
    ASSERT_EQ(one.code, 0) << one.err;
    const Mesh out = read_mesh(dir + "/out.off");
    const Eigen::RowVector3d shift = Eigen::RowVector3d(1, 2, 3) - mesh.positions().row(0);
    EXPECT_LT((out.positions() - (mesh.positions().rowwise() + shift)).cwiseAbs().maxCoeff(),
              1e-9 * mesh.bounding_box_diagonal());

    const LapRun many =
        lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh", dir + "/deformed.off",
                 "-anchor", "0", "0", "0", "1.5", "-anchor", "3", "0", "0", "-1", "-v"});
    ASSERT_EQ(many.code, 0) << many.err;
    EXPECT_NE(many.out.find("solve"), std::string::npos) << many.out;
    const Mesh deformed = read_mesh(dir + "/deformed.off");
    EXPECT_EQ(deformed.positions().row(0), Eigen::RowVector3d(0, 0, 1.5));
    EXPECT_GT((deformed.positions() - mesh.positions()).norm(), 0.1);
}

TEST(LapBatch, a_wrong_anchor_id_fails_cleanly_and_writes_nothing) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(1), dir + "/in.off");
    const LapRun r = lap_cli({"-batch", "-input_mesh", dir + "/in.off", "-output_mesh",
                              dir + "/out.off", "-anchor", "999", "0", "0", "0"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("vertex id 999 is out of range"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.off"));
}

TEST(LapBatch, unreadable_mesh_and_missing_values_fail_with_messages) {
    const std::string dir = test::temp_dir();
    const LapRun missing =
        lap_cli({"-batch", "-input_mesh", dir + "/nope.off", "-output_mesh", dir + "/out.off"});
    EXPECT_EQ(missing.code, 1);
    EXPECT_NE(missing.err.find("nope.off"), std::string::npos) << missing.err;
    const LapRun usage = lap_cli({"-batch", "-input_mesh"});
    EXPECT_EQ(usage.code, 2);
    EXPECT_NE(usage.err.find("-input_mesh expects 1 value"), std::string::npos) << usage.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.off"));
}
