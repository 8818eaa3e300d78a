#pragma once

//! \file Vertex sets as masks (#V chars, nonzero for a member) and as id lists.

#include <vector>

namespace lapedit {

//! The indices (ascending) at which `mask` is nonzero: a vertex mask's vertex ids.
inline std::vector<int> ids_of(const std::vector<char>& mask) {
    std::vector<int> ids;
    for (size_t v = 0; v < mask.size(); ++v) {
        if (mask[v])
            ids.push_back(static_cast<int>(v));
    }
    return ids;
}

}  // namespace lapedit
