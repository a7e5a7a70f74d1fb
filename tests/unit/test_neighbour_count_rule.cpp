// The study's smoothing-length rule (sph.smoothing_length_rule = neighbour_count): exactly
// N_SPH other particles within 2h_i for every particle above the floor, by brute force over all
// pairs; on a lattice, where whole shells tie, h lands exactly on a shell; on the Verlet list
// of later steps as on the first cell search; and next to a dense clump, where the kernel-
// weighted count gives another h.
#include "remora/core/kernel.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/sph/smoothing_length.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace remora {
namespace {

// Others within radius of i (self excluded), with the minimum image.
int others_within(const Particles& particles, const Box& box, std::size_t i, double radius) {
    int count = 0;
    for (std::size_t j = 0; j < particles.size(); ++j)
        count += j != i && testing::minimum_image_distance(particles, box, i, j) < radius;
    return count;
}

// Every particle above the floor has exactly N_SPH others within 2h: none at a distance a hair
// below 2h beyond N_SPH - 1 (the N_SPH-th sits at 2h itself), N_SPH within a hair above it.
void expect_exact_counts(const Particles& particles, const Box& box, const SphConfig& sph) {
    const auto target = static_cast<int>(sph.neighbours);
    constexpr double hair = 1e-12; // relative: distances carry rounding of order 1e-16
    int checked = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double h = particles[Field::smoothing_length][i];
        if (h <= sph.h_min) {
            EXPECT_GE(others_within(particles, box, i, 2.0 * h * (1.0 + hair)), target)
                << "particle " << i << " at the floor";
            continue;
        }
        ASSERT_EQ(others_within(particles, box, i, 2.0 * h * (1.0 + hair)), target)
            << "particle " << i << ", h = " << h;
        ASSERT_EQ(others_within(particles, box, i, 2.0 * h * (1.0 - hair)), target - 1)
            << "particle " << i << ", h = " << h;
        ++checked;
    }
    EXPECT_GT(checked, 0);
}

Particles prepared(const Scene& scene, Particles particles) {
    for (const Field field : fields_for(scene))
        particles.enable(field);
    return particles;
}

Scene neighbour_count_scene(double neighbours) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.smoothing_length_rule = SmoothingLengthRule::neighbour_count;
    scene.sph.neighbours = neighbours;
    return scene;
}

TEST(NeighbourCountRule, ExactlyNSphOthersWithinTwoHInARandomBox) {
    const Scene scene = neighbour_count_scene(58);
    Particles particles = prepared(scene, testing::random_hot_particles(scene, 2000, 0.0, 5));
    CellGrid grid;
    const SmoothingLengthStats stats = solve_smoothing_lengths(
        particles, scene.box, scene.sph, grid, 0, ActiveSet::all(particles.size()));
    EXPECT_EQ(stats.max_iterations, 1); // a selection, no iteration
    expect_exact_counts(particles, scene.box, scene.sph);
}

// A simple cubic lattice of spacing a: the shells hold 6, 12, 8, 6, 24 ... neighbours at a,
// sqrt 2 a, sqrt 3 a, 2a, sqrt 5 a, so that 32 neighbours end exactly on the shell at 2a and
// 56 on the one at sqrt 5 a. h is half that radius, tied shells and all.
TEST(NeighbourCountRule, LandsOnTheShellOfALattice) {
    constexpr int cells = 12;
    constexpr double spacing = 1.0 / cells;
    for (const auto& [neighbours, radius] :
         {std::pair{32.0, 2.0 * spacing}, std::pair{56.0, std::sqrt(5.0) * spacing}}) {
        const Scene scene = neighbour_count_scene(neighbours);
        Particles lattice = testing::random_hot_particles(scene, cells * cells * cells, 0.0, 1);
        for (int n = 0; n < cells * cells * cells; ++n) {
            lattice[Field::position_x][n] = (n % cells + 0.5) * spacing;
            lattice[Field::position_y][n] = (n / cells % cells + 0.5) * spacing;
            lattice[Field::position_z][n] = (n / (cells * cells) + 0.5) * spacing;
        }
        Particles particles = prepared(scene, lattice);
        CellGrid grid;
        solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 0,
                                ActiveSet::all(particles.size()));
        for (std::size_t i = 0; i < particles.size(); i += 97) {
            EXPECT_NEAR(particles[Field::smoothing_length][i], 0.5 * radius, 1e-14)
                << "N_SPH " << neighbours << ", particle " << i;
            EXPECT_EQ(others_within(particles, scene.box, i, radius * (1.0 + 1e-9)),
                      static_cast<int>(neighbours));
        }
    }
}

