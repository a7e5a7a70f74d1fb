// The remora rule (remoras.hpp): a hot particle that keeps with the clump is counted once it
// has outstayed the crossing time 2 r / (f V); gas at rest, which the clump sweeps past, never
// is; and the path file follows the longest-trapped particle.
#include "remora/measure/remoras.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

using namespace remora;
using remora::measure::ClumpSample;
using remora::measure::RemoraRule;
using remora::measure::RemoraTracker;

constexpr double clump_speed = 1.0, h_hot = 0.1;

// Particle 0 is the clump (phase 1) at x = V t; particle 1 rides along 0.15 behind it, with
// its velocity; particle 2 sits at rest on the clump's path at x = 0.5.
Particles scene_at(double time) {
    Particles particles(3);
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::phase})
        particles.enable(field);
    for (std::size_t i = 0; i < 3; ++i)
        particles.ids()[i] = i;
    particles[Field::phase][0] = 1.0;
    const double x[] = {clump_speed * time, clump_speed * time - 0.15, 0.5};
    const double vx[] = {clump_speed, clump_speed, 0.0};
    for (std::size_t i = 0; i < 3; ++i) {
        particles[Field::position_x][i] = x[i] + 5.0;
        particles[Field::velocity_x][i] = vx[i];
    }
    return particles;
}

ClumpSample clump_at(double time) {
    ClumpSample clump;
    clump.time = time;
    clump.position = {clump_speed * time + 5.0, 0.0, 0.0};
    clump.velocity = {clump_speed, 0.0, 0.0};
    clump.relative_velocity = clump.velocity;
    clump.speed = clump_speed;
    clump.mean_h_hot = h_hot;
    return clump;
}

TEST(RemoraTracker, CountsTheRiderOnceItOutstaysTheCrossingTimeAndNeverTheStillGas) {
    const Box box{{20.0, 20.0, 20.0}, true};
    const RemoraRule main{2.0, 1.0}; // r = 0.2, dwell 2 r / V = 0.4
    RemoraTracker tracker(2, remora::measure::remora_rules(main), 0.0,
                          remora::OutputUnits(remora::UnitSystemName::code));
    const double dt = 0.01;
    long before_dwell = -1, after_dwell = -1;
    for (int step = 1; step <= 100; ++step) {
        const double time = step * dt;
        const long count = tracker.update(scene_at(time), box, clump_at(time), dt);
        if (step == 39) before_dwell = count;
        if (step == 42) after_dwell = count;
    }
    EXPECT_EQ(before_dwell, 0);
    EXPECT_EQ(after_dwell, 1) << "the rider, not the particle at rest the clump passes";
    const auto summary = tracker.summary();
    EXPECT_EQ(summary["max"], 1);
    EXPECT_EQ(summary["final"], 1);
    // Counted from the dwell, t = 0.4 (to within a step), to 1.0: a time mean of 0.6.
    EXPECT_NEAR(summary["mean"].get<double>(), 0.6, 0.011);
    EXPECT_EQ(summary["path"]["particle_id"], 1);
    EXPECT_TRUE(summary["path"]["remora"]);
    // The variant with half the speed fraction needs twice the dwell, 0.8: also reached.
    ASSERT_EQ(summary["variants"].size(), 4u);
    EXPECT_EQ(summary["variants"][3]["speed_fraction"], 0.5);
    EXPECT_EQ(summary["variants"][3]["final"], 1);
    // The variant with radius 1.5 h_hot = 0.15 leaves the rider on its edge outside.
    EXPECT_EQ(summary["variants"][0]["max"], 0);

    const auto file = std::filesystem::temp_directory_path() / "remora_path_test.csv";
    tracker.write_path_csv(file);
    std::ifstream stream(file);
    std::string line;
    long lines = 0;
    while (std::getline(stream, line))
        ++lines;
    EXPECT_EQ(lines, 101) << "a header and one row per step for the rider";
    std::filesystem::remove(file);
}

} // namespace
