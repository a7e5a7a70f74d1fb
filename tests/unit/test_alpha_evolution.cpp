// The time-dependent alpha (viscosity.alpha_evolution = cullen_dehnen, density.hpp): it starts
// at its minimum, jumps to alpha_loc when the flow starts to converge faster, and decays back
// towards the minimum on tau = h / (decay c) once the convergence stops growing.
#include "remora/sph/density.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace remora {
namespace {

struct OneParticle {
    Particles particles{1};
    ViscosityConfig viscosity;
    OneParticle() {
        for (const Field field :
             {Field::smoothing_length, Field::sound_speed, Field::velocity_divergence,
              Field::previous_divergence, Field::alpha_update_time, Field::viscosity_alpha})
            particles.enable(field);
        particles[Field::smoothing_length][0] = 0.1;
        particles[Field::sound_speed][0] = 2.0;
        viscosity.alpha = 1.5;
        viscosity.alpha_evolution = {AlphaEvolution::cullen_dehnen, 0.05, 0.2};
    }
    double update(double time, double divergence) {
        particles[Field::velocity_divergence][0] = divergence;
        update_viscosity_alpha(particles, viscosity, time, ActiveSet::all(1));
        return particles[Field::viscosity_alpha][0];
    }
};

TEST(AlphaEvolution, RisesInAConvergingFlowAndDecaysAfter) {
    OneParticle particle;
    EXPECT_EQ(particle.update(0.0, 0.0), 0.05);
    // div v falls from 0 to -4 in 0.01: A = 400, (2h)^2 A = 16 against c^2 = 4.
    const double dt = 0.01;
    const double local = 1.5 * 16.0 / (16.0 + 4.0);
    EXPECT_NEAR(particle.update(dt, -4.0), local, 1e-15);
    // Steady convergence: no source, so alpha decays towards the minimum.
    const double decayed = 0.05 + (local - 0.05) * std::exp(-dt * 0.2 * 2.0 / 0.1);
    EXPECT_NEAR(particle.update(2.0 * dt, -4.0), decayed, 1e-15);
    // An expanding flow is no source either, however fast div v falls.
    EXPECT_LT(particle.update(3.0 * dt, 1.0), decayed);
    EXPECT_LT(particle.update(4.0 * dt, 0.5), decayed);
}

TEST(AlphaEvolution, NeverLeavesItsBounds) {
    OneParticle particle;
    double divergence = 0.0;
    for (int step = 0; step <= 200; ++step) {
        divergence -= step % 7 == 0 ? 1e6 : -3.0; // bursts of convergence
        const double alpha = particle.update(1e-3 * step, divergence);
        EXPECT_GE(alpha, 0.05);
        EXPECT_LE(alpha, 1.5);
    }
}

} // namespace
} // namespace remora
