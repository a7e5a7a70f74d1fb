// The drag experiment's pieces (issue 3), at reduced resolution so that each runs in seconds:
// the glass, the constant-velocity forcing against momentum conservation, the isolated clump,
// and hard cases that must run without numerical failure.
#include "remora/files/sha256.hpp"
#include "remora/ic/clump.hpp"
#include "remora/ic/drag_scene.hpp"
#include "remora/ic/glass.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/measure/diagnostics.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace remora {
namespace {

// drag_mach1.json with a 2000-particle medium, in internal units, glasses cached in /tmp.
Scene small_drag_scene(const char* name = "drag_mach1.json") {
    setenv("REMORA_GLASS_CACHE",
           (std::filesystem::temp_directory_path() / "remora-test-glass").c_str(), 1);
    Scene scene = load_scene(std::string(REMORA_SOURCE_DIR "/solver/scenes/") + name);
    auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    drag.medium.particles = 2000;
    scene.output.snapshot_times.clear();
    return units::to_internal_units(scene);
}

TEST(Glass, DensityScatterBelowTwoPercent) {
    GlassConfig config;
    config.density_scatter = 0.01;
    const Glass glass = make_glass(2000, config, 58);
    std::printf("glass of 2000: density scatter %.4f after %ld steps; neighbours %.1f +- %.1f\n",
                glass.quality.density_scatter, glass.quality.steps, glass.quality.neighbour_mean,
                glass.quality.neighbour_spread);
    EXPECT_LT(glass.quality.density_scatter, 0.02);
    EXPECT_LT(glass.quality.steps, config.max_steps);
}

TEST(Glass, CacheReturnsTheSameGlass) {
    const auto directory = std::filesystem::temp_directory_path() / "remora-glass-cache-test";
    std::filesystem::remove_all(directory);
    GlassConfig config;
    config.seed = 3;
    const Glass made = cached_glass(500, config, 40, directory);
    const Glass read = cached_glass(500, config, 40, directory);
    ASSERT_EQ(made.positions.size(), read.positions.size());
    EXPECT_FALSE(made.quality.from_cache);
    EXPECT_TRUE(read.quality.from_cache);
    for (std::size_t i = 0; i < made.positions.size(); ++i)
        EXPECT_EQ(made.positions[i], read.positions[i]);
    // Re-measured from a fresh h guess: agrees to the h iteration's tolerance (1e-6).
    EXPECT_NEAR(read.quality.density_scatter, made.quality.density_scatter, 1e-6);
    std::filesystem::remove_all(directory);
}

// The first reading measures the quality and records it beside the glass; later readings take
// the record, and a record that names other bytes than the glass file's is measured over.
TEST(Glass, CachedQualityIsTheMeasuredOne) {
    const auto directory = std::filesystem::temp_directory_path() / "remora-glass-quality-test";
    std::filesystem::remove_all(directory);
    GlassConfig config;
    config.seed = 4;
    cached_glass(500, config, 40, directory);
    const std::filesystem::path glass_file = glass_cache_file(directory, 500, config, 40);
    const std::filesystem::path record = glass_file.string() + ".quality.json";
    EXPECT_FALSE(std::filesystem::exists(record));
    const Glass measured = cached_glass(500, config, 40, directory);
    ASSERT_TRUE(std::filesystem::exists(record));
    const Glass recorded = cached_glass(500, config, 40, directory);
    EXPECT_EQ(recorded.quality.density_scatter, measured.quality.density_scatter);
    EXPECT_EQ(recorded.quality.neighbour_mean, measured.quality.neighbour_mean);
    EXPECT_EQ(recorded.quality.neighbour_spread, measured.quality.neighbour_spread);
    EXPECT_TRUE(recorded.quality.from_cache);

    nlohmann::json forged = nlohmann::json::parse(std::ifstream(record));
    EXPECT_EQ(forged["glass_sha256"], sha256_file_hex(glass_file));
    forged["glass_sha256"] = std::string(64, '0');
    forged["density_scatter"] = 0.5;
    std::ofstream(record) << forged.dump();
    const Glass remeasured = cached_glass(500, config, 40, directory);
    EXPECT_EQ(remeasured.quality.density_scatter, measured.quality.density_scatter);
    std::filesystem::remove_all(directory);
}

TEST(Clump, IsolatedClumpStaysBoundForThreeGyr) {
    Scene scene = small_drag_scene();
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    RelaxedClump clump = make_clump(scene, drag.clump, drag.mean_molecular_weight);
    const double radius_after_relaxation = clump.report.half_mass_radius;
    // Then 3 Gyr more without damping: bound, so its half-mass radius stays within 2x.
    Scene isolated = scene;
    isolated.box.periodic = false;
    isolated.initial_conditions = RegionsInitialConditions{};
    isolated.gravity.type = GravityType::clump;
    isolated.integrator.t_end = 3.0 / units::internal_time_gyr;
    Simulation simulation(isolated, std::move(clump.particles));
    integrate(simulation);
    std::vector<double> radii;
    const Particles& p = simulation.particles();
    double cx = 0, cy = 0, cz = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        cx += p[Field::position_x][i] / p.size();
        cy += p[Field::position_y][i] / p.size();
        cz += p[Field::position_z][i] / p.size();
    }
    for (std::size_t i = 0; i < p.size(); ++i)
        radii.push_back(std::hypot(p[Field::position_x][i] - cx, p[Field::position_y][i] - cy,
                                   p[Field::position_z][i] - cz));
    std::sort(radii.begin(), radii.end());
    const double half_mass = radii[radii.size() / 2];
    std::printf("clump half-mass radius %.4f Mpc after relaxation, %.4f Mpc 3 Gyr later\n",
                radius_after_relaxation, half_mass);
    EXPECT_LT(half_mass, 2.0 * radius_after_relaxation);
}

