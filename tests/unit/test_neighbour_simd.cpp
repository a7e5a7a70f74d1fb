// The neighbour search's eight-lane loops (remora/core/neighbour_simd.hpp) against their
// one-by-one forms: the same items kept, in the same order, with the same bits, for every count
// of items up to a few blocks of eight (so every tail length), in periodic and open boxes, with
// items at the thresholds, beyond them and NaN. Where the build does not target AVX-512 the
// dispatchers are the one-by-one forms, and the tests hold trivially.
#include "remora/core/neighbour_simd.hpp"

#include "support/same_bits.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace remora {
namespace {

using remora::testing::same_bits;

struct Columns {
    std::vector<std::uint32_t> index;
    std::vector<double> x, y, z, h;
};

// count particles in [-0.1, 1.1)^3 (some beyond a unit box, for the images), a few of them on
// a threshold or NaN.
Columns random_columns(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> position(-0.1, 1.1), smoothing_length(0.01, 0.2);
    Columns columns;
    for (std::size_t k = 0; k < count; ++k) {
        columns.index.push_back(static_cast<std::uint32_t>(count - 1 - k));
        columns.x.push_back(position(random));
        columns.y.push_back(position(random));
        columns.z.push_back(position(random));
        columns.h.push_back(smoothing_length(random));
    }
    // Differences exactly at the unit box's image threshold, 1/2: from particle 11 to 3, and
    // from the gather test's box centre to 8.
    if (count > 11) {
        columns.x[3] = 0.25;
        columns.x[8] = 0.75;
        columns.x[11] = 0.75;
    }
    if (count > 5) columns.y[5] = -0.0; // a signed zero
    if (count > 9) columns.z[9] = std::numeric_limits<double>::quiet_NaN();
    return columns;
}

Box box_of(bool periodic) {
    return {{1.0, 1.0, 1.0}, periodic};
}

class NeighbourSimd : public ::testing::TestWithParam<bool> {};

TEST_P(NeighbourSimd, GatherNearBoxKeepsWhatTheLoopKeeps) {
    const Box box = box_of(GetParam());
    const auto thresholds = box.image_thresholds();
    NearBox near{};
    for (int axis = 0; axis < 3; ++axis) {
        near.centre[axis] = 0.25;
        near.half_size[axis] = 0.1;
        near.length[axis] = box.size[axis];
        near.threshold[axis] = thresholds[axis];
    }
    near.radius_squared = 0.3 * 0.3;
    for (std::size_t count = 0; count <= 40; ++count) {
        const Columns in = random_columns(60, count);
        std::vector<std::uint32_t> order(in.index.rbegin(), in.index.rend());
        // The cell's particles are order[7, 7 + count), read through order.
        const CellParticles cell{order.data(), 7,           static_cast<std::uint32_t>(7 + count),
                                 in.x.data(),  in.y.data(), in.z.data(),
                                 in.h.data()};
        Columns expected, actual;
        for (Columns* out : {&expected, &actual}) {
            out->index.assign(count, 0);
            for (std::vector<double>* column : {&out->x, &out->y, &out->z, &out->h})
                column->assign(count, 0.0);
        }
        const std::size_t kept_expected =
            gather_near_box_one_by_one(cell, near,
                                       {expected.index.data(), expected.x.data(), expected.y.data(),
                                        expected.z.data(), expected.h.data()});
        const std::size_t kept =
            gather_near_box(cell, near,
                            {actual.index.data(), actual.x.data(), actual.y.data(), actual.z.data(),
                             actual.h.data()});
        ASSERT_EQ(kept, kept_expected) << count << " particles";
        for (std::size_t k = 0; k < kept; ++k) {
            EXPECT_EQ(actual.index[k], expected.index[k]);
            EXPECT_TRUE(
                same_bits(actual.x[k], expected.x[k]) && same_bits(actual.y[k], expected.y[k]) &&
                same_bits(actual.z[k], expected.z[k]) && same_bits(actual.h[k], expected.h[k]))
                << "kept particle " << k << " of " << count;
        }
    }
}

TEST_P(NeighbourSimd, KeepCandidatesKeepsWhatTheLoopKeeps) {
    for (std::size_t count = 0; count <= 40; ++count) {
        const Columns in = random_columns(count, 100 + count);
        std::vector<double> distance_squared(count);
        for (std::size_t k = 0; k < count; ++k)
            distance_squared[k] = 0.1 * (in.x[k] * in.x[k] + in.y[k] * in.y[k]);
        // The candidates' reaches, 0.02-0.4, and one exactly at its own reach.
        std::vector<double> reach(in.h);
        for (double& value : reach)
            value *= 2.0;
        if (count > 4) distance_squared[4] = 0.04; // exactly at the support
        if (count > 6) distance_squared[6] = std::numeric_limits<double>::quiet_NaN();
        if (count > 8) distance_squared[8] = reach[8] * reach[8];
        const std::uint32_t self = count > 2 ? in.index[2] : 0;
        const CandidateColumns candidates{in.index.data(), distance_squared.data(), reach.data(),
                                          count};
        struct Streams {
            std::vector<std::uint32_t> index, scatter_index;
            std::vector<double> distance, scatter_distance;
            explicit Streams(std::size_t size)
                : index(size), scatter_index(size), distance(size), scatter_distance(size) {}
            KeptPairs out() {
                return {index.data(), distance.data(), scatter_index.data(),
                        scatter_distance.data()};
            }
        } expected(count), actual(count);
        const KeptCounts counts_expected =
            keep_candidates_one_by_one(candidates, self, 0.04, expected.out());
        const KeptCounts counts = keep_candidates(candidates, self, 0.04, actual.out());
        ASSERT_EQ(counts.kept, counts_expected.kept) << count << " candidates";
        ASSERT_EQ(counts.scatter, counts_expected.scatter) << count << " candidates";
        for (std::size_t k = 0; k < counts.kept; ++k) {
            EXPECT_EQ(actual.index[k], expected.index[k]);
            EXPECT_TRUE(same_bits(actual.distance[k], expected.distance[k]));
        }
        for (std::size_t k = 0; k < counts.scatter; ++k) {
            EXPECT_EQ(actual.scatter_index[k], expected.scatter_index[k]);
            EXPECT_TRUE(same_bits(actual.scatter_distance[k], expected.scatter_distance[k]));
        }
    }
}

TEST_P(NeighbourSimd, DistancesFromParticleGiveTheLoopsBits) {
    const Box box = box_of(GetParam());
    for (std::size_t count = 0; count <= 40; ++count) {
        const Columns particles = random_columns(60, 200 + count);
        std::vector<std::uint32_t> neighbours(count);
        for (std::size_t k = 0; k < count; ++k)
            neighbours[k] = static_cast<std::uint32_t>((7 * k + 3) % 60);
        std::vector<PositionRecord> positions;
        for (std::size_t k = 0; k < particles.x.size(); ++k)
            positions.push_back({particles.x[k], particles.y[k], particles.z[k], 0.0});
        std::vector<double> expected(count), actual(count);
        distances_from_particle_one_by_one(positions.data(), 11, neighbours.data(), count, box,
                                           expected.data());
        distances_from_particle(positions.data(), 11, neighbours.data(), count, box, actual.data());
        for (std::size_t k = 0; k < count; ++k)
            EXPECT_TRUE(same_bits(actual[k], expected[k]))
                << "neighbour " << k << " of " << count << ": " << actual[k] << " against "
                << expected[k];
    }
}

INSTANTIATE_TEST_SUITE_P(PeriodicAndOpen, NeighbourSimd, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                             return info.param ? "periodic" : "open";
                         });

} // namespace
} // namespace remora
