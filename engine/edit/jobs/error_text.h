#pragma once

//! \file The error text of a worker thread's failure, for the threads from which nothing may
//! escape (std::terminate): the SolveService's worker and the JobRunner's.

#include <exception>
#include <new>
#include <string>

namespace lapedit {

//! The text of the exception being handled; call it only inside a catch block. std::bad_alloc
//! (and a what() that cannot be copied for lack of memory) is "out of memory", anything not
//! derived from std::exception "unknown error": both fit std::string's small buffer, so making
//! them allocates nothing.
inline std::string current_error_text() noexcept {
    try {
        throw;
    } catch (const std::bad_alloc&) {
        return "out of memory";
    } catch (const std::exception& e) {
        try {
            return e.what();
        } catch (...) {
            return "out of memory";
        }
    } catch (...) {
        return "unknown error";
    }
}

}  // namespace lapedit
