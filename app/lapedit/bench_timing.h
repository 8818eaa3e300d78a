#pragma once

//! \file The bench's clock: one timed call, the best of a few, the median of many.

#include <algorithm>
#include <chrono>
#include <limits>
#include <vector>

namespace lapedit {

//! A figure not measured (printed "–", null in the JSON).
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

//! Seconds one call of `f` takes.
template <class F>
double time_once(F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

//! The fastest of `repeats` calls of `f`, in seconds.
template <class F>
double time_best(int repeats, F&& f) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r)
        best = std::min(best, time_once(f));
    return best;
}

//! The upper median of `v`; kNotMeasured when it is empty.
inline double median(std::vector<double> v) {
    if (v.empty())
        return kNotMeasured;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace lapedit
