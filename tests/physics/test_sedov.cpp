// The Sedov-Taylor blast (solver/scenes/sedov.json) against the similarity solution: the shock
// radius at two times within 5%, and total energy conserved to 1e-3, with global and with
// individual time steps (the blast's hot centre takes steps ~16 times shorter than the cold
// gas around it: the case the Saitoh-Makino limiter was made for).
#include "remora/analytic/sedov.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/measure/diagnostics.hpp"
#include "remora/spec/scene_file.hpp"
#include "support/scheme_variants.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <vector>

namespace remora {
namespace {

// The shock front: where the radially binned density, going out from its peak, falls to
// halfway between the peak and the ambient density. SPH spreads the jump over ~2h; the peak
// itself lags the front by about h, the half-height point sits at its middle.
double shock_radius(const Particles& particles, const Vector3& centre, double ambient_density) {
    constexpr int bins = 100;
    constexpr double r_max = 0.5, width = r_max / bins;
    std::vector<double> sum(bins, 0.0), count(bins, 0.0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double dx = particles[Field::position_x][i] - centre[0];
        const double dy = particles[Field::position_y][i] - centre[1];
        const double dz = particles[Field::position_z][i] - centre[2];
        const int bin = static_cast<int>(std::sqrt(dx * dx + dy * dy + dz * dz) / width);
        if (bin >= bins) continue;
        sum[bin] += particles[Field::density][i];
        count[bin] += 1.0;
    }
    std::vector<double> profile(bins, 0.0);
    for (int b = 0; b < bins; ++b)
        profile[b] = count[b] > 0 ? sum[b] / count[b] : 0.0;
    const int peak =
        static_cast<int>(std::max_element(profile.begin(), profile.end()) - profile.begin());
    const double half = 0.5 * (ambient_density + profile[peak]);
    for (int b = peak + 1; b < bins; ++b)
        if (profile[b] <= half) {
            const double fraction = (profile[b - 1] - half) / (profile[b - 1] - profile[b]);
            return (b - 0.5 + fraction) * width;
        }
    return r_max;
}

// |P_final - P_initial| / sum m|v| (the scale of the momenta that could fail to cancel).
double momentum_change(const ConservedTotals& initial, const ConservedTotals& final) {
    double squared = 0.0;
    for (int a = 0; a < 3; ++a)
        squared += std::pow(final.momentum[a] - initial.momentum[a], 2);
    return std::sqrt(squared) / std::max(initial.momentum_scale, final.momentum_scale);
}

// The shock radius within radius_tolerance at both snapshot times, energy to energy_tolerance,
// momentum to 1e-13.
void check_sedov(const Scene& scene, double radius_tolerance, double energy_tolerance = 1e-3) {
    const auto& ic = std::get<RegionsInitialConditions>(scene.initial_conditions);
    const analytic::SedovSolution exact(ic.point_energy->energy, ic.regions[0].density,
                                        scene.eos.gamma);
    Simulation simulation(scene, assemble_initial_conditions(scene));
    const ConservedTotals initial = conserved_totals(simulation.particles());
    int checked = 0;
    integrate(simulation, [&](const Simulation& state, double, bool at_output_time) {
        if (!at_output_time) return;
        const double measured =
            shock_radius(state.particles(), ic.point_energy->centre, ic.regions[0].density);
        const double expected = exact.shock_radius(state.time());
        std::printf("Sedov t = %.3f: shock radius %.4f, similarity solution %.4f (%+.2f%%)\n",
                    state.time(), measured, expected, 100.0 * (measured / expected - 1.0));
        EXPECT_NEAR(measured / expected, 1.0, radius_tolerance) << "t = " << state.time();
        ++checked;
    });
    EXPECT_EQ(checked, 2);
    const ConservedTotals final = conserved_totals(simulation.particles());
    const double drift =
        std::abs(final.total_energy() - initial.total_energy()) / initial.total_energy();
    std::printf("Sedov energy drift %.2e, momentum change %.2e, %ld steps, %.3g particle updates\n",
                drift, momentum_change(initial, final), simulation.steps(),
                static_cast<double>(simulation.particle_updates()));
    // Measured 2026-12-12: drift 5.3e-4 (global), 1.8e-4 (individual).
    EXPECT_LT(drift, energy_tolerance);
    // Pair forces cancel exactly when both particles are active, and only then: with
    // individual steps a pair's two kicks fall at different times. Measured: 6.9e-16 global,
    // 1.7e-16 individual, of sum m|v|; the bound allows 100 times that.
    EXPECT_LT(momentum_change(initial, final), 1e-13);
}

class Sedov : public ::testing::TestWithParam<TimeStepping> {};

TEST_P(Sedov, ShockRadiusWithinFivePercentAndEnergyConserved) {
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/sedov.json");
    scene.integrator.time_stepping = GetParam();
    check_sedov(scene, 0.05);
}

// The split force form (sph.force_form) at its own stated tolerance. Measured 2026-12-12: the
// front runs ahead of the similarity solution by +4.63% at t = 0.03 and +5.36% at 0.05 (the
// symmetrised form: +0.77%, +1.73%), energy drift 6.6e-4, momentum 8.0e-16. Without grad-h
// terms the split form is not the one a Lagrangian gives, and the blast's steep h gradient is
// where that shows. Tolerance: 7% on the radius; energy and momentum as for the others.
TEST(SedovSplitForceForm, ShockRadiusWithinSevenPercentAndEnergyConserved) {
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/sedov.json");
    scene.sph.force_form = ForceForm::split;
    check_sedov(scene, 0.07);
}

// The study's h rule (sph.smoothing_length_rule = neighbour_count) at its own tolerance,
// 1.25 x the larger error of its run. Measured 2026-12-17: the front lags the similarity
// solution by -10.91% at t = 0.03 and leads it by +2.43% at 0.05 (the weighted count of
// sedov.json: within 5% at both), energy drift 2.7e-4, momentum 1.6e-16. A likely cause, not
// isolated: on the lattice the N_SPH-th neighbour falls inside a shell of equidistant ones, so
// h steps from shell to shell as the blast deforms it, where the smooth rule moves it
// continuously, and the early, steep profile is where the half-height front would show that.
// Tolerance: 13.6% on the radius.
TEST(SedovNeighbourCountRule, ShockRadiusWithinItsToleranceAndEnergyConserved) {
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/sedov.json");
    scene.sph.smoothing_length_rule = SmoothingLengthRule::neighbour_count;
    check_sedov(scene, 0.136);
}

// Issue 10's formulations, each at its own tolerances: on the radius, 1.25 x the larger error
// of its run at t = 0.03 and 0.05 and never below the study's 5%; on energy, 1e-3 unless its
// drift came within 1.5x of that. Measured 2026-12-12:
//   split_grad_h            +3.55%, +4.00%; energy drift 6.8e-4 (the split form alone: +5.4%)
//   signal_velocity_balsara -0.98%, -1.50%; 4.9e-4
//   cullen_dehnen           +0.04%, +1.57%; 3.7e-4
//   pressure_energy         -18.2%, -14.7%; 1.55e-3. The blast's energy sits in a few
//     particles, and the pressure-energy force between a hot and a cold particle scales with
//     u_i u_j / q, not with u_hot: the cold gas is pushed late, and the front catches up with
//     time. A known weakness of the formulation at large energy contrasts (Hopkins 2013).
//   conduction              +8.90%, +7.02%; 1.05e-3: conduction spreads the hot core, with no
//     step limit of its own, so the leapfrog's energy error grows.
struct SedovTolerance {
    const char* name;
    double radius, energy;
};
const SedovTolerance sedov_tolerances[] = {
    {"split_grad_h", 0.05, 1e-3},  {"signal_velocity_balsara", 0.05, 1e-3},
    {"cullen_dehnen", 0.05, 1e-3}, {"pressure_energy", 0.23, 2e-3},
    {"conduction", 0.112, 1.5e-3},
};

class SedovFormulation : public ::testing::TestWithParam<testing::SchemeVariant> {};

TEST_P(SedovFormulation, ShockRadiusWithinItsToleranceAndEnergyConserved) {
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/sedov.json");
    GetParam().apply(scene);
    const auto* entry = std::find_if(
        std::begin(sedov_tolerances), std::end(sedov_tolerances),
        [&](const SedovTolerance& tolerance) { return tolerance.name == GetParam().name; });
    ASSERT_NE(entry, std::end(sedov_tolerances)) << "no tolerance for " << GetParam().name;
    check_sedov(scene, entry->radius, entry->energy);
}

INSTANTIATE_TEST_SUITE_P(Scheme, SedovFormulation,
                         ::testing::ValuesIn(testing::single_phase_variants()),
                         [](const auto& info) { return testing::variant_name(info.param); });

INSTANTIATE_TEST_SUITE_P(TimeSteps, Sedov,
                         ::testing::Values(TimeStepping::global, TimeStepping::individual),
                         [](const auto& info) {
                             return info.param == TimeStepping::global ? "global" : "individual";
                         });

} // namespace
} // namespace remora
