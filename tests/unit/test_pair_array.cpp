// The neighbour lists' arrays (remora/core/pair_array.hpp): a vector whose growth keeps what it
// held, small or in the 2 MiB-aligned blocks of the large-array path, and whose assignment and
// copies behave as a std::vector's.
#include "remora/core/pair_array.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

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

} // namespace
} // namespace remora
