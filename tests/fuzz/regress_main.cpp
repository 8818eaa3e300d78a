// The driver of the fuzz targets in a tree without libFuzzer (the gcc ASan + UBSan tree,
// tests/sanitize.sh): each file named on the command line, and each file of each folder named
// there, goes once through LLVMFuzzerTestOneInput, as libFuzzer's -runs=0 does. Options (words
// that start with '-', such as -runs=0) are accepted and ignored, so tests/fuzz/run.sh --regress
// runs either kind of target the same way. A crash or a sanitizer report ends the process; a
// file it cannot read is an error too.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

bool run_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "fuzz regress: cannot read %s\n", path.c_str());
        return false;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    std::fprintf(stderr, "fuzz regress: %s (%zu bytes)\n", path.c_str(), bytes.size());
    static const std::uint8_t empty = 0;
    LLVMFuzzerTestOneInput(
        bytes.empty() ? &empty : reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t runs = 0;
    bool ok = true;
    for (int i = 1; i < argc; ++i) {
        if (std::string_view(argv[i]).starts_with('-'))
            continue;
        const std::filesystem::path path(argv[i]);
        std::vector<std::filesystem::path> files;
        if (std::filesystem::is_directory(path)) {
            for (const auto& entry : std::filesystem::directory_iterator(path))
                if (entry.is_regular_file())
                    files.push_back(entry.path());
            std::sort(files.begin(), files.end());
        } else {
            files.push_back(path);
        }
        for (const auto& file : files) {
            ok = run_file(file) && ok;
            ++runs;
        }
    }
    std::fprintf(stderr, "fuzz regress: %zu inputs, no crash%s\n", runs,
                 ok ? "" : ", but some could not be read");
    return ok ? 0 : 1;
}
