// Individual time steps: the power-of-two bins (time_bins.hpp) and the Saitoh-Makino limiter
// that assigns them (step_assignment.hpp).
#include "remora/core/active_set.hpp"
#include "remora/core/health.hpp"
#include "remora/integrate/step_assignment.hpp"
#include "remora/integrate/time_bins.hpp"

#include <gtest/gtest.h>

#include <random>

namespace remora {
namespace {

TEST(TimeBins, BinIsTheLongestPowerOfTwoStepWithinTheLimit) {
    TimeBins bins(1, 4, 2);
    bins.start_block(1.0);
    EXPECT_EQ(bins.bin_for(1.0), 0);
    EXPECT_EQ(bins.bin_for(2.0), 0);
    EXPECT_EQ(bins.bin_for(0.6), 1);
    EXPECT_EQ(bins.bin_for(0.5), 1);
    EXPECT_EQ(bins.bin_for(0.26), 2);
    EXPECT_EQ(bins.bin_for(1.0 / 16), 4);
    EXPECT_EQ(bins.bin_for(0.06), 5); // beyond max_bin: the caller reports it
}

TEST(TimeBins, StepsStartOnAMultipleOfTheirLength) {
    TimeBins bins(1, 4, 2); // 16 ticks
    bins.start_block(1.0);
    bins.start_step(0, 4); // one tick
    bins.advance_to(bins.next_end());
    EXPECT_EQ(bins.now(), 1);
    EXPECT_EQ(bins.aligned(0), 4); // at tick 1 only one-tick steps may start
    bins.advance_to(2);
    EXPECT_EQ(bins.aligned(0), 3);
    bins.advance_to(8);
    EXPECT_EQ(bins.aligned(0), 1);
    EXPECT_EQ(bins.aligned(2), 2);
}

// Random bins, re-drawn at every step's end: every particle's steps tile the block, each
// sub-step ends at least one step, and the block ends synchronised.
TEST(TimeBins, RandomStepsTileTheBlockExactly) {
    constexpr std::size_t count = 200;
    constexpr int max_bin = 6;
    TimeBins bins(count, max_bin, 2);
    bins.start_block(3.0);
    std::mt19937 random(7);
    std::vector<double> covered(count, 0.0);
    std::vector<std::size_t> steps_taken(count, 0);
    int sub_steps = 0;
    while (!bins.synchronised()) {
        for (std::size_t i = 0; i < count; ++i)
            if (bins.ends_now(i)) {
                bins.start_step(i, bins.aligned(static_cast<int>(random() % (max_bin + 1))));
                covered[i] += bins.step_length(i);
                ++steps_taken[i];
            }
        const std::int64_t end = bins.next_end();
        ASSERT_GT(end, bins.now());
        bins.advance_to(end);
        std::size_t ending = 0;
        for (std::size_t i = 0; i < count; ++i)
            ending += bins.ends_now(i) ? 1 : 0;
        EXPECT_GE(ending, 1u);
        ++sub_steps;
    }
    for (std::size_t i = 0; i < count; ++i)
        EXPECT_EQ(covered[i], 3.0) << "particle " << i << " took " << steps_taken[i] << " steps";
    EXPECT_EQ(bins.time_in_block(), 3.0);
    EXPECT_LE(sub_steps, 1 << max_bin);
}

TEST(TimeBins, ShortenCutsAStepToTheNextEndOfTheShorterBin) {
    TimeBins bins(2, 4, 2); // 16 ticks
    bins.start_block(1.0);
    bins.start_step(0, 0);
    bins.start_step(1, 2);
    bins.advance_to(bins.next_end());
    ASSERT_EQ(bins.now(), 4);
    bins.start_step(1, 4);
    bins.advance_to(bins.next_end());
    ASSERT_EQ(bins.now(), 5);
    bins.start_step(1, 4);
    EXPECT_FALSE(bins.shorten(0, 0)); // no shorter
    EXPECT_TRUE(bins.shorten(0, 2));  // ends of 4-tick steps: 8
    EXPECT_EQ(bins.next_end(), 6);    // particle 1 still ends first
    bins.advance_to(8);
    EXPECT_TRUE(bins.ends_now(0));
    EXPECT_EQ(bins.step_length(0), 0.5);
    EXPECT_EQ(bins.since_midpoint(0), 0.25);
    EXPECT_EQ(bins.bin(0), 2);
}

// A row of particles, each the neighbour of the next; particle 0's own limit is 64 times
// shorter than the others'.
struct Row {
    static constexpr std::size_t count = 8;
    Particles particles{count};
    NeighbourList neighbours;
    Scene scene;

