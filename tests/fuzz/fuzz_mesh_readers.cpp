// libFuzzer target for one mesh reader, chosen at compile time by LAPEDIT_FUZZ_FORMAT
// (0 OFF, 1 OBJ, 2 PLY, 3 STL): the bytes are a whole file. Every malformed input must end in
// lapedit::Exception (IOException, naming the file); anything else (a crash, a sanitizer report,
// another exception type, a mesh that breaks its own invariants) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io_detail.h"

namespace {

lapedit::Mesh parse(std::string_view data) {
    using namespace lapedit::io_detail;
#if LAPEDIT_FUZZ_FORMAT == 0
    return parse_off(data, "fuzz.off");
#elif LAPEDIT_FUZZ_FORMAT == 1
    return parse_obj(data, "fuzz.obj");
#elif LAPEDIT_FUZZ_FORMAT == 2
    return parse_ply(data, "fuzz.ply");
#else
    return parse_stl(data, "fuzz.stl");
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const lapedit::Mesh mesh = parse({reinterpret_cast<const char*>(data), size});
        // What every reader promises: faces index existing vertices, positions are finite.
        const auto& F = mesh.faces();
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            for (int k = 0; k < 3; ++k) {
                if (F(f, k) < 0 || F(f, k) >= mesh.num_vertices())
                    std::abort();
            }
        }
        if (!mesh.positions().allFinite())
            std::abort();
    } catch (const lapedit::Exception&) {
    }
    return 0;
}
