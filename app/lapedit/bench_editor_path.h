#pragma once

//! \file The bench's editor-path rows: a method driven as the person drives it, through the
//! Editor and its SolveService (headless), not through the kernels. The bench's anchors (20
//! fixed, then 6 handles) are added one by one, each timed to its committed result; then one
//! handle is dragged (previews, then the commit at release), then a handle group (the top 4 %
//! along the longest axis, none of it anchored) is added and dragged the same way. A preview's
//! time runs from the move to its SolveService result landing in the Editor (poll); a commit's
//! and an addition's from the command to its result (finish), as `lapedit replay` times them.

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_timing.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/solve_path.h"

namespace lapedit {

struct SizeFigures;
struct BenchContext;

//! The byte limit of one incremental drag preview on `vertices` vertices moving
//! `moved_columns` basis columns, at the machine's read bandwidth: the moved columns read
//! (8 bytes a vertex each), the positions read and written (24 + 24), the normals (the
//! positions read again, the normals written: 24 + 24) and the upload's float copies of both
//! (12 + 12), 8·m + 120 bytes a vertex.
double editor_frame_limit_seconds(int vertices, int moved_columns, const BenchContext& ctx);

//! One drag through the Editor: its moves' latencies and the commit at release.
struct EditorDragFigures {
    int moves = 0;
    int moved_columns = 0;  //!< basis columns a preview moves: 1 a handle, 4 a group
    //! What answered the drag's previews and its commit (the SolveService's counts).
    SolvePathCounts paths;
    double preview = kNotMeasured;      //!< median, move to landed preview
    double preview_max = kNotMeasured;  //!< the slowest preview
    double commit = kNotMeasured;       //!< the release's command to its committed result
    double previews_per_second() const { return 1.0 / preview; }
};

//! One method's editor-path figures at one size (seconds).
struct EditorPathFigures {
    int vertices = 0;
    std::vector<double> additions;   //!< each anchor addition, in order (fixed, then handles)
    SolvePathCounts addition_paths;  //!< what answered the additions (structures and solves)
    EditorDragFigures handle, group;
    double group_add = kNotMeasured;  //!< add_group of the region to its committed result
    int group_vertices = 0;
    int prepares = 0;  //!< factorizations the SolveService made (cache misses)
    //! The first anchor's references, in the same run: the analysis the SolveService makes
    //! when the mesh opens (SolveService::open; the first anchor above is added after it), the
    //! first anchor's preparation and solve with nothing kept (today's direct path) and with the
    //! analysis at open kept (medians of 3, alternated), and the
    //! alternative not taken: the factorization of a placeholder anchor's structure at open,
    //! then the first anchor as its correction (PreparedSolver::adopt and a solve), which
    //! gives other bits than the direct path. Least squares only (the others: unmeasured).
    double open_analysis = kNotMeasured;
    double first_anchor_direct = kNotMeasured;         //!< median of kReferenceRuns
    double first_anchor_kept_analysis = kNotMeasured;  //!< the same with the analysis kept
    double placeholder_factorization = kNotMeasured;
    double first_anchor_from_placeholder = kNotMeasured;
    //! The commits (handle, group) against a fresh Editor that runs the same commands without
    //! the previews (what `lapedit replay` gives): 1 bitwise equal, 0 not, -1 not checked.
    int commits_equal_replay = -1;

    double first_anchor() const { return additions.empty() ? kNotMeasured : additions.front(); }
    //! A full prepare to weigh the later anchors against: the direct first anchor where it was
    //! measured (least squares), else the first addition.
    double full_prepare() const {
        return std::isfinite(first_anchor_direct) ? first_anchor_direct : first_anchor();
    }
    //! The additions after the first: their sum and the slowest.
    double later_anchors_sum() const;
    double later_anchors_max() const;
};

//! What measure_editor_path does besides the measurement.
struct EditorPathOptions {
    int moves = 40;             //!< moves per drag
    bool check_replay = false;  //!< runs the commands again in a fresh Editor (doubles the time)
};

//! The settings that select `def` without a region of interest (the family, `hard`).
//! \throw InvalidInputException when no settings select it (a method that needs a region).
DeformSettings editor_path_settings(const EditingMethodDef& def);

//! The rows of `def` on `mesh` with the bench's controls `c`.
//! \throw SolverException naming the command when the Editor reports a failure or a preview
//! never lands.
EditorPathFigures measure_editor_path(const EditingMethodDef& def, const Mesh& mesh,
                                      const Controls& c, const EditorPathOptions& options = {});

//! The editor-path rows of the table (markdown, a column per size), one block per method; the
//! linear methods' previews beside their frame limit (editor_frame_limit_seconds) and the
//! kernel rows' sweep limit where the run has it.
void print_editor_path_rows(std::ostream& out, const std::vector<SizeFigures>& sizes,
                            const BenchContext& ctx);

//! One size's editor-path figures as JSON: an object per method, under the table's name.
nlohmann::json editor_path_json(const SizeFigures& s, const BenchContext& ctx);

}  // namespace lapedit