TEST(Clump, RepulsiveCoreMakesADiffuseClump) {
    // Eq. 14 pushes pairs apart within ~1.75 softening lengths: the relaxed clump is larger.
    Scene scene = small_drag_scene();
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    const RelaxedClump compact = make_clump(scene, drag.clump, drag.mean_molecular_weight);
    scene.gravity.law = SofteningLaw::repulsive;
    const RelaxedClump diffuse = make_clump(scene, drag.clump, drag.mean_molecular_weight);
    std::printf("half-mass radius: compact %.4f Mpc, diffuse (Eq. 14) %.4f Mpc\n",
                compact.report.half_mass_radius, diffuse.report.half_mass_radius);
    EXPECT_GT(diffuse.report.half_mass_radius, 1.5 * compact.report.half_mass_radius);
}

TEST(ConstantVelocity, HoldsTheClumpAndBalancesMomentum) {
    Scene scene = small_drag_scene();
    scene.clump_mode = ClumpMode::constant_velocity;
    scene.integrator.t_end = 0.3 / units::internal_time_gyr;
    Simulation simulation(scene, assemble_initial_conditions(scene));
    const Vector3 target = std::get<DragInitialConditions>(scene.initial_conditions).clump.velocity;
    const ConservedTotals before = conserved_totals(simulation.particles());
    double impulse = 0.0, worst_velocity_error = 0.0;
    integrate(simulation, [&](const Simulation& state, double dt, bool) {
        impulse += state.forcing_force()[0] * dt;
        const measure::ClumpSample sample =
            measure::sample_clump(state.particles(), scene.box, state.time(), {});
        for (int a = 0; a < 3; ++a)
            worst_velocity_error =
                std::max(worst_velocity_error, std::abs(sample.velocity[a] - target[a]));
    });
    const ConservedTotals after = conserved_totals(simulation.particles());
    const double momentum_change = after.momentum[0] - before.momentum[0];
    std::printf("constant velocity: worst |v_cm - V| = %.2e km/s; forcing impulse %.6e, total "
                "momentum change %.6e\n",
                worst_velocity_error, impulse, momentum_change);
    EXPECT_LT(worst_velocity_error, 1e-10 * target[0]);
    // The forcing is the only external force: what it injects is what the system gains, to
    // the round-off of the momentum sum (~1e-13 of sum m|v|).
    EXPECT_NEAR(momentum_change, impulse, 1e-9 * before.momentum_scale);
    EXPECT_GT(impulse, 0.0); // the gas drags, so holding the clump takes a push
}

