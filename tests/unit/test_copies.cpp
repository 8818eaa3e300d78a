// The helpers that replaced repeated code: the worker threads' error text and a vertex mask's
// ids.
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/jobs/error_text.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/vertex_mask.h"

namespace lapedit {
namespace {

template <class Throw>
std::string text_of(Throw throw_it) {
    try {
        throw_it();
    } catch (...) {
        return current_error_text();
    }
    return "nothing thrown";
}

TEST(ErrorText, names_what_was_thrown) {
    EXPECT_EQ(text_of([] { throw std::bad_alloc(); }), "out of memory");
    EXPECT_EQ(text_of([] { throw std::runtime_error("solve: singular"); }), "solve: singular");
    EXPECT_EQ(text_of([] { throw SolverException("f: not positive definite"); }),
              "f: not positive definite");
    EXPECT_EQ(text_of([] { throw 42; }), "unknown error");
}

TEST(VertexMask, ids_of_lists_the_set_entries_in_order) {
    EXPECT_EQ(ids_of({0, 1, 0, 2, 1}), (std::vector<int>{1, 3, 4}));
    EXPECT_TRUE(ids_of({0, 0}).empty());
    EXPECT_TRUE(ids_of({}).empty());
}

}  // namespace
}  // namespace lapedit
