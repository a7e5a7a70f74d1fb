// The clump's own size (clump_tracker.hpp): the half-mass radius is the median distance from
// the centre of mass and the outer radius the largest, measured by minimum image, so that a
// clump astride the periodic boundary has the size it has in the middle of the box.
#include "remora/measure/clump_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using namespace remora;
using remora::measure::clump_size;
using remora::measure::sample_clump;

TEST(ClumpSize, IsTheMedianAndTheLargestDistance) {
    const measure::ClumpSize odd = clump_size({0.3, 0.1, 0.5, 0.2, 0.4});
    EXPECT_EQ(odd.half_mass_radius, 0.3);
    EXPECT_EQ(odd.outer_radius, 0.5);
    // An even count takes the element at size/2 in order, as the clump's record always has.
    const measure::ClumpSize even = clump_size({0.4, 0.1, 0.3, 0.2});
    EXPECT_EQ(even.half_mass_radius, 0.3);
    EXPECT_EQ(even.outer_radius, 0.4);
    EXPECT_THROW(clump_size({}), std::invalid_argument);
}

// Five equal clump particles on the x axis at offsets -0.2, -0.1, 0, 0.1, 0.3 from x0 (centre
// of mass x0 + 0.02), and one hot particle far away, which must not count.
Particles clump_on_axis(double x0, double box_size) {
    Particles particles(6);
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::mass, Field::smoothing_length, Field::phase})
        particles.enable(field);
    const double offsets[] = {-0.2, -0.1, 0.0, 0.1, 0.3};
    for (std::size_t i = 0; i < 5; ++i) {
        double x = x0 + offsets[i];
        x -= box_size * std::floor(x / box_size);
        particles[Field::position_x][i] = x;
        particles[Field::phase][i] = 1.0;
        particles[Field::mass][i] = 1.0;
    }
    particles[Field::position_x][5] = x0 + 0.5 * box_size;
    particles[Field::mass][5] = 1.0;
    return particles;
}

TEST(ClumpSample, SizeIsAboutTheCentreOfMassAcrossThePeriodicBoundary) {
    const Box box{{2.0, 2.0, 2.0}, true};
    // Distances from the centre of mass: 0.22, 0.12, 0.02, 0.08, 0.28.
    for (const double x0 : {1.0, 0.05}) {
        const measure::ClumpSample sample = sample_clump(clump_on_axis(x0, 2.0), box, 0.0, {});
        EXPECT_NEAR(sample.half_mass_radius, 0.12, 1e-12) << "x0 = " << x0;
        EXPECT_NEAR(sample.outer_radius, 0.28, 1e-12) << "x0 = " << x0;
    }
}

} // namespace
