// The 3D Sod shock tube against the exact Riemann solution (solver/scenes/sod.json), at two
// resolutions: L1 errors of density, velocity and pressure at t = 0.2 within tolerances set
// from our own convergence run, errors that fall with resolution, and total energy conserved;
// with global and with individual time steps, to the same tolerances.
#include "remora/analytic/riemann.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/measure/diagnostics.hpp"
#include "remora/measure/shock_tube_errors.hpp"
#include "remora/spec/ideal_gas.hpp"
#include "remora/spec/scene_file.hpp"
#include "support/scheme_variants.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>

namespace remora {
namespace {

struct SodErrors {
    double density = 0, velocity = 0, pressure = 0;
    double energy_drift = 0;
    double star_pressure = 0; // mean P between the rarefaction's tail and the contact
    std::size_t particles = 0;
};

using testing::SchemeVariant;

const SchemeVariant study_scheme{"study", [](Scene&) {}};
const SchemeVariant split_force_form{"split",
                                     [](Scene& scene) { scene.sph.force_form = ForceForm::split; }};

// Lattice spacing of the dense side in units of the tube's cross-section 0.25 / cells;
// N_SPH as in sod.json unless given.
SodErrors run_sod(int dense_cells_across, std::optional<double> neighbours = std::nullopt,
                  TimeStepping stepping = TimeStepping::global,
                  const SchemeVariant& variant = study_scheme) {
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/sod.json");
    if (neighbours) scene.sph.neighbours = *neighbours;
    scene.integrator.time_stepping = stepping;
    variant.apply(scene);
    const double spacing = 0.25 / dense_cells_across;
    std::get<RegionsInitialConditions>(scene.initial_conditions).particle_mass =
        std::pow(spacing, 3);
    scene.output.snapshot_times.clear();
    Simulation simulation(scene, assemble_initial_conditions(scene));
    const ConservedTotals initial = conserved_totals(simulation.particles());
    integrate(simulation);
    const ConservedTotals final = conserved_totals(simulation.particles());

    const Particles& particles = simulation.particles();
    // Away from the mirrored interface at x = 0 (= 2), whose waves stay outside the scene's
    // window, 0.6 < x < 1.4.
    const measure::ShockTubeErrors l1 = measure::shock_tube_errors(
        particles, scene.shock_tube.value(), scene.eos.gamma, simulation.time());
    SodErrors errors{l1.density, l1.velocity, l1.pressure, 0.0, 0.0, l1.particles};
    const analytic::RiemannSolution exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, scene.eos.gamma);
    std::size_t star_particles = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double x = particles[Field::position_x][i];
        // At t = 0.2 the exact tail is at x = 0.966 and the contact at x = 1.168.
        if (x > 1.0 && x < 1.12) {
            errors.star_pressure +=
                ideal_gas_pressure(scene.eos.gamma, particles[Field::density][i],
                                   particles[Field::internal_energy][i]);
            ++star_particles;
        }
    }
    errors.star_pressure /= static_cast<double>(star_particles);
    errors.energy_drift =
        std::abs(final.total_energy() - initial.total_energy()) / initial.total_energy();
    std::printf("Sod, N_SPH %g, %d dense cells across (%zu particles), %s steps, %s scheme: "
                "L1 rho %.4e, "
                "v %.4e, P %.4e; energy drift %.2e; star-state P %.4f (exact %.4f); %ld steps, "
                "%.3g particle updates\n",
                scene.sph.neighbours, dense_cells_across, particles.size(),
                stepping == TimeStepping::global ? "global" : "individual", variant.name.c_str(),
                errors.density, errors.velocity, errors.pressure, errors.energy_drift,
                errors.star_pressure, exact.star_pressure(), simulation.steps(),
                static_cast<double>(simulation.particle_updates()));
    return errors;
}

struct L1Bounds {
    double density, velocity, pressure;
};

// Both resolutions within their bounds, every error falling with resolution, and total energy
// to 1e-4: the leapfrog conserves it to O(dt^2), and 1e-4 is 4x the largest measured drift.
void expect_convergence(const SodErrors& low, const SodErrors& high, const L1Bounds& low_bounds,
                        const L1Bounds& high_bounds) {
    EXPECT_LT(low.density, low_bounds.density);
    EXPECT_LT(low.velocity, low_bounds.velocity);
    EXPECT_LT(low.pressure, low_bounds.pressure);
    EXPECT_LT(high.density, high_bounds.density);
    EXPECT_LT(high.velocity, high_bounds.velocity);
    EXPECT_LT(high.pressure, high_bounds.pressure);
    EXPECT_LT(high.density, low.density);
    EXPECT_LT(high.velocity, low.velocity);
    EXPECT_LT(high.pressure, low.pressure);
    EXPECT_LT(low.energy_drift, 1e-4);
    EXPECT_LT(high.energy_drift, 1e-4);
}

// One test per stepping, so that each resolution runs once in it (ctest runs every test in its
// own process).
class Sod : public ::testing::TestWithParam<TimeStepping> {};

TEST_P(Sod, ConvergesToExactSolutionAndConservesEnergy) {
    // Tolerances: 1.25 x the L1 errors of our convergence run (2026-12-12, N_SPH = 100,
    // 12 and 18 dense cells across, global steps): rho 1.60e-2 / 1.18e-2, v 2.46e-2 /
    // 1.84e-2, P 2.15e-2 / 1.57e-2, energy drift 2.3e-5 / 1.5e-5. Individual steps must meet
    // the same.
    expect_convergence(run_sod(12, std::nullopt, GetParam()), run_sod(18, std::nullopt, GetParam()),
                       {2.0e-2, 3.1e-2, 2.7e-2}, {1.5e-2, 2.3e-2, 2.0e-2});
}

