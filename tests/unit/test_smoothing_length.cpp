// Smoothing lengths under the kernel-weighted rules (weighted_count, mass): the solved h gives
// the target count to the stated tolerance, respects the floor, and a bounded iteration that
// cannot converge stops with a message naming the particle. The study's neighbour_count rule
// has its own tests (test_neighbour_count_rule.cpp).
#include "remora/core/health.hpp"
#include "remora/core/kernel.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/sph/smoothing_length.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace remora {
namespace {

// N_i(h) by brute force over all particles, with the minimum image.
double weighted_count(const Particles& particles, const Box& box, std::size_t i, double h) {
    double sum = 0.0;
    for (std::size_t j = 0; j < particles.size(); ++j)
        sum += kernel::shape(testing::minimum_image_distance(particles, box, i, j) / h);
    return 32.0 / 3.0 * sum;
}

Scene weighted_count_scene() {
    Scene scene = testing::periodic_box_scene();
    scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count;
    return scene;
}

Particles prepared(const Scene& scene, std::size_t count) {
    Particles particles = testing::random_hot_particles(scene, count, 0.0, 11);
    for (const Field field : fields_for(scene))
        particles.enable(field);
    return particles;
}

TEST(SmoothingLength, ReachesTargetCountToTolerance) {
    Scene scene = weighted_count_scene();
    scene.sph.neighbours = 50;
    scene.sph.h_tolerance = 1e-8;
    Particles particles = prepared(scene, 2000);
    CellGrid grid;
    const SmoothingLengthStats stats = solve_smoothing_lengths(
        particles, scene.box, scene.sph, grid, 0, ActiveSet::all(particles.size()));
    EXPECT_LE(stats.max_iterations, scene.sph.h_max_iterations);
    for (std::size_t i = 0; i < particles.size(); i += 37) {
        const double count =
            weighted_count(particles, scene.box, i, particles[Field::smoothing_length][i]);
        EXPECT_NEAR(count, 50.0, 50.0 * 1e-8) << "particle " << i;
    }
}

// The mass rule, (4 pi/3)(2h)^3 rho_i = N_SPH m_i, on unequal masses; and the weighted count's
// h exactly where the masses are equal.
TEST(SmoothingLength, MassRuleHoldsTheMassInTheSupport) {
    Scene scene = weighted_count_scene();
    scene.sph.neighbours = 50;
    scene.sph.h_tolerance = 1e-8;
    scene.sph.smoothing_length_rule = SmoothingLengthRule::mass;
    Particles particles = prepared(scene, 2000);
    CellGrid grid;
    solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 0,
                            ActiveSet::all(particles.size()));
    int differ = 0;
    for (std::size_t i = 0; i < particles.size(); i += 37) {
        const double h = particles[Field::smoothing_length][i];
        double density = 0.0;
        for (std::size_t j = 0; j < particles.size(); ++j)
            density +=
                particles[Field::mass][j] *
                kernel::value(testing::minimum_image_distance(particles, scene.box, i, j), h);
        const double held = 4.0 * std::numbers::pi / 3.0 * std::pow(2.0 * h, 3) * density /
                            particles[Field::mass][i];
        EXPECT_NEAR(held, 50.0, 50.0 * 1e-8) << "particle " << i;
        differ += std::abs(weighted_count(particles, scene.box, i, h) - 50.0) > 1.0;
    }
    EXPECT_GT(differ, 10); // with masses in [0.5, 1.5] m, the weighted count's h is another
}

TEST(SmoothingLength, MassRuleIsTheCountRuleForEqualMasses) {
    Scene scene = weighted_count_scene();
    scene.sph.neighbours = 50;
    Particles counted = prepared(scene, 2000);
    for (double& mass : counted[Field::mass])
        mass = 1.0 / 2000.0;
    Particles weighed = counted;
    CellGrid grid;
    solve_smoothing_lengths(counted, scene.box, scene.sph, grid, 0, ActiveSet::all(2000));
    scene.sph.smoothing_length_rule = SmoothingLengthRule::mass;
    solve_smoothing_lengths(weighed, scene.box, scene.sph, grid, 0, ActiveSet::all(2000));
    EXPECT_EQ(counted[Field::smoothing_length], weighed[Field::smoothing_length]);
}

TEST(SmoothingLength, FloorIsRespected) {
    Scene scene = weighted_count_scene();
    scene.sph.neighbours = 40;
    scene.sph.h_min = 0.09; // above most solutions for 2000 particles in a unit box
    Particles particles = prepared(scene, 2000);
    CellGrid grid;
    solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 0,
                            ActiveSet::all(particles.size()));
    int at_floor = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double h = particles[Field::smoothing_length][i];
        ASSERT_GE(h, 0.09);
        if (h == 0.09) {
            ++at_floor;
            EXPECT_GE(weighted_count(particles, scene.box, i, h), 40.0 * (1.0 - 1e-6));
        }
    }
    EXPECT_GT(at_floor, 100);
}

TEST(SmoothingLength, NonConvergenceStopsNamingTheParticle) {
    Scene scene = weighted_count_scene();
    scene.sph.h_max_iterations = 1;
    Particles particles = prepared(scene, 500);
    CellGrid grid;
    try {
        solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 7,
                                ActiveSet::all(particles.size()));
        FAIL() << "expected a NumericalError";
    } catch (const NumericalError& error) {
        EXPECT_EQ(error.step, 7);
        EXPECT_EQ(error.quantity, "smoothing_length");
        EXPECT_NE(std::string(error.what()).find("did not converge in 1 iterations"),
                  std::string::npos);
        EXPECT_NE(std::string(error.what()).find("particle id"), std::string::npos);
    }
}

} // namespace
} // namespace remora