// 2 000 hot particles and a clump of 100 in a sphere of radius 0.02, at the floor h_min =
// 0.01: a hot particle near the clump counts the clump's particles one by one, where the
// weighted count weighs them by W near its centre, so the two rules part there.
Particles hot_box_with_clump(const Scene& scene) {
    Particles hot = testing::random_hot_particles(scene, 2000, 0.3, 9);
    Particles particles(2100);
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::mass, Field::internal_energy})
        particles.enable(field);
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double mass = hot[Field::mass][0];
    for (std::size_t i = 0; i < particles.size(); ++i) {
        particles.ids()[i] = i + 1;
        const bool in_clump = i >= 2000;
        for (const Field field : {Field::position_x, Field::position_y, Field::position_z,
                                  Field::velocity_x, Field::velocity_y, Field::velocity_z}) {
            particles[field][i] = in_clump ? 0.0 : hot[field][i];
        }
        particles[Field::mass][i] = in_clump ? mass : hot[Field::mass][i];
        particles[Field::internal_energy][i] = in_clump ? 1e-3 : hot[Field::internal_energy][i];
        if (!in_clump) continue;
        double offset[3];
        do {
            for (double& component : offset)
                component = unit(random);
        } while (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2] > 1.0);
        particles[Field::position_x][i] = 0.5 + 0.02 * offset[0];
        particles[Field::position_y][i] = 0.5 + 0.02 * offset[1];
        particles[Field::position_z][i] = 0.5 + 0.02 * offset[2];
        particles[Field::velocity_x][i] = 0.5;
    }
    return particles;
}

TEST(NeighbourCountRule, ExactNextToADenseClumpWhereTheRulesDiffer) {
    Scene scene = neighbour_count_scene(58);
    scene.sph.h_min = 0.01;
    const Particles initial = prepared(scene, hot_box_with_clump(scene));
    Particles counted = initial;
    CellGrid grid;
    solve_smoothing_lengths(counted, scene.box, scene.sph, grid, 0, ActiveSet::all(2100));
    expect_exact_counts(counted, scene.box, scene.sph);

    Scene weighted = scene;
    weighted.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count;
    Particles weighed = initial;
    solve_smoothing_lengths(weighed, weighted.box, weighted.sph, grid, 0, ActiveSet::all(2100));
    // Hot particles whose 2h holds clump particles: the largest relative difference in h.
    double largest_difference = 0.0;
    for (std::size_t i = 0; i < 2000; ++i) {
        const double distance_to_clump =
            std::hypot(initial[Field::position_x][i] - 0.5, initial[Field::position_y][i] - 0.5,
                       initial[Field::position_z][i] - 0.5);
        if (distance_to_clump > 2.0 * counted[Field::smoothing_length][i]) continue;
        largest_difference =
            std::max(largest_difference, std::abs(weighed[Field::smoothing_length][i] /
                                                      counted[Field::smoothing_length][i] -
                                                  1.0));
    }
    // 100 clump particles beside ~58 others: the rules give h differing by tens of per cent.
    EXPECT_GT(largest_difference, 0.1);
}

// Later steps solve h on the Verlet list (verlet_list.hpp): after the particles have moved for
// several steps without a rebuild, every h is still exactly the brute-force one.
TEST(NeighbourCountRule, ExactOnTheVerletListOfLaterSteps) {
    Scene scene = neighbour_count_scene(58);
    scene.sph.h_min = 0.01;
    Simulation simulation(scene, hot_box_with_clump(scene));
    const long builds_at_start = simulation.neighbour_list_builds();
    for (int step = 0; step < 8; ++step)
        simulation.step(simulation.next_timestep().dt);
    EXPECT_LT(simulation.neighbour_list_builds() - builds_at_start, 8); // the list was kept
    expect_exact_counts(simulation.particles(), scene.box, scene.sph);
}

} // namespace
} // namespace remora
