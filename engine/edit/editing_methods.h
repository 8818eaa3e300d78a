#pragma once

//! \file One definition per editing method: its name, the options it reads (by DeformOptionId,
//! with the method's defaults; ranges, structure or value: engine/edit/deform_options.h) and its
//! precompute/solve. `lap`'s deformation step, the session's validation, the panels and the
//! SolveService's deformers all read this table, so the same settings run the same code in
//! every front end.
//!
//! Adding a method: its algorithm file in engine/geometry (precompute/solve), one value of
//! EditingMethod below and one entry in editing_methods.cpp (its options and its PreparedSolver
//! adapter). A new family the person picks by name (the session's "method") is one more value of
//! DeformationMethod (document.h) and one row of method_families(). Every front end and the
//! equivalence test (tests/unit/test_method_registry.cpp) pick it up from the table.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/edit/deform_options.h"
#include "engine/edit/document.h"
#include "engine/edit/solve_path.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! The algorithm that runs. "laplacian" resolves to LeastSquares, Hard (with `hard`) or Roi
//! (with a region of interest); see resolve_editing_method.
enum class EditingMethod { LeastSquares, Hard, Roi, Bilaplacian, Arap };
const NameTable<EditingMethod>& editing_method_names();
const char* to_string(EditingMethod method);

//! What a solve reads besides the targets: changing it needs no new precompute.
struct SolveValues {
    int iterations = DeformSettings{}.iterations;   //!< ARAP: at most this many
    double tolerance = DeformSettings{}.tolerance;  //!< ARAP: relative energy decrease to stop
    //! Hears the iterations of an iterative method and cancels it (null: none); not a value
    //! of the problem, so it never changes a result.
    Progress* progress = nullptr;
};

//! Exactly what a method's precompute reads: equal keys share a factorization. Fields the
//! method does not read keep their defaults (make_structure_key), so changing them (anchor
//! kinds under ARAP, ARAP iterations, the anchor weight under ARAP) prepares nothing.
//! The options' fields (weights, anchor_weight, handle_as_boundary) are StructureOptions'
//! (deform_options.h), written by the option table's rows.
struct StructureKey : StructureOptions {
    EditingMethod method = EditingMethod::LeastSquares;
    std::vector<int> anchors;  //!< anchored vertex ids, in anchor order
    std::vector<int> roi;      //!< Roi, Bilaplacian, Arap: ascending; empty = whole mesh
    //! The id of a shape applied as the rest pose (deformers.h, RestPoses); empty = the mesh's
    //! own positions. Every method reads the rest positions.
    std::string rest;
    //! The linear methods' handle basis (engine/edit/basis_frames.h, basis_blocks): one entry
    //! per anchor, -1 a fixed anchor (folded into the basis's offset), else the id of the block
    //! that moves it: an id of its own is a single handle (1 column), an id shared by a handle
    //! group's vertices an affine region (4 columns, however many vertices). Empty: every anchor
    //! a single handle (`lap`, and every key whose anchors are all single handles, so both give
    //! the same bits). Not read by the factorization: keys that differ only here share it
    //! (same_factorization), and the SolveService rebuilds only the basis (PreparedSolver::adopt).
    std::vector<int> anchor_blocks;

    bool operator==(const StructureKey& other) const = default;
};

//! True when `a` and `b` differ at most in what a prepared structure can change without a new
//! factorization (anchor_blocks).
bool same_factorization(const StructureKey& a, const StructureKey& b);

//! True when `a` and `b` differ at most in their anchors and basis blocks: a prepared
//! structure may serve the other by a correction of its factorization (PreparedSolver::adopt).
bool same_system(const StructureKey& a, const StructureKey& b);

struct StructureKeyHash {
    size_t operator()(const StructureKey& key) const;
};

//! One prepared solver (one constraint structure): solve() maps targets to positions.
class PreparedSolver {
public:
    virtual ~PreparedSolver() = default;
    //! #V by 3 positions for #targets by 3 targets (in anchor order). May keep state (ARAP's
    //! warm start from the previous solve); a non-null `initial` (#V by 3) restarts from it
    //! instead, which is how a commit gives the same result however many previews ran before.
    virtual MatrixXd solve(const MatrixXd& targets, const MatrixXd* initial,
                           const SolveValues& values) = 0;
    //! A drag preview: the same problem within a frame's budget, warm-started from the previous
    //! solve (ARAP runs fewer iterations; the commit at the release converges). Default: solve.
    virtual MatrixXd solve_preview(const MatrixXd& targets, const SolveValues& values) {
        return solve(targets, nullptr, values);
    }
    //! Per-iteration energies of the last solve, if the method has them (ARAP).
    virtual std::vector<double> last_energies() const { return {}; }
    //! A relative residual of the last solve (NaN when the method has none).
    virtual double last_residual() const { return std::numeric_limits<double>::quiet_NaN(); }
    //! What answered the last solve or preview.
    virtual SolvePath last_path() const { return SolvePath::None; }
    //! Memory this prepared structure holds (factors, basis functions), in bytes: what the
    //! SolveService's cache is bounded by.
    virtual std::int64_t bytes() const { return 0; }
    //! Makes this structure serve `key`, which same_system() says differs at most in its
    //! anchors and basis blocks. Same anchors (same_factorization): the linear methods rebuild
    //! their handle basis for key.anchor_blocks (one multi-column solve). Other anchors: least
    //! squares, hard, bi-Laplacian and ARAP change them by a low-rank correction of the
    //! factorization (min_quad_with_fixed_change_known, least_squares_editing_change_anchors;
    //! one solve per changed anchor, no factorization), up to kMaxChangedAnchors anchors changed
    //! since the factorization. False if it cannot; it is unchanged then (a precompute follows).
    virtual bool adopt(const StructureKey& key) { return false; }
    //! Anchors changed since the factorization (the correction's touched rows), -1 for a
    //! solver that changes none: how near adopt() is to kMaxChangedAnchors.
    virtual int changed_anchors() const { return -1; }
};