TEST(CollisionlessClump, BarelySlowsDown) {
    // Without hydro between clump and gas only gravity acts on the clump, and with clump
    // gravity that is internal: the clump keeps its speed to round-off. With hydro the same
    // scene loses a few per cent of its speed in 0.3 Gyr.
    auto final_speed = [](bool collisionless) {
        Scene scene = small_drag_scene();
        scene.collisionless_clump = collisionless;
        scene.integrator.t_end = 0.3 / units::internal_time_gyr;
        Simulation simulation(scene, assemble_initial_conditions(scene));
        integrate(simulation);
        return measure::sample_clump(simulation.particles(), scene.box, simulation.time(), {})
            .speed;
    };
    const double collisionless = final_speed(true), hydrodynamic = final_speed(false);
    std::printf("speed after 0.3 Gyr from 500 km/s: collisionless %.6f, hydrodynamic %.3f km/s\n",
                collisionless, hydrodynamic);
    EXPECT_NEAR(collisionless, 500.0, 1e-6 * 500.0);
    EXPECT_LT(hydrodynamic, 0.99 * 500.0);
}

// Individual time steps slow the clump as global steps do: the speed it loses in 0.6 Gyr agrees
// to well within the seed-to-seed scatter of the drag (11% in R_eff, so about 22% in the
// force; results/speed_vs_error.md), with fewer particle updates.
TEST(IndividualTimeSteps, SlowTheClumpAsGlobalStepsDo) {
    auto run = [](TimeStepping stepping) {
        Scene scene = small_drag_scene();
        scene.integrator.time_stepping = stepping;
        scene.integrator.t_end = 0.6 / units::internal_time_gyr;
        Simulation simulation(scene, assemble_initial_conditions(scene));
        const double start =
            measure::sample_clump(simulation.particles(), scene.box, 0.0, {}).speed;
        integrate(simulation);
        const double loss =
            start -
            measure::sample_clump(simulation.particles(), scene.box, simulation.time(), {}).speed;
        std::printf("%s steps: the clump loses %.4f km/s in 0.6 Gyr; %ld steps, %.3g particle "
                    "updates\n",
                    stepping == TimeStepping::global ? "global" : "individual", loss,
                    simulation.steps(), static_cast<double>(simulation.particle_updates()));
        return std::pair{loss, simulation.particle_updates()};
    };
    const auto [global_loss, global_updates] = run(TimeStepping::global);
    const auto [individual_loss, individual_updates] = run(TimeStepping::individual);
    // Measured 2026-12-12: 51.63 km/s global, 52.45 individual (+1.6%), with 3.1 times fewer
    // updates. The bound, 5%, is under a quarter of the force's seed scatter.
    EXPECT_NEAR(individual_loss / global_loss, 1.0, 0.05);
    EXPECT_LT(individual_updates, global_updates);
}