INSTANTIATE_TEST_SUITE_P(TimeSteps, Sod,
                         ::testing::Values(TimeStepping::global, TimeStepping::individual),
                         [](const auto& info) {
                             return info.param == TimeStepping::global ? "global" : "individual";
                         });

// The split force form (sph.force_form, GADGET-2's and SWIFT's) at its own tolerances:
// 1.25 x the L1 errors of its convergence run (2026-12-12, 12 and 18 cells across): rho
// 1.455e-2 / 1.068e-2, v 2.263e-2 / 1.718e-2, P 1.954e-2 / 1.418e-2, energy drift 2.3e-5 /
// 1.5e-5 (each below the symmetrised form's).
TEST(SodSplitForceForm, ConvergesToExactSolutionAndConservesEnergy) {
    expect_convergence(run_sod(12, std::nullopt, TimeStepping::global, split_force_form),
                       run_sod(18, std::nullopt, TimeStepping::global, split_force_form),
                       {1.82e-2, 2.83e-2, 2.44e-2}, {1.34e-2, 2.15e-2, 1.77e-2});
}

// Issue 10's formulations, each at its own tolerances: 1.25 x the L1 errors of its convergence
// run (2026-12-12, 12 and 18 dense cells across, global steps), given here as measured.
struct VariantTolerances {
    const char* name;
    L1Bounds measured_low, measured_high;
};
const VariantTolerances variant_tolerances[] = {
    {"split_grad_h", {1.344e-2, 2.129e-2, 1.666e-2}, {9.123e-3, 1.588e-2, 1.131e-2}},
    {"signal_velocity_balsara", {1.625e-2, 2.378e-2, 2.165e-2}, {1.191e-2, 1.784e-2, 1.573e-2}},
    {"cullen_dehnen", {1.504e-2, 3.386e-2, 2.116e-2}, {1.138e-2, 2.590e-2, 1.555e-2}},
    {"pressure_energy", {1.494e-2, 2.206e-2, 2.050e-2}, {1.132e-2, 1.790e-2, 1.540e-2}},
    {"conduction", {2.200e-2, 2.894e-2, 2.605e-2}, {1.593e-2, 2.188e-2, 1.959e-2}},
};

L1Bounds with_margin(const L1Bounds& measured) {
    return {1.25 * measured.density, 1.25 * measured.velocity, 1.25 * measured.pressure};
}

// The study's h rule (sph.smoothing_length_rule = neighbour_count) at its own tolerances:
// 1.25 x the L1 errors of its convergence run (2026-12-17, N_SPH = 100, 12 and 18 dense cells
// across, global steps), given here as measured; energy drift 2.3e-5 / 1.5e-5, star-state P
// 0.297 / 0.303 (exact 0.294). Each error lies below the weighted count's (sod.json).
const SchemeVariant neighbour_count_rule{"neighbour_count", [](Scene& scene) {
                                             scene.sph.smoothing_length_rule =
                                                 SmoothingLengthRule::neighbour_count;
                                         }};

TEST(SodNeighbourCountRule, ConvergesToExactSolutionAndConservesEnergy) {
    const L1Bounds measured_low{1.528e-2, 2.354e-2, 1.865e-2};
    const L1Bounds measured_high{1.076e-2, 1.670e-2, 1.310e-2};
    expect_convergence(run_sod(12, std::nullopt, TimeStepping::global, neighbour_count_rule),
                       run_sod(18, std::nullopt, TimeStepping::global, neighbour_count_rule),
                       with_margin(measured_low), with_margin(measured_high));
}

class SodFormulation : public ::testing::TestWithParam<SchemeVariant> {};

TEST_P(SodFormulation, ConvergesToExactSolutionAndConservesEnergy) {
    const SchemeVariant& variant = GetParam();
    const auto* tolerances =
        std::find_if(std::begin(variant_tolerances), std::end(variant_tolerances),
                     [&](const VariantTolerances& entry) { return entry.name == variant.name; });
    ASSERT_NE(tolerances, std::end(variant_tolerances)) << "no tolerances for " << variant.name;
    expect_convergence(run_sod(12, std::nullopt, TimeStepping::global, variant),
                       run_sod(18, std::nullopt, TimeStepping::global, variant),
                       with_margin(tolerances->measured_low),
                       with_margin(tolerances->measured_high));
}

INSTANTIATE_TEST_SUITE_P(Scheme, SodFormulation,
                         ::testing::ValuesIn(testing::single_phase_variants()),
                         [](const auto& info) { return testing::variant_name(info.param); });

// Why sod.json uses N_SPH = 100 (results/README.md): at the drag scene's N_SPH = 58 the
// lattice, stretched along x by the rarefaction, leaves a zeroth-order error that resolution
// does not remove. Measured 2026-12-12: star-state P 0.361 and 0.362 against the exact 0.294
// at 12 and 18 cells across, L1 rho 2.22e-2 and 2.26e-2. The test pins the bias's existence
// (> 10%) and its resistance to resolution (L1 falls by < 10%), so that a scheme or IC change
// that removes it shows here.
TEST(SodLatticeBias, FiftyEightNeighboursLeaveIt) {
    const SodErrors low = run_sod(12, 58.0);
    const SodErrors high = run_sod(18, 58.0);
    const double exact =
        analytic::RiemannSolution({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 5.0 / 3.0).star_pressure();
    EXPECT_GT(low.star_pressure, 1.1 * exact);
    EXPECT_GT(high.star_pressure, 1.1 * exact);
    EXPECT_GT(high.density, 0.9 * low.density);
}

} // namespace
} // namespace remora
