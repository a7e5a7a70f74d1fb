// The grad-h factors f_i = [1 + h_i/(3 sigma_i) d sigma_i/dh_i]^-1 (Springel & Hernquist 2002)
// against a central difference of sigma_i(h) summed by brute force, under both h rules, in a
// random box with unequal masses; and f = 1 at the h floor.
#include "remora/core/kernel.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/smoothing_length.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace remora {
namespace {

// sigma_i(h) = sum_j w_j W(r_ij, h), self included; w_j = m_j or 1.
double sigma(const Particles& particles, const Box& box, std::size_t i, double h, bool by_mass) {
    double sum = 0.0;
    for (std::size_t j = 0; j < particles.size(); ++j)
        sum += (by_mass ? particles[Field::mass][j] : 1.0) *
               kernel::value(testing::minimum_image_distance(particles, box, i, j), h);
    return sum;
}

// 1500 random particles of unequal masses in the unit box with h solved, density summed and
// the grad-h factors computed, under the scene's rule and floor.
Particles with_factors(const Scene& scene) {
    Particles particles = testing::random_hot_particles(scene, 1500, 0.0, 5);
    for (const Field field : fields_for(scene))
        particles.enable(field);
    const ActiveSet all = ActiveSet::all(particles.size());
    CellGrid grid;
    NeighbourList list;
    solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 0, all);
    build_neighbour_list(particles, scene.box, grid, list);
    compute_density(particles, list, scene.sph, all);
    compute_grad_h_factors(particles, list, scene.sph, all);
    return particles;
}

Scene grad_h_scene() {
    Scene scene = testing::periodic_box_scene();
    scene.sph.neighbours = 40;
    scene.sph.force_form = ForceForm::split;
    scene.sph.grad_h = true;
    scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count; // a smooth rule
    return scene;
}

class GradHFactors : public ::testing::TestWithParam<SmoothingLengthRule> {};

TEST_P(GradHFactors, MatchCentralDifferenceOfTheRuleDensity) {
    Scene scene = grad_h_scene();
    scene.sph.smoothing_length_rule = GetParam();
    const Particles particles = with_factors(scene);
    const bool by_mass = GetParam() == SmoothingLengthRule::mass;
    double largest_departure = 0.0; // from f = 1: random positions make it far from small
    for (std::size_t i = 0; i < particles.size(); i += 29) {
        const double h = particles[Field::smoothing_length][i];
        // Step 1e-4 h: the difference's error is O(1e-8) of the slope, far below the bound.
        const double step = 1e-4 * h;
        const double slope = (sigma(particles, scene.box, i, h + step, by_mass) -
                              sigma(particles, scene.box, i, h - step, by_mass)) /
                             (2.0 * step);
        const double expected =
            1.0 / (1.0 + h / (3.0 * sigma(particles, scene.box, i, h, by_mass)) * slope);
        EXPECT_NEAR(particles[Field::grad_h_factor][i], expected, 1e-6 * expected)
            << "particle " << i;
        largest_departure = std::max(largest_departure, std::abs(expected - 1.0));
    }
    EXPECT_GT(largest_departure, 0.05); // the factors differ from 1 enough to be tested
}

INSTANTIATE_TEST_SUITE_P(Rules, GradHFactors,
                         ::testing::Values(SmoothingLengthRule::weighted_count,
                                           SmoothingLengthRule::mass),
                         [](const auto& info) {
                             return info.param == SmoothingLengthRule::weighted_count
                                        ? "weighted_count"
                                        : "mass";
                         });

TEST(GradHFactors, OneAtTheFloor) {
    Scene scene = grad_h_scene();
    scene.sph.h_min = 0.2; // above every solution for 1500 particles in a unit box
    const Particles particles = with_factors(scene);
    for (const double factor : particles[Field::grad_h_factor])
        EXPECT_EQ(factor, 1.0);
}

} // namespace
} // namespace remora
