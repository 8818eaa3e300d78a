#pragma once

//! \file Per-vertex values in the seed's text format: one value per vertex per line, in vertex
//! order (`nan` allowed where a value is unknown), and "u v" lines for parameterizations.

#include <optional>
#include <string>

#include "engine/geometry/core/types.h"

namespace lapedit {

//! Reads exactly `num_vertices` values. A line equal to `empty_value` (when given) or `nan`
//! becomes NaN (unknown). Blank lines and `#` comments are skipped.
//! \throw IOException naming the file and line for a non-number, too few or too many values.
VectorXd read_vertex_function(const std::string& path, int num_vertices,
                              std::optional<double> empty_value = std::nullopt);

//! Writes one value per line with full precision (atomically). A NaN is written as `nan`, an
//! unknown value as read_vertex_function reads it back, when `unknown_allowed`; a computed
//! field (curvature, an interpolation, eigenvalues) passes false.
//! \throw InvalidInputException naming the file and the vertex for an infinite value, or a NaN
//! when unknowns are not allowed (a result that is not finite is never written).
void write_vertex_function(const std::string& path, const VectorXd& values,
                           bool unknown_allowed = true);

//! Reads #V lines of "u v".
//! \throw IOException naming the file and line as read_vertex_function.
MatrixXd read_uv(const std::string& path, int num_vertices);

//! Writes #V lines of "u v" (atomically).
//! \throw InvalidInputException naming the file and the row for a non-finite coordinate.
void write_uv(const std::string& path, const MatrixXd& uv);

//! Writes a dense matrix with one row per line, columns separated by spaces (atomically).
void write_matrix(const std::string& path, const MatrixXd& M);

//! Writes a sparse matrix in Matrix Market coordinate format (atomically).
void write_matrix_market(const std::string& path, const SparseMatrix& A);

//! Writes a dense matrix in Matrix Market array format (atomically).
void write_matrix_market(const std::string& path, const MatrixXd& A);

}  // namespace lapedit
