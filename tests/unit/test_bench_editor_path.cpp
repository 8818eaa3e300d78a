// The bench's editor-path rows (app/lapedit/bench_editor_path.h) on a small generated bar:
// every method the bench measures gets its anchor additions, its two drags and their commits,
// all positive, and the commits are the bits a fresh Editor gives for the same commands
// without the previews (replay). No timing is asserted beyond "measured" (docs/testing.md).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "app/lapedit/bench_editor_path.h"
#include "app/lapedit/bench_figures.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"

namespace lapedit {
namespace {

// The methods the bench measures (bench_methods.cpp, benchmarked_methods): those the settings
// select without a region of interest.
std::vector<const EditingMethodDef*> methods_without_roi() {
    std::vector<const EditingMethodDef*> out;
    for (const EditingMethodDef& def : editing_methods()) {
        if (def.method != EditingMethod::Roi)
            out.push_back(&def);
    }
    return out;
}

bool positive(double v) {
    return std::isfinite(v) && v > 0;
}

TEST(BenchEditorPath, every_method_gets_positive_figures_and_commits_equal_to_replay) {
    const Mesh mesh = bar(40);
    const Controls c = make_controls(mesh);
    EditorPathOptions options;
    options.moves = 6;
    options.check_replay = true;
    SizeFigures size;
    size.label = "bar";
    size.vertices = mesh.num_vertices();
    for (const EditingMethodDef* def : methods_without_roi()) {
        SCOPED_TRACE(to_string(def->method));
        const EditorPathFigures f = measure_editor_path(*def, mesh, c, options);
        ASSERT_EQ(f.additions.size(), c.fixed.size() + c.handles.size());
        for (const double t : f.additions)
            EXPECT_TRUE(positive(t));
        EXPECT_TRUE(positive(f.first_anchor()));
        EXPECT_TRUE(positive(f.later_anchors_sum()));
        EXPECT_LE(f.later_anchors_max(), f.later_anchors_sum());
        EXPECT_GT(f.group_vertices, 0);
        EXPECT_TRUE(positive(f.group_add));
        for (const EditorDragFigures* d : {&f.handle, &f.group}) {
            EXPECT_EQ(d->moves, options.moves);
            EXPECT_TRUE(positive(d->preview));
            EXPECT_LE(d->preview, d->preview_max);
            EXPECT_TRUE(positive(d->previews_per_second()));
            EXPECT_TRUE(positive(d->commit));
        }
        EXPECT_GE(f.prepares, 1);
        EXPECT_EQ(f.commits_equal_replay, 1);
        // The first anchor's references: least squares only (the analysis at open).
        const bool ls = def->method == EditingMethod::LeastSquares;
        for (const double v : {f.open_analysis, f.first_anchor_direct, f.first_anchor_kept_analysis,
                               f.placeholder_factorization, f.first_anchor_from_placeholder})
            EXPECT_EQ(positive(v), ls);
        // Every addition and every preview is counted by what answered it.
        int structures = 0;
        for (const int k : f.addition_paths.commit_structure)
            structures += k;
        EXPECT_EQ(structures, int(f.additions.size()));
        EXPECT_EQ(f.addition_paths.commits(StructurePath::Prepared), 1);
        for (const EditorDragFigures* d : {&f.handle, &f.group}) {
            int previews = 0;
            for (const int k : d->paths.preview)
                previews += k;
            EXPECT_EQ(previews, options.moves);
            EXPECT_EQ(d->paths.previews(SolvePath::Sweep), 0);
            // The linear methods' previews add the moved columns to the last frame; the
            // commit is the full product.
            if (def->method != EditingMethod::Arap) {
                EXPECT_EQ(d->paths.previews(SolvePath::Incremental), options.moves);
                EXPECT_EQ(d->paths.commits(SolvePath::Basis), 1);
            }
        }
        size.editor_path.emplace_back(def->method, f);
    }

    // The table has the five rows of each method, the linear ones' limits and least squares'
    // first anchor references, every cell filled; the JSON an object each.
    std::ostringstream table;
    BenchContext ctx;
    ctx.bandwidth_gbs = 10;
    int linear = 0;
    for (const auto& [method, f] : size.editor_path) {
        if (method != EditingMethod::Arap) {
            size.linear.emplace_back(method, LinearFigures{}).second.limit = 1e-3;
            linear += 1;
        }
    }
    print_editor_path_rows(table, {size}, ctx);
    const std::string text = table.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
              5 * long(size.editor_path.size()) + linear + 1);
    EXPECT_EQ(text.find("–"), std::string::npos) << text;
    const nlohmann::json j = editor_path_json(size, ctx);
    for (const auto& [method, f] : size.editor_path) {
        const nlohmann::json& m = j.at(to_string(method));
        EXPECT_GT(m.at("first_anchor_s").get<double>(), 0.0);
        EXPECT_EQ(m.at("first_anchor_direct_s").is_number(), method == EditingMethod::LeastSquares);
        EXPECT_GT(m.at("handle_drag").at("previews_per_second").get<double>(), 0.0);
        EXPECT_GT(m.at("group_drag").at("commit_s").get<double>(), 0.0);
        EXPECT_TRUE(m.at("commits_equal_replay").get<bool>());
    }
}

TEST(BenchEditorPath, settings_select_each_method_and_refuse_roi) {
    for (const EditingMethodDef* def : methods_without_roi()) {
        const DeformSettings s = editor_path_settings(*def);
        EXPECT_EQ(resolve_editing_method(s, false), def->method);
    }
    EXPECT_THROW(editor_path_settings(editing_method(EditingMethod::Roi)), InvalidInputException);
}

}  // namespace
}  // namespace lapedit