// The two-phase switches of the scheme space (issue 10), which Sod and Sedov cannot exercise:
// phase decoupling (Pearce et al. 1999) takes the clump out of the hot particles' densities,
// and the clump's temperature floor holds it at 1e4 K; forces stay pairwise, so momentum is
// conserved to round-off.
TEST(TwoPhaseSwitches, DecouplingWithTheFloorKeepsMomentumAndTheClumpCold) {
    auto largest_hot_density = [](const Simulation& simulation) {
        const Particles& particles = simulation.particles();
        double largest = 0.0;
        for (std::size_t i = 0; i < particles.size(); ++i)
            if (particles[Field::phase][i] == 0.0)
                largest = std::max(largest, particles[Field::density][i]);
        return largest;
    };
    Scene scene = small_drag_scene();
    auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    drag.clump.preparation = ClumpPreparation::temperature_floor;
    const double coupled =
        largest_hot_density(Simulation(scene, assemble_initial_conditions(scene)));
    scene.sph.decoupling.type = DecouplingType::pearce1999;
    scene.integrator.t_end = 0.3 / units::internal_time_gyr;
    Simulation simulation(scene, assemble_initial_conditions(scene));
    const double decoupled = largest_hot_density(simulation);
    const ConservedTotals before = conserved_totals(simulation.particles());
    integrate(simulation);
    const ConservedTotals after = conserved_totals(simulation.particles());
    const double change =
        std::hypot(after.momentum[0] - before.momentum[0], after.momentum[1] - before.momentum[1],
                   after.momentum[2] - before.momentum[2]);
    std::printf("largest hot density %.4g coupled, %.4g decoupled; |dP| / sum m|v| = %.2e\n",
                coupled, decoupled, change / before.momentum_scale);
    // Coupled, a hot particle beside the clump counts its ~100 particles in its h and its
    // density; decoupled, it sums the medium alone. Measured 2026-12-13: 4658 coupled, 287
    // decoupled (the medium's mean is 277); 2774 when only the density sum left the clump out
    // and the h count did not.
    EXPECT_LT(decoupled, 0.2 * coupled);
    EXPECT_LT(change / before.momentum_scale, 1e-12);
    const double floor = units::internal_energy_from_temperature(
        drag.clump.temperature, drag.mean_molecular_weight, scene.eos.gamma);
    const double ceiling = units::internal_energy_from_temperature(
        drag.clump.cooling_below, drag.mean_molecular_weight, scene.eos.gamma);
    // Every clump particle is at the floor, or was heated past cooling_below within one step
    // (stripped into the hot flow), where the floor lets it go.
    const Particles& particles = simulation.particles();
    int at_floor = 0, clump = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles[Field::phase][i] != 1.0) continue;
        const double u = particles[Field::internal_energy][i];
        EXPECT_TRUE(u == floor || u >= ceiling) << "clump particle " << i << ": u = " << u;
        at_floor += u == floor;
        ++clump;
    }
    std::printf("%d of %d clump particles at the floor\n", at_floor, clump);
    EXPECT_GE(at_floor, 9 * clump / 10);
}

// Hard cases run without numerical failure and conserve momentum.
void run_hard_case(Scene scene, const char* label) {
    scene.integrator.t_end = 0.2 / units::internal_time_gyr;
    Simulation simulation(scene, assemble_initial_conditions(scene));
    const ConservedTotals before = conserved_totals(simulation.particles());
    ASSERT_NO_THROW(integrate(simulation));
    const ConservedTotals after = conserved_totals(simulation.particles());
    const double change =
        std::hypot(after.momentum[0] - before.momentum[0], after.momentum[1] - before.momentum[1],
                   after.momentum[2] - before.momentum[2]);
    std::printf("%s: %ld steps, |dP| / sum m|v| = %.2e\n", label, simulation.steps(),
                change / before.momentum_scale);
    EXPECT_LT(change / before.momentum_scale, 1e-12);
}

TEST(HardCases, MachTen) {
    Scene scene = small_drag_scene();
    std::get<DragInitialConditions>(scene.initial_conditions).clump.velocity = {4790.0, 0.0, 0.0};
    run_hard_case(scene, "Mach 10");
}

TEST(HardCases, DensityContrastTenThousand) {
    Scene scene = small_drag_scene();
    // Overdensity 0.1 against a clump core of ~1e3 times rho_crit.
    std::get<DragInitialConditions>(scene.initial_conditions).medium.overdensity = 0.1;
    run_hard_case(scene, "density contrast 1e4");
}

TEST(HardCases, FiveTimesTheMedium) {
    Scene scene = small_drag_scene();
    auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    drag.medium.particles = 5 * 2000;
    drag.medium.overdensity *= 5.0;
    run_hard_case(scene, "x5 medium");
}

} // namespace
} // namespace remora
