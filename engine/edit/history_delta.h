#pragma once

//! \file What an undo step keeps of the lists a command changes: not a copy of them (8000
//! add_anchor would hold 8000 growing anchor lists, 32 million anchors), but the splice that
//! turns the lists of the state before into those of the state after, and back. A move keeps
//! the anchor's old and new target, an add or a remove the anchor, a new selection the old and
//! the new one. The Editor keeps full lists only in its present state (engine/edit/editor.h);
//! each step of the history holds the delta to its neighbour towards the present.

#include <cstddef>
#include <vector>

#include "engine/edit/document.h"

namespace lapedit {

//! list[at, at + before.size()) was `before` and is `after` (the rest is unchanged).
template <class T>
struct Splice {
    size_t at = 0;
    std::vector<T> before, after;
};

//! The difference between the lists of two neighbouring states (older and newer).
struct ListsDelta {
    Splice<Anchor> anchors;
    Splice<Group> groups;
    Splice<int> selection, roi;
    //! Heap bytes it holds (what the undo history's budget counts).
    size_t bytes() const;
};

//! The delta from `older`'s lists to `newer`'s: the common prefix and suffix are left out,
//! compared bitwise (a target of -0.0 is not one of 0.0), so applying it restores every bit.
ListsDelta diff_lists(const Document& older, const Document& newer);
//! Turns the older state's lists in `doc` into the newer state's.
void apply_forward(const ListsDelta& delta, Document& doc);
//! Turns the newer state's lists in `doc` into the older state's.
void apply_backward(const ListsDelta& delta, Document& doc);
//! Frees `doc`'s lists (anchors, groups, selection, ROI): a step that holds a delta instead.
void strip_lists(Document& doc);
//! Moves `from`'s lists into `to` (replacing `to`'s), leaving `from`'s empty.
void move_lists(Document& from, Document& to);

}  // namespace lapedit
