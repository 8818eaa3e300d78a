#include "tests/unit/lap_runner.h"

#include <cstdlib>
#include <sstream>

#include "app/lap/lap_batch.h"

namespace lapedit::test {

LapRun lap_cli(const std::vector<std::string>& args) {
    // Headless means no display server at all.
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    std::ostringstream out, err;
    const int code = lap::lap_main(args, out, err);
    return {code, out.str(), err.str()};
}

}  // namespace lapedit::test
