#pragma once

//! \file What every part of `lapedit bench` drags: the controls on the mesh, the targets of
//! each drag frame, the handle basis with its offset, and what the UI does with a frame's
//! positions (normals, the GPU buffer's floats).

#include <functional>
#include <vector>

#include "engine/geometry/deform/handle_basis.h"
#include "engine/geometry/mesh/mesh.h"
#include "engine/geometry/mesh/normals.h"

namespace lapedit {

//! The bench's fixed controls: 26 points evenly spaced on the bounding box's centre line along the
//! longest axis, each taken by its nearest vertex; the lower 20 fixed, the upper 6 handles.
//! `extra` is a 27th, between the last two handles, for the add/remove-one-anchor figures.
struct Controls {
    std::vector<int> fixed, handles;
    int extra = -1;
    int axis = 0;
    //! The fixed anchors, then the handles.
    std::vector<int> anchors() const;
};

//! \throw InvalidInputException if the mesh has fewer than 27 vertices.
Controls make_controls(const Mesh& mesh);

//! The rows `ids` of `V`.
MatrixXd rows_of(const MatrixXd& V, const std::vector<int>& ids);

//! Targets of drag frame f of `frames`: the first handle (anchor 20) moved sideways by up to
//! 5 % of the bounding-box diagonal, every other anchor at rest.
MatrixXd frame_targets(const Mesh& mesh, const Controls& c, const std::vector<int>& anchors, int f,
                       int frames);

//! The handle basis of one linear method: one single-handle block per handle anchor.
std::vector<BasisBlock> handle_blocks(const Controls& c);

//! A method's handle basis precompute (handle_basis_precompute of its data) and its solve.
using BasisPrecompute = std::function<bool(const std::vector<BasisBlock>&, HandleBasis&)>;
using MethodSolve = std::function<MatrixXd(const MatrixXd&)>;

//! The basis of `blocks` and its offset X_0 (the method's solve of the masked `targets`), so
//! that a frame is X = X_0 + G·C. False when the basis exceeds its byte cap.
bool basis_with_offset(const BasisPrecompute& precompute, const MethodSolve& solve,
                       const std::vector<BasisBlock>& blocks, const MatrixXd& targets,
                       HandleBasis& basis);

//! basis_with_offset for an algorithm's data `d` and its solve `solve(d, targets)`.
template <class Data, class Solve>
bool basis_with_offset_of(const Data& d, Solve solve, const std::vector<BasisBlock>& blocks,
                          const MatrixXd& targets, HandleBasis& basis) {
    return basis_with_offset([&](const std::vector<BasisBlock>& b,
                                 HandleBasis& h) { return handle_basis_precompute(d, b, h); },
                             [&](const MatrixXd& T) { return solve(d, T); }, blocks, targets,
                             basis);
}

//! One drag frame through the basis: X_0 + G·C for `targets`.
MatrixXd basis_frame(const HandleBasis& basis, const MatrixXd& targets);

//! What the SolveService does to a solve's result before the UI uploads it: the vertex normals
//! (from the incidence the Editor builds once per mesh) and the float copies the GPU buffers
//! take. Each returns its seconds.
double normals_time(VertexNormalsData& normals, const MatrixXd& X, MatrixXd& N);
double buffer_time(const MatrixXd& X, const MatrixXd& N, std::vector<float>& buffer);

}  // namespace lapedit
