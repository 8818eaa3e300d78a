#pragma once

//! \file Typed exceptions of lapedit (after pmp-library). Every message starts with the name of
//! the function that threw, then names the thing at fault: a file and line, a vertex id, a face.

#include <stdexcept>
#include <string>

namespace lapedit {

//! Base of every lapedit error; catch this at the program boundary (lap, replay, SolveService).
class Exception : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

//! An argument is out of range, NaN, inconsistent with the mesh, or otherwise unusable.
class InvalidInputException : public Exception {
public:
    using Exception::Exception;
};

//! The mesh's connectivity does not allow the operation (non-manifold, no boundary, components).
class TopologyException : public Exception {
public:
    using Exception::Exception;
};

//! A factorization or solve failed (matrix not positive definite, singular, no convergence).
class SolverException : public Exception {
public:
    using Exception::Exception;
};

//! A file could not be read or written, or its contents are malformed.
class IOException : public Exception {
public:
    using Exception::Exception;
};

}  // namespace lapedit
