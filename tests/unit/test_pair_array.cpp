// The neighbour lists' arrays (remora/core/pair_array.hpp): a vector whose growth keeps what it
// held, small or in the 2 MiB-aligned blocks of the large-array path, and whose assignment and
// copies behave as a std::vector's.
#include "remora/core/pair_array.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

#include <omp.h>

namespace remora {
namespace {

TEST(PairArray, GrowingFromSmallToLargeKeepsTheValues) {
    PairArray<std::uint32_t> values(1000);
    std::iota(values.begin(), values.end(), 0u);
    // 4 million entries, 16 MB: the large-array path, reached by a reallocation that copies.
    values.resize(std::size_t{4} << 20);
    for (std::uint32_t k = 0; k < 1000; ++k)
        ASSERT_EQ(values[k], k);
    values.back() = 7;
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(values.data()) %
                  UninitialisedAllocator<int>::huge_page,
              0u);
    values.resize(10);
    values.resize(2000);
    for (std::uint32_t k = 0; k < 10; ++k)
        EXPECT_EQ(values[k], k);
}

TEST(PairArray, AssignsAndCopiesAsAVector) {
    PairArray<double> values = {0.5, 1.0, 2.0};
    PairArray<double> copy = values;
    copy.push_back(4.0);
    EXPECT_EQ(values.size(), 3u);
    EXPECT_EQ(copy.size(), 4u);
    EXPECT_EQ(copy[2], 2.0);
    PairArray<double> large(std::size_t{1} << 20, 3.0); // 8 MB, every entry 3
    PairArray<double> moved = std::move(large);
    EXPECT_EQ(moved[123456], 3.0);
}

// A selection's closing-up move: on one thread and on two, for gaps smaller than the run
// (several rounds), as large as it, and none, a run long enough for the parallel path and one
// short enough for the serial copy. Each entry must land exactly where a memmove puts it.
TEST(PairArray, MovingDownGivesMemmovesResult) {
    const int threads = omp_get_max_threads();
    const std::uint64_t count = std::uint64_t{1} << 19; // 2 MiB of uint32: the parallel path
    for (const int team : {1, 2})
        for (const std::uint64_t gap : {std::uint64_t{0}, std::uint64_t{1000}, count / 3, count})
            for (const std::uint64_t moved : {count, std::uint64_t{5000}}) {
                omp_set_num_threads(team);
                PairArray<std::uint32_t> values(2 * count + 200);
                std::iota(values.begin(), values.end(), 0u);
                std::vector<std::uint32_t> expected(values.begin(), values.end());
                const std::uint64_t to = 100, from = to + gap;
                std::memmove(expected.data() + to, expected.data() + from,
                             moved * sizeof(std::uint32_t));
                move_pairs_down(values.data(), from, to, moved);
                EXPECT_TRUE(std::equal(values.begin(), values.end(), expected.begin()))
                    << team << " threads, gap " << gap << ", " << moved << " entries";
            }
    omp_set_num_threads(threads);
}

// A pair array sized for a rewrite keeps its storage while the new size fits, and when it
// must grow takes half as much again, so that a slightly longer list does not grow it again.
TEST(PairArray, ResizedForARewriteGrowsByHalfAndThenStays) {
    PairArray<double> values;
    resize_for_rewrite(values, 1000);
    EXPECT_EQ(values.size(), 1000u);
    EXPECT_GE(values.capacity(), 1500u);
    const double* storage = values.data();
    resize_for_rewrite(values, 1400);
    EXPECT_EQ(values.size(), 1400u);
    EXPECT_EQ(values.data(), storage);
    reserve_for_rewrite(values, 1200);
    EXPECT_EQ(values.data(), storage);
    reserve_for_rewrite(values, 4000);
    EXPECT_GE(values.capacity(), 4000u);
    EXPECT_TRUE(values.empty()); // the old entries dropped, not moved
}

} // namespace
} // namespace remora
