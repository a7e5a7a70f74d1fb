// Pearce et al. (1999) phase decoupling in the density sum, and the clump's temperature floor:
// a hot particle leaves its cold neighbours out, a cold particle keeps every neighbour; the
// floor resets gas below its ceiling and leaves hotter gas alone.
#include "remora/core/kernel.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/thermal_floor.hpp"

#include <gtest/gtest.h>

namespace remora {
namespace {

// Three particles on a line, 0.5 apart, h = 1: a hot one between a cold and a hot one.
struct ThreeParticles {
    Particles particles{3};
    NeighbourList list;
    ThreeParticles() {
        for (const Field field : {Field::mass, Field::smoothing_length, Field::density,
                                  Field::neighbour_count, Field::internal_energy})
            particles.enable(field);
        const double u[] = {1.0, 100.0, 100.0}; // cold, hot, hot
        for (std::size_t i = 0; i < 3; ++i) {
            particles[Field::mass][i] = 1.0 + static_cast<double>(i);
            particles[Field::smoothing_length][i] = 1.0;
            particles[Field::internal_energy][i] = u[i];
        }
        // Every pair, with its distance.
        list.offsets = {0, 2, 4, 6};
        list.indices = {1, 2, 0, 2, 0, 1};
        list.distances = {0.5, 1.0, 0.5, 0.5, 1.0, 0.5};
    }
};

TEST(PhaseDecoupling, HotParticlesLeaveColdNeighboursOut) {
    ThreeParticles three;
    SphConfig sph;
    const PhaseDecoupling decoupling{10.0, 2.0};
    compute_density(three.particles, three.list, sph, ActiveSet::all(3), decoupling);
    const auto& density = three.particles[Field::density];
    const double w0 = kernel::value(0.0, 1.0), w_half = kernel::value(0.5, 1.0),
                 w_one = kernel::value(1.0, 1.0);
    EXPECT_DOUBLE_EQ(density[0], 1.0 * w0 + 2.0 * w_half + 3.0 * w_one); // cold: all
    EXPECT_DOUBLE_EQ(density[1], 2.0 * w0 + 3.0 * w_half);               // hot: no cold
    EXPECT_DOUBLE_EQ(density[2], 3.0 * w0 + 2.0 * w_half);
    // Without decoupling the same sums include everyone.
    compute_density(three.particles, three.list, sph, ActiveSet::all(3), std::nullopt);
    EXPECT_DOUBLE_EQ(density[1], 2.0 * w0 + 1.0 * w_half + 3.0 * w_half);
}

TEST(TemperatureFloor, ResetsGasBelowTheCeilingOnly) {
    Particles particles{3};
    particles.enable(Field::internal_energy);
    particles[Field::internal_energy] = {0.5, 5.0, 50.0};
    const TemperatureFloor floor(1.0, 10.0);
    floor.apply(particles, ActiveSet::all(3));
    EXPECT_EQ(particles[Field::internal_energy][0], 1.0);
    EXPECT_EQ(particles[Field::internal_energy][1], 1.0);
    EXPECT_EQ(particles[Field::internal_energy][2], 50.0);
}

} // namespace
} // namespace remora
