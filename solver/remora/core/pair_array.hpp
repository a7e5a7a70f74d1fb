#pragma once
// The neighbour lists' arrays: one entry per pair, a hundred a particle, rewritten at every
// step. Their allocator
// - leaves the elements that resize() adds uninitialised: each is written before it is read,
//   so that the selection can size its output for every listed pair without a pass over it;
// - asks for 2 MiB pages for arrays of megabytes: 4 KiB pages cost a fault each at the first
//   touch and a TLB entry each after, 7% of a drag run (results/bench.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include <omp.h>
#include <sys/mman.h>

namespace remora {

template <class T> struct UninitialisedAllocator : std::allocator<T> {
    template <class U> struct rebind { using other = UninitialisedAllocator<U>; };
    UninitialisedAllocator() = default;
    template <class U> UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
    static constexpr std::size_t huge_page = std::size_t{2} << 20;
    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < 2 * huge_page) return std::allocator<T>::allocate(n);
        const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
        void* memory = std::aligned_alloc(huge_page, rounded);
        if (!memory) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        madvise(memory, rounded, MADV_HUGEPAGE); // advice only: no huge pages, no harm
#endif
        return static_cast<T*>(memory);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < 2 * huge_page)
            std::allocator<T>::deallocate(p, n);
        else
            std::free(p);
    }
    template <class U> void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args> void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
// A pair array: one entry per listed pair.
template <class T> using PairArray = std::vector<T, UninitialisedAllocator<T>>;

// Room for size entries in a pair array whose entries are all about to be rewritten: when it
// must grow, the old ones are dropped rather than moved. Moved, they had been touched on fresh
// pages: the fastest preset's Mach 1 run faulted in 65 huge pages, and faults in 39 without
// the moves (results/bench.md).
template <class T> void reserve_for_rewrite(PairArray<T>& array, std::size_t size) {
    if (array.capacity() >= size) return;
    array.clear();
    array.reserve(size);
}

// The same, sized to size, and grown by half as much again, so that a list a little longer than
// the last does not grow it again.
template <class T> void resize_for_rewrite(PairArray<T>& array, std::size_t size) {
    if (array.capacity() < size) reserve_for_rewrite(array, size + size / 2);
    array.resize(size);
}

// Moves data[from, from + count) down to data[to, to + count), to <= from, on every thread when
// it is long: each round moves at most the gap, so that no thread writes where another has yet
// to read. A selection's ranges are closed up this way; one thread moving them was the longest
// wait of a two-thread step (results/bench.md).
template <class T>
void move_pairs_down(T* data, std::uint64_t from, std::uint64_t to, std::uint64_t count) {
    constexpr std::uint64_t parallel_bytes = std::uint64_t{1} << 20;
    const std::uint64_t gap = from - to;
    if (gap == 0 || count == 0) return;
    if (count * sizeof(T) < parallel_bytes) {
        std::copy_n(data + from, count, data + to);
        return;
    }
    for (std::uint64_t done = 0; done < count; done += gap) {
        const std::uint64_t round = std::min(gap, count - done);
#pragma omp parallel
        {
            const auto team = static_cast<std::uint64_t>(omp_get_num_threads());
            const auto thread = static_cast<std::uint64_t>(omp_get_thread_num());
            const std::uint64_t begin = round * thread / team, end = round * (thread + 1) / team;
            std::copy_n(data + from + done + begin, end - begin, data + to + done + begin);
        }
    }
}

} // namespace remora
