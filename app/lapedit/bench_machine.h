#pragma once

//! \file What `lapedit bench` measures of the machine itself: the memory read bandwidth its
//! bandwidth limits divide by, and the peak memory of a phase (Linux /proc).

#include <cstddef>
#include <cstdint>

namespace lapedit {

//! Read bandwidth in GB/s (1e9 bytes per second): `threads` threads each summing its share
//! of one `bytes` array (independent partial sums, so the adds do not limit the loads); the
//! best of `repeats` passes.
double measure_read_bandwidth(std::size_t bytes, int threads, int repeats);

//! Resets the process's peak resident set to its current size (writes 5 to
//! /proc/self/clear_refs). False where the kernel does not allow it.
bool reset_peak_memory();

//! Peak resident set size since the start or the last reset, in bytes (VmHWM of
//! /proc/self/status; 0 if unreadable).
std::int64_t peak_memory_bytes();

}  // namespace lapedit
