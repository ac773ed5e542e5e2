// Large buffers on transparent huge pages (Linux, madvise). A frame's big buffers — a million
// transformed vertices, a 1080p film, a BVH build's references — are touched once each by a
// one-shot render, and on 4 KiB pages the page faults that first touch costs can exceed the work
// done with the memory (a 1080p raster frame of a 1M-triangle mesh faults ~25,000 times). Buffers
// of 2 MiB and more are 2 MiB-aligned and asked to sit on huge pages; smaller ones are plain
// malloc. Elsewhere than Linux the hint is skipped.
#pragma once

#include <cstddef>
#include <vector>

namespace candela {

// Memory for `bytes` bytes, at least 64-byte aligned; huge-page backed where bytes ≥ 2 MiB.
// Throws std::bad_alloc. Free it with std::free.
void* allocate_large(size_t bytes);

// A std::allocator for vectors that may grow large.
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
    void deallocate(T* p, size_t) noexcept;
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const {
        return true;
    }
};

template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace candela

#include <cstdlib>

template <class T>
void candela::HugePageAllocator<T>::deallocate(T* p, size_t) noexcept {
    std::free(p);
}