    Row() {
        for (const Field field :
             {Field::smoothing_length, Field::sound_speed, Field::max_viscous_mu,
              Field::acceleration_x, Field::acceleration_y, Field::acceleration_z,
              Field::internal_energy, Field::internal_energy_rate})
            particles.enable(field);
        for (std::size_t i = 0; i < count; ++i) {
            particles.ids()[i] = 100 + i;
            particles[Field::smoothing_length][i] = 1.0;
            particles[Field::sound_speed][i] = i == 0 ? 64.0 : 1.0;
            particles[Field::internal_energy][i] = 1.0;
        }
        scene.integrator.courant = 1.0;
        scene.viscosity.alpha = 0.0; // the Courant limit is then h / c
        scene.viscosity.beta = 0.0;
        neighbours.offsets.push_back(0);
        for (std::size_t i = 0; i < count; ++i) {
            if (i > 0) neighbours.indices.push_back(static_cast<std::uint32_t>(i - 1));
            if (i + 1 < count) neighbours.indices.push_back(static_cast<std::uint32_t>(i + 1));
            neighbours.offsets.push_back(neighbours.indices.size());
        }
    }
};

TEST(StepAssignment, LimiterGradesBinsAlongTheRow) {
    Row row;
    TimeBins bins(Row::count, 8, 2);
    bins.start_block(1.0);
    StepAssignment assignment;
    const auto& shortened = assignment.assign(bins, ActiveSet::all(Row::count), row.neighbours,
                                              row.particles, row.scene, 0);
    EXPECT_TRUE(shortened.empty());
    // Particle 0 needs bin 6; each step along the row may be 4 times longer than the last.
    const int expected[Row::count] = {6, 4, 2, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < Row::count; ++i)
        EXPECT_EQ(bins.bin(i), expected[i]) << "particle " << i;
}

// The short limit at the row's far end: each raise reaches particles the pass has already
// left behind, so the limiter must come back to them.
TEST(StepAssignment, LimiterGradesBinsBackAlongTheRow) {
    Row row;
    row.particles[Field::sound_speed][0] = 1.0;
    row.particles[Field::sound_speed][Row::count - 1] = 64.0;
    TimeBins bins(Row::count, 8, 2);
    bins.start_block(1.0);
    StepAssignment assignment;
    assignment.assign(bins, ActiveSet::all(Row::count), row.neighbours, row.particles, row.scene,
                      0);
    const int expected[Row::count] = {0, 0, 0, 0, 0, 2, 4, 6};
    for (std::size_t i = 0; i < Row::count; ++i)
        EXPECT_EQ(bins.bin(i), expected[i]) << "particle " << i;
}

TEST(StepAssignment, AParticleStartingAShortStepWakesItsNeighbours) {
    Row row;
    row.particles[Field::sound_speed][0] = 1.0; // every particle in bin 0 at first
    TimeBins bins(Row::count, 8, 2);
    bins.start_block(1.0);
    StepAssignment assignment;
    assignment.assign(bins, ActiveSet::all(Row::count), row.neighbours, row.particles, row.scene,
                      0);
    for (std::size_t i = 0; i < Row::count; ++i)
        ASSERT_EQ(bins.bin(i), 0);
    // Mid-block, particle 0 alone starts again with a limit 256 times shorter (as if a shock
    // had reached it): its neighbour 1 must be cut to 4 times its step, at the next end of
    // that bin.
    bins.shorten(0, 8);
    bins.advance_to(bins.next_end());
    ASSERT_TRUE(bins.ends_now(0));
    row.particles[Field::sound_speed][0] = 256.0;
    ActiveSet starting;
    starting.select(Row::count, [](std::size_t i) { return i == 0; });
    const auto& shortened =
        assignment.assign(bins, starting, row.neighbours, row.particles, row.scene, 1);
    EXPECT_EQ(bins.bin(0), 8);
    ASSERT_EQ(shortened.size(), 1u);
    EXPECT_EQ(shortened[0].particle, 1u);
    EXPECT_EQ(shortened[0].former_length, 1.0);
    EXPECT_EQ(bins.bin(1), 6);
    EXPECT_EQ(bins.step_length(1), 4.0 / 256);
    EXPECT_EQ(bins.bin(2), 0); // woken in turn only when particle 1 starts its next step
}

TEST(StepAssignment, ALimitBeyondTheDeepestBinNamesTheParticle) {
    Row row;
    row.particles[Field::sound_speed][3] = 1e4;
    TimeBins bins(Row::count, 8, 2);
    bins.start_block(1.0);
    StepAssignment assignment;
    try {
        assignment.assign(bins, ActiveSet::all(Row::count), row.neighbours, row.particles,
                          row.scene, 12);
        FAIL() << "expected a NumericalError";
    } catch (const NumericalError& error) {
        EXPECT_EQ(error.particle_id, 103u);
        EXPECT_EQ(error.step, 12);
        EXPECT_EQ(error.quantity, "time_step");
        EXPECT_NE(std::string(error.what()).find("shortest step"), std::string::npos)
            << error.what();
    }
}

} // namespace
} // namespace remora
