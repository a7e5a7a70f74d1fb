// The force loop's pack in eight lanes (remora/sph/neighbour_pack.hpp) against its one-by-one
// form: every column the same, bit for bit, for every neighbour count up to a few blocks of
// eight (so every tail length), in periodic and open boxes, with separations at the image
// threshold, a signed zero and NaN, the padding of the last block included; and that padding a
// copy of the block's first neighbour. Where the build does not target AVX-512 the dispatcher is
// the one-by-one form, and the test holds trivially.
#include "remora/sph/neighbour_pack.hpp"

#include "support/same_bits.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <string>
#include <vector>

namespace remora {
namespace {

using remora::testing::same_bits;

// count records in [-0.1, 1.1)^3 (some beyond a unit box, for the images), each field drawn
// apart, a few of them on a threshold, a signed zero or NaN.
std::vector<ParticleRecord> random_records(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> position(-0.1, 1.1), value(-2.0, 2.0);
    std::vector<ParticleRecord> records(count);
    for (ParticleRecord& record : records)
        record = {position(random), position(random), position(random), value(random),
                  value(random),    value(random),    value(random),    value(random),
                  value(random),    value(random),    value(random),    value(random)};
    // x_11 - x_3 is exactly the unit box's image threshold, 1/2.
    records[3].x = 0.25;
    records[11].x = 0.75;
    records[5].y = -0.0;
    records[9].z = std::numeric_limits<double>::quiet_NaN();
    records[7].pressure = std::numeric_limits<double>::quiet_NaN();
    return records;
}

using Column = std::vector<double> PackedNeighbours::*;
const std::pair<Column, const char*> packed_columns[] = {
    {&PackedNeighbours::dx, "dx"},
    {&PackedNeighbours::dy, "dy"},
    {&PackedNeighbours::dz, "dz"},
    {&PackedNeighbours::dvx, "dvx"},
    {&PackedNeighbours::dvy, "dvy"},
    {&PackedNeighbours::dvz, "dvz"},
    {&PackedNeighbours::distance, "distance"},
    {&PackedNeighbours::mass, "mass"},
    {&PackedNeighbours::h, "h"},
    {&PackedNeighbours::density, "density"},
    {&PackedNeighbours::pressure, "pressure"},
    {&PackedNeighbours::sound_speed, "sound_speed"},
    {&PackedNeighbours::viscosity_factor, "viscosity_factor"},
};

class NeighbourPack : public ::testing::TestWithParam<bool> {};

TEST_P(NeighbourPack, LanesGiveTheLoopsBits) {
    const Box box{{1.0, 1.0, 1.0}, GetParam()};
    const std::vector<ParticleRecord> records = random_records(60, 17);
    for (std::size_t count = 0; count <= 40; ++count) {
        std::vector<std::uint32_t> neighbours(count);
        std::vector<double> distances(count);
        for (std::size_t k = 0; k < count; ++k) {
            neighbours[k] = static_cast<std::uint32_t>((7 * k + 3) % 60);
            distances[k] = 0.01 * static_cast<double>(k + 1);
        }
        PackedNeighbours expected, actual;
        expected.reserve(count);
        actual.reserve(count);
        const NeighbourRows rows{neighbours, distances.data()};
        const std::size_t lanes = whole_blocks(count);
        EXPECT_EQ(pack_neighbours_one_by_one(records, box, 11, rows, expected), lanes);
        EXPECT_EQ(pack_neighbours(records, box, 11, rows, actual), lanes);
        for (const auto& [column, name] : packed_columns)
            for (std::size_t k = 0; k < lanes; ++k)
                EXPECT_TRUE(same_bits((actual.*column)[k], (expected.*column)[k]))
                    << name << " of neighbour " << k << " of " << count << ": "
                    << (actual.*column)[k] << " against " << (expected.*column)[k];
        // The last block's lanes beyond the count repeat its first neighbour, for the pair
        // function to run over without a tail.
        for (const auto& [column, name] : packed_columns)
            for (std::size_t k = count; k < lanes; ++k)
                EXPECT_TRUE(
                    same_bits((expected.*column)[k], (expected.*column)[lanes - pack_block]))
                    << name << " of padding lane " << k << " of " << count;
    }
}

INSTANTIATE_TEST_SUITE_P(PeriodicAndOpen, NeighbourPack, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                             return info.param ? "periodic" : "open";
                         });

} // namespace
} // namespace remora
