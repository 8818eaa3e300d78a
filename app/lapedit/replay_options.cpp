// `lapedit replay`'s command line: its options into ReplayOptions, then replay_sessions().
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "app/lapedit/replay.h"
#include "app/lapedit/replay_shots.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

constexpr const char* kSizeExpected = "expected WxH with W and H in [16, 8192], e.g. 800x600";

#ifdef LAPEDIT_HAVE_SCENE
constexpr bool kHaveRenderer = true;
#else
constexpr bool kHaveRenderer = false;
#endif

constexpr const char* kReplayUsage =
    "usage: lapedit replay session.json [more.json ...] --out DIR [--size WxH]\n"
    "                      [--screenshots none|marked|every] [--force] [--overwrite]\n"
    "                      [--max-input-mb N]\n"
    "  --size WxH       final.png, shots/ and screenshots without their own size (800x600)\n"
    "  --screenshots    none: no images (no GL); marked: the session's screenshots and\n"
    "                   final.png (default); every: also shots/NNN_<type>.png per command\n"
    "  --force          replay even if the mesh file's SHA-256 differs from the session's\n"
    "  --overwrite      replace files in DIR that replay did not write (or that changed since);\n"
    "                   without it they are refused, by name. Never the session's own inputs\n"
    "  --max-input-mb N the largest session and mesh file read (default 256 and 1024)\n"
    "  --max-spectral-mb N, --max-spectral-minutes N\n"
    "                   the most an eigenvector field's eigensolve may need by its estimate\n"
    "                   (default half the memory and 10 minutes)\n";

//! `text` as a whole number in [1, 9999999] (seven digits at most, so it cannot overflow), or
//! 0 when it is not one.
unsigned long small_whole_number(const std::string& text) {
    if (text.empty() || text.size() > 7 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        return 0;
    return std::stoul(text);
}

}  // namespace

void parse_image_size(const std::string& text, int& width, int& height) {
    const auto fail = [&] {
        throw InvalidInputException("parse_image_size: \"" + text + "\": " + kSizeExpected);
    };
    const size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 == text.size())
        fail();
    int parsed[2] = {0, 0};
    const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
    for (int k = 0; k < 2; ++k) {
        if (parts[k].size() > 5 || parts[k].find_first_not_of("0123456789") != std::string::npos) {
            fail();
        }
        parsed[k] = std::stoi(parts[k]);
        if (parsed[k] < kMinImageSide || parsed[k] > kMaxImageSide)
            fail();
    }
    width = parsed[0];
    height = parsed[1];
}

int replay_main(const std::vector<std::string>& args) {
    std::vector<std::string> sessions;
    ReplayOptions options;
    options.screenshots = kHaveRenderer ? ReplayScreenshots::Marked : ReplayScreenshots::None;
    const auto usage_error = [](const std::string& message) {
        std::cerr << "lapedit replay: " << message << "\n" << kReplayUsage;
        return 2;
    };
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool has_value = i + 1 < args.size();
        if (a == "--help" || a == "-h") {
            std::cout << kReplayUsage;
            return 0;
        } else if (a == "--out" || a == "--size" || a == "--screenshots" || a == "--max-input-mb") {
            if (!has_value)
                return usage_error(a + " needs a value");
            const std::string& value = args[++i];
            if (a == "--out") {
                options.out = value;
            } else if (a == "--max-input-mb") {
                const unsigned long mb = small_whole_number(value);
                if (mb == 0) {
                    return usage_error("--max-input-mb \"" + value +
                                       "\": expected a whole number of MiB in [1, 9999999]");
                }
                options.max_session_bytes = options.max_mesh_bytes = std::uint64_t{mb} << 20;
            } else if (a == "--size") {
                try {
                    parse_image_size(value, options.width, options.height);
                } catch (const InvalidInputException&) {
                    return usage_error("--size \"" + value + "\": " + kSizeExpected);
                }
            } else if (value == "none") {
                options.screenshots = ReplayScreenshots::None;
            } else if (value == "marked") {
                options.screenshots = ReplayScreenshots::Marked;
            } else if (value == "every") {
                options.screenshots = ReplayScreenshots::Every;
            } else {
                return usage_error("--screenshots \"" + value +
                                   "\": expected none, marked or every");
            }
        } else if (a == "--max-spectral-mb" || a == "--max-spectral-minutes") {
            const std::string value = has_value ? args[++i] : "";
            const unsigned long number = small_whole_number(value);
            if (number == 0) {
                return usage_error(a + " \"" + value +
                                   "\": expected a whole number in [1, 9999999]");
            }
            if (a == "--max-spectral-mb")
                options.spectral_budget.max_bytes = std::int64_t(number) << 20;
            else
                options.spectral_budget.max_seconds = 60.0 * number;
        } else if (a == "--force") {
            options.force = true;
        } else if (a == "--overwrite") {
            options.overwrite = true;
        } else if (!a.empty() && a[0] == '-') {
            return usage_error("unknown option " + a);
        } else {
            sessions.push_back(a);
        }
    }
    if (sessions.empty() || options.out.empty())
        return usage_error(sessions.empty() ? "no session file given" : "--out DIR is required");
    if (!kHaveRenderer && options.screenshots != ReplayScreenshots::None) {
        return usage_error(
            "this lapedit was built without the render engine (LAPEDIT_BUILD_GUI=OFF): only "
            "--screenshots none is available");
    }
    return replay_sessions(sessions, options);
}

}  // namespace lapedit
