#pragma once

//! \file The frame a mesh's geometry is computed in: every operator, solve and field is
//! invariant under translation and uniform scale of the input (docs/architecture.md, "Scale and
//! offset").
//!
//! A frame is a centre c and a scale s = 2^k. Frame coordinates are q = (p − c) / s: the
//! subtraction is exact (each non-zero component of c is larger than the mesh's diagonal, so
//! every p_i of the mesh lies within [c_i / 2, 2 c_i], Sterbenz) and the division by a power of
//! two is exact, so q is the input geometry itself, moved and scaled without a rounding. Results
//! go back by their units: positions p = s·q + c, lengths ×s, curvature ÷s, areas ×s²,
//! eigenvalues ÷s²; cotangent weights, angles, function values and unit normals are unchanged.
//!
//! An ordinary mesh (centre within kFrameOffsetDiagonals diagonals of the origin, diagonal in
//! [2^-kFrameScaleBits, 2^kFrameScaleBits]) has the identity frame, and every computation over
//! it runs exactly as it would without frames, bit for bit. Only far-away or extreme-scale
//! meshes take the framed path.

#include <cmath>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! A centre further than this many bounding-box diagonals from the origin is moved to it.
inline constexpr double kFrameOffsetDiagonals = 8.0;
//! A diagonal outside [2^-20, 2^20] is scaled to about 1.
inline constexpr int kFrameScaleBits = 20;

//! Centre and power-of-two scale of a mesh's frame (see the file comment).
struct GeometryFrame {
    Vector3d centre = Vector3d::Zero();
    int exponent = 0;  //!< s = 2^exponent

    //! True for the identity frame (c = 0, s = 1): nothing is transformed.
    bool identity() const { return exponent == 0 && centre.isZero(0.0); }
    double scale() const;

    //! (P − c) / s, row by row (#n by 3). Exact for the positions of the mesh it was made for.
    MatrixXd to_local(const MatrixXd& P) const;
    //! s·Q + c (#n by 3).
    MatrixXd to_world(const MatrixXd& Q) const;
    //! The same mesh (topology shared) with positions to_local(mesh.positions()).
    Mesh local(const Mesh& mesh) const;
    //! x·s^power, exactly (a power of two) unless it over- or underflows.
    double to_world_units(double x, int power) const;
};

//! The frame of the mesh's vertex positions: identity for an ordinary mesh, else the
//! bounding-box centre (per component; a component within a diagonal of 0 stays 0) and
//! s = 2^round(log2(diagonal)). Empty or single-point meshes have the identity frame.
GeometryFrame frame_of(const Mesh& mesh);
//! The same for a #n by 3 set of positions.
GeometryFrame frame_of(const MatrixXd& positions);

//! Throws InvalidInputException "<who>: <what> is not finite (...)" if `values` holds a NaN
//! or an infinity: a result the frame maps back must be representable. (Inline: the SolveService
//! checks its results with it and is also built alone, without the geometry library.)
inline void require_finite_result(const MatrixXd& values, const char* who, const char* what) {
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
        for (Eigen::Index i = 0; i < values.rows(); ++i) {
            if (!std::isfinite(values(i, j))) {
                throw InvalidInputException(
                    std::string(who) + ": " + what + " is not finite at row " + std::to_string(i) +
                    " (" + std::to_string(values(i, j)) +
                    "): the result is not representable in doubles at this mesh's scale");
            }
        }
    }
}

}  // namespace lapedit
