// libFuzzer target for `lap`'s option parser: the bytes are the arguments, separated by NUL or
// newline. parse_lap_options must accept them or throw lapedit::Exception naming the flag.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app/lap/lap_options.h"
#include "engine/geometry/core/exceptions.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args(1);
    for (std::size_t i = 0; i < size; ++i) {
        const char c = static_cast<char>(data[i]);
        if (c == '\0' || c == '\n')
            args.emplace_back();
        else
            args.back() += c;
    }
    try {
        (void)lapedit::lap::parse_lap_options(args);
    } catch (const lapedit::Exception&) {
    }
    return 0;
}
