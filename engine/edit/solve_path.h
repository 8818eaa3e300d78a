#pragma once

//! \file Which computation answered a solve and how its structure was obtained: what the
//! SolveService counts (SolvePathCounts), the bench's editor-path rows print and
//! `lapedit replay`'s report.json records.

#include <cstdint>

namespace lapedit {

//! What answered one solve or preview (PreparedSolver::last_path).
enum class SolvePath : std::uint8_t {
    None,         //!< nothing solved yet
    Basis,        //!< the handle basis: X_0 + G·C (engine/edit/basis_frames.h)
    Incremental,  //!< a drag preview: the previous frame plus the moved anchors' columns
    OffsetSolve,  //!< one method solve of the offset (a fixed anchor moved), then the basis
    Sweep,        //!< the method's own solve (no basis, over its byte cap, a non-affine region)
    Iterations,   //!< an iterative method's iterations (ARAP)
};
inline constexpr int kSolvePaths = 6;

//! "none", "basis", "incremental", "offset_solve", "sweep", "iterations".
inline const char* to_string(SolvePath path) {
    static constexpr const char* names[kSolvePaths] = {"none",         "basis", "incremental",
                                                       "offset_solve", "sweep", "iterations"};
    return names[static_cast<int>(path)];
}

//! How the SolveService had the prepared structure of a request.
enum class StructurePath : std::uint8_t {
    Cached,     //!< the same structure, cached
    Rebased,    //!< a cached one over the same factorization, its basis rebuilt
    Corrected,  //!< a cached one with other anchors, by a low-rank correction of its factor
    Prepared,   //!< a full preparation (factorization) on the worker, the request waiting
    Swapped,    //!< a factorization made in the background, swapped in, then corrected
};
inline constexpr int kStructurePaths = 5;

//! "cached", "rebased", "corrected", "prepared", "swapped".
inline const char* to_string(StructurePath path) {
    static constexpr const char* names[kStructurePaths] = {"cached", "rebased", "corrected",
                                                           "prepared", "swapped"};
    return names[static_cast<int>(path)];
}

//! The SolveService's counts of published results (failed ones not counted), previews and
//! commits apart.
struct SolvePathCounts {
    int preview[kSolvePaths] = {};
    int commit[kSolvePaths] = {};
    int preview_structure[kStructurePaths] = {};
    int commit_structure[kStructurePaths] = {};

    int previews(SolvePath p) const { return preview[static_cast<int>(p)]; }
    int commits(SolvePath p) const { return commit[static_cast<int>(p)]; }
    int previews(StructurePath p) const { return preview_structure[static_cast<int>(p)]; }
    int commits(StructurePath p) const { return commit_structure[static_cast<int>(p)]; }

    //! The counts of `a` minus those of `b` (what happened between two readings).
    friend SolvePathCounts operator-(SolvePathCounts a, const SolvePathCounts& b) {
        for (int i = 0; i < kSolvePaths; ++i) {
            a.preview[i] -= b.preview[i];
            a.commit[i] -= b.commit[i];
        }
        for (int i = 0; i < kStructurePaths; ++i) {
            a.preview_structure[i] -= b.preview_structure[i];
            a.commit_structure[i] -= b.commit_structure[i];
        }
        return a;
    }
};

}  // namespace lapedit
