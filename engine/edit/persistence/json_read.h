#pragma once

//! \file Checked reads of untrusted JSON (sessions, recovery files, commands): integers are
//! range-checked before they are narrowed, and the nesting depth of a document is bounded
//! before nlohmann builds (and later copies, recursively) a tree from it
//! (docs/robustness.md, "Limits").

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace lapedit {

//! The deepest nesting of arrays and objects a session or recovery file may have. Real sessions
//! need 4 (file, commands, command, position); 64 leaves room for future formats.
inline constexpr int kMaxJsonDepth = 64;

//! `value` as an integer in [lo, hi].
//! \throw InvalidInputException "<field> must be an integer in [lo, hi], got <value>" if it is
//! not an integer (1.5, "3", true), or out of the range (also for values beyond 64 bits, which
//! nlohmann stores as unsigned or as a double).
std::int64_t json_integer(const nlohmann::json& value, const std::string& field, std::int64_t lo,
                          std::int64_t hi);

//! json_integer narrowed to int, with [lo, hi] inside the int range.
int json_int(const nlohmann::json& value, const std::string& field, int lo, int hi);

//! Parses `text` as JSON after checking that its arrays and objects nest at most `max_depth`
//! deep (a scan of the text that skips strings, so nothing recursive ever sees a deeper one).
//! \throw IOException "<who>: <name> ..." for a depth beyond the limit, a syntax error (with the
//! parser's position) or a number out of range (1e999, a 400-digit integer).
//! `callback`, if given, is nlohmann's parser callback (it may drop values as they are parsed).
nlohmann::json parse_json_bounded(std::string_view text, const std::string& who,
                                  const std::string& name, int max_depth = kMaxJsonDepth,
                                  const nlohmann::json::parser_callback_t& callback = nullptr);

//! The deepest nesting of `[` and `{` in `text`, strings skipped; stops counting (and returns
//! a value above `stop_above`) as soon as the depth exceeds it.
int json_nesting_depth(std::string_view text, int stop_above);

}  // namespace lapedit