//! One option a method reads: its row of deform_options() and the method's default.
struct MethodOption {
    DeformOptionId id;
    const char* name;  //!< the row's: the session's settings key (and set_* argument)
    //! true: part of the StructureKey (changing it prepares again); false: a SolveValues value.
    bool structural;
    //! Numbers: the method's default and the accepted range (the row's; min exclusive when
    //! `above_min`). Choices and flags (weights, handle_as_boundary) have NaN here.
    double default_value = std::numeric_limits<double>::quiet_NaN();
    double min = std::numeric_limits<double>::quiet_NaN();
    double max = std::numeric_limits<double>::quiet_NaN();
    bool above_min = false;
};

//! The method reads option `id` (default: the setting's default in DeformSettings{}, or NaN
//! for an option without a number, or `method_default` when given).
MethodOption reads(DeformOptionId id,
                   double method_default = std::numeric_limits<double>::quiet_NaN());

//! One editing method.
struct EditingMethodDef {
    EditingMethod method;
    DeformationMethod family;  //!< the "method" setting that selects it
    const char* summary;       //!< one line, for usage texts and tooltips
    std::vector<MethodOption> options;
    //! Precompute for a key of this method (ids, ROI and options already checked by
    //! prepare_editing). \throw as the algorithm's precompute.
    std::unique_ptr<PreparedSolver> (*prepare)(const Mesh& rest, const StructureKey& key);

    //! The option `id`, or null if the method does not read it.
    const MethodOption* option(DeformOptionId id) const;
};

//! Every method, in EditingMethod order.
const std::vector<EditingMethodDef>& editing_methods();
//! \throw InvalidInputException naming the method if it has no entry (never for a built one:
//! tests/unit/test_method_registry.cpp checks every value).
const EditingMethodDef& editing_method(EditingMethod method);

//! A family the person picks (the "method" setting), with the label the panel shows.
struct MethodFamily {
    DeformationMethod family;
    const char* name;   //!< "laplacian", "bilaplacian", "arap"
    const char* label;  //!< "Laplacian", "Bi-Laplacian", "ARAP"
};
const std::vector<MethodFamily>& method_families();

//! The method `settings` run with (has_roi: the document has a region of interest).
//! \throw InvalidInputException for a family no method handles (never falls through).
EditingMethod resolve_editing_method(const DeformSettings& settings, bool has_roi);

//! The constrained vertices outside a region of interest: every method needs each of them
//! inside it (prepare_editing refuses the others), so the panels and the solve's error read
//! this one count.
struct AnchorsOutsideRoi {
    int outside = 0;  //!< how many of the constrained vertices lie outside the region
    int total = 0;    //!< how many vertices are constrained (single anchors and group vertices)
    int first = -1;   //!< the first outside one in `anchors`' order, -1 when none
};
//! `anchors` the constrained vertex ids, `roi` ascending (empty = the whole mesh: none outside).
AnchorsOutsideRoi anchors_outside_roi(const std::vector<int>& anchors, const std::vector<int>& roi);

//! The structure key of a deformation: `anchors` in anchor order, `roi` any order (sorted and
//! deduplicated here; empty = whole mesh), `anchor_blocks` as StructureKey's (kept for the
//! linear methods only, and made canonical: ids renumbered in order of appearance, empty when
//! every anchor is a single handle).
//! \throw InvalidInputException if anchor_blocks is neither empty nor one per anchor.
StructureKey make_structure_key(const DeformSettings& settings, std::vector<int> anchors,
                                std::vector<int> roi, std::vector<int> anchor_blocks = {});
//! The anchor weight the method of `settings` uses: the setting, else that method's default
//! (least squares 1, ROI 1000); for methods without one, the least-squares default.
double anchor_weight_in_effect(const DeformSettings& settings, bool has_roi);

//! The values a solve of `method` reads from `settings`.
SolveValues make_solve_values(const DeformSettings& settings);

//! Checks a numeric setting (anchor_weight, iterations, tolerance) against its range (its row
//! of deform_options()).
//! \throw InvalidInputException "<who>: "<name>" must be ...", naming the range.
void check_setting(const char* name, double value, const std::string& who);

//! Checks the key against `rest` and runs the method's precompute. The rules shared by every
//! method live here once: ids in range, no vertex anchored twice, at least one anchor, and for
//! the methods with a region of interest every anchor inside it.
//! \throw InvalidInputException naming the vertex or component at fault; SolverException.
std::unique_ptr<PreparedSolver> prepare_editing(const Mesh& rest, const StructureKey& key);

//! The whole deformation at once (`lap -batch`): prepare, then one solve from the rest pose.
//! `energies` (if given) receives the ARAP energies.
MatrixXd run_editing(const Mesh& rest, const StructureKey& key, const MatrixXd& targets,
                     const SolveValues& values, std::vector<double>* energies = nullptr);

}  // namespace lapedit
