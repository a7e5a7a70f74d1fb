// The banded selection of the study's h rule against a full std::nth_element, over a grid of
// list sizes, ranks and guesses (good, off by more than the band, off by more than the wide
// band), with and without weights, with ties: it must give the same element, bit for bit, or
// nothing exactly when too few are counted. The ties of the 1000-distance lists put dozens in
// the band, past the small band's count of ranks (rank_selection.cpp), so that both of its
// selections are checked.
#include "remora/sph/rank_selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

namespace {

std::optional<double> full_selection(const std::vector<double>& distances,
                                     const std::vector<double>& weights, std::size_t rank) {
    std::vector<double> counted;
    for (std::size_t k = 0; k < distances.size(); ++k)
        if (weights.empty() || weights[k] > 0.0) counted.push_back(distances[k]);
    if (rank == 0 || counted.size() < rank) return std::nullopt;
    std::nth_element(counted.begin(), counted.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                     counted.end());
    return counted[rank - 1];
}

// size, rank, weighted, ties
using Case = std::tuple<std::size_t, std::size_t, bool, bool>;

// The guess as a multiple of the true answer: within the band; beyond it either side but
// within the wide band; beyond both (the selection over every distance).
constexpr double guess_factors[] = {1.0,
                                    1.0 + 0.5 * remora::rank_band,
                                    1.0 - 3.0 * remora::rank_band,
                                    1.0 + 3.0 * remora::rank_band,
                                    1.0 - 0.5 * remora::wide_rank_band,
                                    0.3,
                                    4.0};

class RankSelection : public testing::TestWithParam<Case> {};

TEST_P(RankSelection, GivesTheFullSelectionsElement) {
    const auto [size, rank, weighted, ties] = GetParam();
    std::mt19937_64 random(size * 131 + rank);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<double> distances(size), weights;
        for (double& r : distances)
            r = ties ? std::round(uniform(random) * 20.0) / 20.0 : uniform(random);
        if (weighted)
            for (std::size_t k = 0; k < size; ++k)
                weights.push_back(uniform(random) < 0.3 ? 0.0 : 1.0 + uniform(random));
        const std::optional<double> expected = full_selection(distances, weights, rank);
        for (const double guess_factor : guess_factors) {
            const double guess = (expected ? *expected : 0.5) * guess_factor;
            const std::optional<double> found =
                remora::nth_smallest(distances, weights, rank, guess);
            ASSERT_EQ(found.has_value(), expected.has_value()) << "trial " << trial;
            if (expected) {
                EXPECT_EQ(*found, *expected) << "trial " << trial << ", guess x" << guess_factor;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Grid, RankSelection,
                         testing::Combine(testing::Values<std::size_t>(0, 40, 150, 1000),
                                          testing::Values<std::size_t>(1, 58), testing::Bool(),
                                          testing::Bool()));

} // namespace
