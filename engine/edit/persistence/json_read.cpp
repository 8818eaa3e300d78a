#include "engine/edit/persistence/json_read.h"

#include <cstdint>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

using nlohmann::json;

std::int64_t json_integer(const json& value, const std::string& field, std::int64_t lo,
                          std::int64_t hi) {
    const auto range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const auto fail = [&](const std::string& got) -> std::int64_t {
        throw InvalidInputException("\"" + field + "\" must be an integer in " + range + ", got " +
                                    got);
    };
    // Shortened so that a huge value cannot make a huge message.
    const auto shown = [&] {
        std::string text = value.dump();
        return text.size() > 40 ? text.substr(0, 40) + "..." : text;
    };
    if (value.is_number_unsigned() &&
        value.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
        return fail(shown());
    }
    if (value.is_number_integer()) {
        const std::int64_t i = value.get<std::int64_t>();
        if (i < lo || i > hi)
            return fail(shown());
        return i;
    }
    return fail(value.is_number() ? shown() + " (not an integer)" : shown());
}

int json_int(const json& value, const std::string& field, int lo, int hi) {
    return static_cast<int>(json_integer(value, field, lo, hi));
}

int json_nesting_depth(std::string_view text, int stop_above) {
    int depth = 0, deepest = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;  // the escaped character cannot end the string
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > deepest) {
                deepest = depth;
                if (deepest > stop_above)
                    return deepest;
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

json parse_json_bounded(std::string_view text, const std::string& who, const std::string& name,
                        int max_depth, const json::parser_callback_t& callback) {
    text = skip_byte_order_mark(text, who.c_str(), name);
    if (json_nesting_depth(text, max_depth) > max_depth) {
        throw IOException(who + ": " + name + " nests arrays and objects more than " +
                          std::to_string(max_depth) + " deep (the limit for these files)");
    }
    try {
        return json::parse(text, callback);
    } catch (const json::parse_error& e) {
        throw IOException(who + ": " + name + " is not valid JSON: " + e.what());
    } catch (const json::exception& e) {
        // out_of_range 406: a number beyond a double (1e999, a 400-digit integer).
        throw IOException(who + ": " + name + ": " + e.what());
    }
}

}  // namespace lapedit
