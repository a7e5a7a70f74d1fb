// The neighbour search against brute force over a parameter grid (particle count, smoothing
// length spread, periodic or open), in the style of Cornerstone's findneighbors test; and the
// Verlet list, whose reused pairs must equal brute force whenever covers() accepts them.
#include "remora/core/neighbours.hpp"
#include "remora/core/verlet_list.hpp"
#include "remora/sph/smoothing_length.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

namespace remora {
namespace {

Particles random_particles(std::size_t count, double h_mean, double h_spread, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Particles particles(count);
    for (const Field f :
         {Field::position_x, Field::position_y, Field::position_z, Field::smoothing_length})
        particles.enable(f);
    for (std::size_t i = 0; i < count; ++i) {
        particles[Field::position_x][i] = unit(random);
        particles[Field::position_y][i] = 0.8 * unit(random); // a non-cubic box
        particles[Field::position_z][i] = unit(random);
        particles[Field::smoothing_length][i] =
            h_mean * (1.0 + h_spread * (2.0 * unit(random) - 1.0));
    }
    return particles;
}

std::set<std::uint32_t> brute_force(const Particles& particles, const Box& box, std::size_t i) {
    std::set<std::uint32_t> result;
    const auto& h = particles[Field::smoothing_length];
    for (std::size_t j = 0; j < particles.size(); ++j) {
        if (j == i) continue;
        double r_squared = 0.0;
        for (int a = 0; a < 3; ++a) {
            const Field f = a == 0   ? Field::position_x
                            : a == 1 ? Field::position_y
                                     : Field::position_z;
            double d = particles[f][i] - particles[f][j];
            if (box.periodic) d -= box.size[a] * std::round(d / box.size[a]);
            r_squared += d * d;
        }
        const double support = 2.0 * std::max(h[i], h[j]);
        if (r_squared < support * support) result.insert(static_cast<std::uint32_t>(j));
    }
    return result;
}

using GridCase = std::tuple<std::size_t, double, double, bool>; // N, h, spread, periodic

class NeighbourSearch : public ::testing::TestWithParam<GridCase> {};

TEST_P(NeighbourSearch, MatchesBruteForce) {
    const auto [count, h_mean, spread, periodic] = GetParam();
    const Box box{{1.0, 0.8, 1.0}, periodic};
    const Particles particles = random_particles(count, h_mean, spread, 17 + count);
    CellGrid grid;
    grid.build(particles, box, h_mean);
    NeighbourList list;
    build_neighbour_list(particles, box, grid, list);
    ASSERT_EQ(list.size(), count);
    for (std::size_t i = 0; i < count; ++i) {
        const std::set<std::uint32_t> found(list.indices.begin() + list.offsets[i],
                                            list.indices.begin() + list.offsets[i + 1]);
        ASSERT_EQ(found.size(), list.count(i)) << "duplicate neighbour of " << i;
        ASSERT_EQ(found, brute_force(particles, box, i)) << "particle " << i;
    }
}

TEST_P(NeighbourSearch, CandidatesCoverEveryParticleWithinRadius) {
    const auto [count, h_mean, spread, periodic] = GetParam();
    const Box box{{1.0, 0.8, 1.0}, periodic};
    const Particles particles = random_particles(count, h_mean, spread, 5 + count);
    CellGrid grid;
    grid.build(particles, box, 0.5 * h_mean);
    const double radius = std::min(3.0 * h_mean, grid.max_radius());
    for (std::size_t i = 0; i < count; i += 7) {
        std::multiset<std::uint32_t> candidates;
        grid.for_each_candidate(particles[Field::position_x][i], particles[Field::position_y][i],
                                particles[Field::position_z][i], radius,
                                [&](std::uint32_t j) { candidates.insert(j); });
        for (const std::uint32_t j : candidates)
            ASSERT_EQ(candidates.count(j), 1u);
        Particles probe = particles;
        std::fill(probe[Field::smoothing_length].begin(), probe[Field::smoothing_length].end(),
                  0.5 * radius);
        for (const std::uint32_t j : brute_force(probe, box, i))
            ASSERT_TRUE(candidates.count(j)) << j;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Grid, NeighbourSearch,
    ::testing::Combine(::testing::Values(std::size_t{1}, std::size_t{50}, std::size_t{800}),
                       ::testing::Values(0.02, 0.06, 0.12), // 2 h_max < half the box
                       ::testing::Values(0.0, 0.5), ::testing::Bool()));

// The interacting pairs a reused list yields, per particle, checked against brute force.
void expect_brute_force_pairs(const Particles& particles, const Box& box, VerletList& verlet) {
    NeighbourList interacting;
    verlet.select_interacting(particles, ActiveSet::all(particles.size()), interacting);
    ASSERT_EQ(interacting.size(), particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const std::set<std::uint32_t> found(interacting.indices.begin() + interacting.offsets[i],
                                            interacting.indices.begin() +
                                                interacting.offsets[i + 1]);
        ASSERT_EQ(found.size(), interacting.count(i)) << "duplicate neighbour of " << i;
        ASSERT_EQ(found, brute_force(particles, box, i)) << "particle " << i;
    }
}

// Moves every particle by a random vector of the given length and wraps it into the box.
void displace(Particles& particles, const Box& box, double length, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        double d[3] = {normal(random), normal(random), normal(random)};
        const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        int axis = 0;
        for (const Field f : {Field::position_x, Field::position_y, Field::position_z}) {
            double& x = particles[f][i];
            x = x + length * d[axis] / norm;
            x = box.periodic ? box.wrap(x, axis) : x;
            ++axis;
        }
    }
}

// The smooth rule: under the neighbour count each particle's N_SPH-th neighbour sits exactly
// at 2h, where "within 2h" is a rounding tie between the list's distances and brute force's
// (its pair adds nothing: W and dW/dr vanish there). test_neighbour_count_rule.cpp checks
// that rule on the list.
SphConfig verlet_test_config() {
    SphConfig config;
    config.smoothing_length_rule = SmoothingLengthRule::weighted_count;
    config.neighbours = 40;
    config.h_tolerance = 1e-8;
    return config;
}

// periodic, skin, displacement in units of skin * mean h.
using VerletCase = std::tuple<bool, double, double>;

class VerletReuse : public ::testing::TestWithParam<VerletCase> {};

// The path a step takes: solve h on the reused list, check covers(), select the pairs. A small
// displacement must be accepted and then give exactly the brute-force pairs; a displacement of
// several skins must be refused, so that the test can fail both ways.
TEST_P(VerletReuse, AcceptedListGivesBruteForcePairs) {
    const auto [periodic, skin, displacement] = GetParam();
    const Box box{{1.0, 0.8, 1.0}, periodic};
    Particles particles = random_particles(1500, 0.05, 0.0, 29);
    const SphConfig config = verlet_test_config();
    CellGrid grid;
    solve_smoothing_lengths(particles, box, config, grid, 0, ActiveSet::all(particles.size()));
    const auto& h = particles[Field::smoothing_length];
    const double h_mean = std::accumulate(h.begin(), h.end(), 0.0) / static_cast<double>(h.size());
    grid.build(particles, box, 1.5 * (1.0 + skin) * h_mean);
    VerletList verlet;
    EXPECT_FALSE(verlet.covers(particles, box)); // nothing built yet
    verlet.build(particles, box, grid, skin);
    displace(particles, box, displacement * skin * h_mean, 31);
    const bool solved = solve_smoothing_lengths_in_list(particles, box, config, verlet,
                                                        ActiveSet::all(particles.size()));
    const bool covered = solved && verlet.covers(particles, box);
    EXPECT_EQ(covered, displacement < 1.0) << "displacement " << displacement << " skins";
    if (covered) expect_brute_force_pairs(particles, box, verlet);
}

INSTANTIATE_TEST_SUITE_P(Grid, VerletReuse,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(0.1, 0.3),
                                            ::testing::Values(0.05, 0.2, 4.0)));

// The list's distances for the current positions, by brute force, for tests that set h by
// hand rather than solve it.
void measure_list_distances(const Particles& particles, const Box& box, VerletList& verlet) {
    const NeighbourList& pairs = verlet.pairs();
    for (std::size_t i = 0; i < pairs.size(); ++i)
        for (std::uint64_t k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
            double r_squared = 0.0;
            int axis = 0;
            for (const Field f : {Field::position_x, Field::position_y, Field::position_z}) {
                const double d =
                    box.separation(particles[f][i], particles[f][pairs.indices[k]], axis++);
                r_squared += d * d;
            }
            verlet.distances()[k] = std::sqrt(r_squared);
        }
}

// A clump of its own phase, with smoothing lengths below the medium's, moving as a whole keeps
// the list: the bound measures each group against its own mean motion (verlet_list.cpp).
// Measured as one group, the same move is refused. The move, 0.02, is within the medium's
// skin, 0.3 max(0.05, mean h 0.046) on each side, and beyond what one group allows: the
// clump's deviation from the common mean, 0.9 of the move, counts twice, 0.036 against the
// clump's skin of 2 x 0.3 x 0.046 = 0.028 (ListReach: a skin in the typical h).
TEST(VerletReuse, ClumpMovingAsAWholeKeepsItsList) {
    const Box box{{1.0, 0.8, 1.0}, true};
    Particles particles = random_particles(2000, 0.05, 0.0, 37);
    particles.enable(Field::phase);
    std::mt19937_64 random(41);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const std::size_t clump = 200; // the last 200, in a cube of side 0.1, with h = 0.01
    const double h_clump = 0.01, skin = 0.3;
    for (std::size_t i = particles.size() - clump; i < particles.size(); ++i) {
        particles[Field::position_x][i] = 0.5 + 0.05 * unit(random);
        particles[Field::position_y][i] = 0.4 + 0.05 * unit(random);
        particles[Field::position_z][i] = 0.5 + 0.05 * unit(random);
        particles[Field::phase][i] = 1.0;
        particles[Field::smoothing_length][i] = h_clump;
    }
    CellGrid grid;
    grid.build(particles, box, 1.5 * (1.0 + skin) * 0.05);
    VerletList verlet;
    verlet.build(particles, box, grid, skin);
    for (std::size_t i = particles.size() - clump; i < particles.size(); ++i)
        particles[Field::position_x][i] += 0.02;
    measure_list_distances(particles, box, verlet);
    ASSERT_TRUE(verlet.covers(particles, box));
    expect_brute_force_pairs(particles, box, verlet);
    std::fill(particles[Field::phase].begin(), particles[Field::phase].end(), 0.0);
    EXPECT_FALSE(verlet.covers(particles, box));
}

// Particles 7, 7 + spacing, ...: count of them, moved by move along x from where they were at
// the build.
struct ChosenMove {
    std::size_t count, spacing;
    double move;
};

// A list built with the skin, then every particle moved by 0.012 at random and the chosen ones
// instead as chosen says; the list's distances are measured anew.
VerletList build_then_move(Particles& particles, const Box& box, double skin,
                           const ChosenMove& chosen, std::uint64_t seed) {
    CellGrid grid;
    grid.build(particles, box, 1.5 * (1.0 + skin) * 0.05);
    VerletList verlet;
    verlet.build(particles, box, grid, skin);
    const Particles at_build = particles;
    displace(particles, box, 0.012, seed);
    for (std::size_t n = 0; n < chosen.count; ++n) {
        const std::size_t i = chosen.spacing * n + 7;
        for (const Field f : {Field::position_x, Field::position_y, Field::position_z})
            particles[f][i] = at_build[f][i];
        particles[Field::position_x][i] = box.wrap(at_build[Field::position_x][i] + chosen.move, 0);
    }
    measure_list_distances(particles, box, verlet);
    return verlet;
}

// The fastest movers at the build, VerletList::wide_fraction of the particles, get a wide
// reach (verlet_list.hpp). They move by 0.02 and the rest by 0.012, and the list is kept and
// gives the brute-force pairs. Against a narrow skin of 2 x 0.3 x max(h, mean h), 0.03 to
// 0.036, a mover's deviation counted twice (0.04) would end the list, and so would a narrow
// particle's bound if it counted the movers' (0.012 + 0.02); a wide skin is twice the narrow
// one or more. When every particle has the same velocity the build cannot tell the movers, and
// the same moves are refused.
TEST(VerletReuse, FastMoversGetAWideReach) {
    const Box box{{1.0, 0.8, 1.0}, true};
    const double skin = 0.3, move = 0.02;
    for (const bool movers_foreseen : {true, false}) {
        Particles particles = random_particles(1500, 0.05, 0.2, 43);
        for (const Field f : {Field::velocity_x, Field::velocity_y, Field::velocity_z})
            particles.enable(f);
        const auto movers = static_cast<std::size_t>(VerletList::wide_fraction * 1500);
        ASSERT_GT(movers, 0u);
        const std::size_t spacing = 1500 / movers;
        auto& vx = particles[Field::velocity_x];
        for (std::size_t n = 0; n < movers; ++n)
            vx[spacing * n + 7] = movers_foreseen ? 1.0 : 0.0;
        VerletList verlet = build_then_move(particles, box, skin, {movers, spacing, move}, 47);
        EXPECT_EQ(verlet.covers(particles, box), movers_foreseen);
        if (movers_foreseen) expect_brute_force_pairs(particles, box, verlet);
    }
}

// The estimate that sizes a first build, against the pairs counted. Its cells hold about 13
// particles here, and a particle's own cell counts it: an excess of about one in 13.
TEST(CellGrid, ExpectedPairsMatchTheCountedOnes) {
    const Box box{{1.0, 0.8, 1.0}, true};
    const Particles particles = random_particles(3000, 0.05, 0.0, 61);
    const std::vector<double> reach(particles.size(), 0.15);
    CellGrid grid;
    grid.build(particles, box, 0.15);
    std::size_t counted = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
        for (std::size_t j = 0; j < particles.size(); ++j) {
            double r_squared = 0.0;
            int axis = 0;
            for (const Field f : {Field::position_x, Field::position_y, Field::position_z}) {
                const double d = box.separation(particles[f][i], particles[f][j], axis++);
                r_squared += d * d;
            }
            counted += j != i && r_squared < reach[i] * reach[i];
        }
    const double ratio = grid.expected_pairs(reach) / static_cast<double>(counted);
    std::printf("expected pairs / counted: %.3f\n", ratio);
    EXPECT_GT(ratio, 0.95);
    EXPECT_LT(ratio, 1.2);
}

// A small group moving as a whole through a large one at rest is wide (verlet_list.hpp): its
// speed against the mean of all ranks it first. The large group moves by 0.012 at random and
// the small one by 0.04 along x, beyond the narrow skin of 2 x 0.3 x max(h, mean h), 0.03 to
// 0.036, that the large group's bound would need for the small one's motion, and within the
// wide one. The list is kept and gives the brute-force pairs. Without the group's speed in the
// ranking the small group stays narrow and the move is refused.
TEST(VerletReuse, GroupMovingThroughAnotherIsWide) {
    const Box box{{1.0, 0.8, 1.0}, true};
    const double skin = 0.3, move = 0.04;
    Particles particles = random_particles(1500, 0.05, 0.2, 53);
    for (const Field f : {Field::velocity_x, Field::velocity_y, Field::velocity_z, Field::phase})
        particles.enable(f);
    const std::size_t members = 15, spacing = 100;
    ASSERT_LE(members, static_cast<std::size_t>(VerletList::wide_fraction * 1500));
    for (std::size_t n = 0; n < members; ++n) {
        particles[Field::phase][spacing * n + 7] = 1.0;
        particles[Field::velocity_x][spacing * n + 7] = 1.0;
    }
    VerletList verlet = build_then_move(particles, box, skin, {members, spacing, move}, 59);
    ASSERT_TRUE(verlet.covers(particles, box));
    expect_brute_force_pairs(particles, box, verlet);
}

} // namespace
} // namespace remora
