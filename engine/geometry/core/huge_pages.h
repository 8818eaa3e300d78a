#pragma once

//! \file Transparent huge pages for large buffers that are written once, right after their
//! allocation. On a virtual machine a first touch of a fresh 4 KB page is a fault that costs
//! microseconds, several times the writing of the page itself; a 2 MB page takes one fault
//! for 512 of them. The advice only works on memory not yet touched, so call it between the
//! allocation (reserve, or an Eigen resize, which leaves the coefficients unwritten) and the
//! first write.

#include <cstddef>
#include <vector>

namespace lapedit {

//! Buffers smaller than this are left alone (their 2 MB-aligned part would be small or empty).
inline constexpr std::size_t kHugePageAdviceMinBytes = std::size_t(4) << 20;

//! Asks the kernel to back the 2 MB-aligned pages inside [data, data + bytes) with huge
//! pages (madvise MADV_HUGEPAGE, where the system has it; otherwise nothing). Only advice: the
//! contents and every result stay the same, whether or not the kernel follows it.
void advise_huge_pages(void* data, std::size_t bytes);

//! Resizes `v` to `count` elements; an empty `v` that needs a large allocation gets it
//! advised for huge pages before its elements are written.
template <class T>
void resize_advised(std::vector<T>& v, std::size_t count) {
    if (v.empty() && count > v.capacity()) {
        v.reserve(count);
        advise_huge_pages(v.data(), count * sizeof(T));
    }
    v.resize(count);
}

}  // namespace lapedit
