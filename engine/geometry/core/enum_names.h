#pragma once

//! \file One table of names per enum, used for parsing and printing everywhere (sessions, `lap`'s
//! options, the panels, messages). A table lists each value's canonical name first; a later row
//! with the same value is an old spelling that is still accepted (e.g. "seed" for the square cut)
//! but never printed.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

template <class E>
using NameTable = std::vector<std::pair<E, const char*>>;

//! The canonical name of `value` in `table`, or "?" if the table misses it.
template <class E>
const char* name_in(const NameTable<E>& table, E value) {
    for (const auto& [v, name] : table) {
        if (v == value)
            return name;
    }
    return "?";
}

//! The value named `text` (canonical or old spelling), or nullopt.
template <class E>
std::optional<E> find_name(const NameTable<E>& table, std::string_view text) {
    for (const auto& [v, name] : table) {
        if (text == name)
            return v;
    }
    return std::nullopt;
}

//! The canonical names joined by `separator`, for messages and usage texts.
template <class E>
std::string name_list(const NameTable<E>& table, const char* separator = ", ") {
    std::string list;
    std::vector<E> seen;
    for (const auto& [v, name] : table) {
        bool repeated = false;
        for (const E s : seen)
            repeated = repeated || s == v;
        if (repeated)
            continue;
        seen.push_back(v);
        list += (list.empty() ? "" : separator) + std::string(name);
    }
    return list;
}

//! The value named `text`.
//! \throw InvalidInputException "<who>: unknown <what> '<text>' (a, b, c)".
template <class E>
E parse_name(const NameTable<E>& table, std::string_view text, const char* who, const char* what) {
    if (const auto v = find_name(table, text))
        return *v;
    throw InvalidInputException(std::string(who) + ": unknown " + what + " '" + std::string(text) +
                                "' (" + name_list(table) + ")");
}

}  // namespace lapedit
