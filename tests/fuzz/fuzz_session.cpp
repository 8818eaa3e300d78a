// libFuzzer target for the session loader: the bytes are a session file. Parsed as load_session
// does (bounded depth, then session_from_json), then checked command by command on a small
// mesh as replay and the editor do before running anything. Every bad input must end in
// lapedit::Exception; a crash, a sanitizer report or an exception of another type (nlohmann's
// type_error, std::out_of_range, ...) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/edit/persistence/json_read.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const lapedit::Mesh mesh = lapedit::bar(4);
    try {
        const nlohmann::json j = lapedit::parse_json_bounded(
            {reinterpret_cast<const char*>(data), size}, "fuzz", "fuzz.json");
        const lapedit::Session session = lapedit::session_from_json(j);
        lapedit::validate_session_commands(session, mesh);
        (void)lapedit::session_to_json(session).dump();
    } catch (const lapedit::Exception&) {
    }
    return 0;
}
