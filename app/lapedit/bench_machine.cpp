#include "app/lapedit/bench_machine.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace lapedit {

namespace {

// Four independent sums, so the loop is bound by the loads, not by one add's latency.
double sum_range(const double* x, std::size_t count) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t i = 0;
    for (; i + 4 <= count; i += 4) {
        s0 += x[i];
        s1 += x[i + 1];
        s2 += x[i + 2];
        s3 += x[i + 3];
    }
    for (; i < count; ++i)
        s0 += x[i];
    return (s0 + s1) + (s2 + s3);
}

}  // namespace

double measure_read_bandwidth(std::size_t bytes, int threads, int repeats) {
    const std::size_t n = bytes / sizeof(double);
    const int t = std::max(1, threads);
    std::unique_ptr<double[]> data(new double[n]);
    // Each thread touches its own share first (the pages are then where it reads them).
    std::vector<std::thread> pool;
    const std::size_t share = n / t;
    auto range = [&](int k, std::size_t& begin, std::size_t& count) {
        begin = k * share;
        count = k == t - 1 ? n - begin : share;
    };
    for (int k = 0; k < t; ++k) {
        pool.emplace_back([&, k] {
            std::size_t b, c;
            range(k, b, c);
            std::fill(data.get() + b, data.get() + b + c, 1.0);
        });
    }
    for (std::thread& th : pool)
        th.join();
    double best = 0;
    std::vector<double> sums(t);
    for (int r = 0; r < repeats; ++r) {
        pool.clear();
        const auto start = std::chrono::steady_clock::now();
        for (int k = 0; k < t; ++k) {
            pool.emplace_back([&, k] {
                std::size_t b, c;
                range(k, b, c);
                sums[k] = sum_range(data.get() + b, c);
            });
        }
        for (std::thread& th : pool)
            th.join();
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // The sums are read, so the compiler keeps the loads.
        volatile double keep = sums[0];
        (void)keep;
        best = std::max(best, static_cast<double>(n * sizeof(double)) / s / 1e9);
    }
    return best;
}

bool reset_peak_memory() {
    std::ofstream out("/proc/self/clear_refs");
    if (!out)
        return false;
    out << "5";
    return static_cast<bool>(out.flush());
}

std::int64_t peak_memory_bytes() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) == 0)
            return std::stoll(line.substr(6)) * 1024;  // kB
    }
    return 0;
}

}  // namespace lapedit
