// Total momentum is conserved to round-off under every symmetrisation (brief: each choice
// keeps F_ij = -F_ji), in a random hot box with unequal masses and varied smoothing lengths.
#include "remora/integrate/simulation.hpp"
#include "remora/measure/diagnostics.hpp"
#include "support/scenes.hpp"
#include "support/scheme_variants.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace remora {
namespace {

// |P_after - P_before| / sum m|v| over twenty global steps of a random hot box with unequal
// masses and varied smoothing lengths.
double relative_momentum_change(const Scene& scene) {
    Simulation simulation(scene, testing::random_hot_particles(scene, 1500, 1.0, 42));
    const ConservedTotals before = conserved_totals(simulation.particles());
    for (int step = 0; step < 20; ++step)
        simulation.step(simulation.next_timestep().dt);
    const ConservedTotals after = conserved_totals(simulation.particles());
    double change = 0.0;
    for (int a = 0; a < 3; ++a)
        change += std::pow(after.momentum[a] - before.momentum[a], 2);
    return std::sqrt(change) / before.momentum_scale;
}

// Under the study's h rule (neighbour_count) and the kernel-weighted one: h does not enter
// the antisymmetry, so both conserve momentum to round-off.
class MomentumConservation : public ::testing::TestWithParam<
                                 std::tuple<Symmetrisation, DensityForm, SmoothingLengthRule>> {};

TEST_P(MomentumConservation, ToRoundOffOverTwentySteps) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.symmetrisation = std::get<0>(GetParam());
    scene.sph.density_form = std::get<1>(GetParam());
    scene.sph.smoothing_length_rule = std::get<2>(GetParam());
    scene.sph.neighbours = 40;
    const double relative = relative_momentum_change(scene);
    RecordProperty("relative_momentum_change", std::to_string(relative));
    std::printf("%s/%s/%s: |dP| / sum m|v| = %.3e\n", to_string(scene.sph.symmetrisation).c_str(),
                scene.sph.density_form == DensityForm::gather ? "gather" : "symmetric",
                to_string(scene.sph.smoothing_length_rule).c_str(), relative);
    // Round-off of ~1500 x 60 pair terms of O(1) each: well below 1e-12 of sum m|v|.
    EXPECT_LT(relative, 1e-12);
}

// The split force form (GADGET-2's and SWIFT's) keeps F_ij = -F_ji too.
TEST(MomentumConservation, SplitForceFormToRoundOffOverTwentySteps) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.force_form = ForceForm::split;
    scene.sph.neighbours = 40;
    const double relative = relative_momentum_change(scene);
    std::printf("split force form: |dP| / sum m|v| = %.3e\n", relative);
    EXPECT_LT(relative, 1e-12);
}

// Issue 10's formulations keep F_ij = -F_ji too, and so does the mass-weighted h rule, which
// this box's unequal masses exercise.
class FormulationMomentum : public ::testing::TestWithParam<testing::SchemeVariant> {};

TEST_P(FormulationMomentum, ToRoundOffOverTwentySteps) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.neighbours = 40;
    GetParam().apply(scene);
    const double relative = relative_momentum_change(scene);
    std::printf("%s: |dP| / sum m|v| = %.3e\n", GetParam().name.c_str(), relative);
    EXPECT_LT(relative, 1e-12);
}

std::vector<testing::SchemeVariant> momentum_variants() {
    std::vector<testing::SchemeVariant> variants = testing::single_phase_variants();
    variants.push_back({"mass_rule", [](Scene& scene) {
                            scene.sph.smoothing_length_rule = SmoothingLengthRule::mass;
                        }});
    return variants;
}

INSTANTIATE_TEST_SUITE_P(Scheme, FormulationMomentum, ::testing::ValuesIn(momentum_variants()),
                         [](const auto& info) { return testing::variant_name(info.param); });

// With individual steps a pair's two kicks fall at different times, so momentum is conserved
// to the integrator's error rather than to round-off; that error must fall with the step.
// The box is split into a hot half (u x 256, 16 times the sound speed) and a cool one, so
// that the bins span four levels and every pair across the interface is unequal.
double momentum_change_with_individual_steps(double courant) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.neighbours = 40;
    scene.integrator.courant = courant;
    scene.integrator.time_stepping = TimeStepping::individual;
    scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count; // as measured below
    Particles particles = testing::random_hot_particles(scene, 1500, 1.0, 42);
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles[Field::position_x][i] < 0.5) particles[Field::internal_energy][i] *= 256.0;
    Simulation simulation(scene, std::move(particles));
    const ConservedTotals before = conserved_totals(simulation.particles());
    const double t_end = 0.02;
    while (simulation.time() < t_end) {
        const TimestepLimit limit = simulation.next_timestep();
        simulation.step(std::min(simulation.longest_block(limit), t_end - simulation.time()));
    }
    const ConservedTotals after = conserved_totals(simulation.particles());
    double change = 0.0;
    for (int a = 0; a < 3; ++a)
        change += std::pow(after.momentum[a] - before.momentum[a], 2);
    const double relative = std::sqrt(change) / before.momentum_scale;
    std::printf("individual steps, Courant %.3f: |dP| / sum m|v| = %.3e after %ld sub-steps\n",
                courant, relative, simulation.steps());
    return relative;
}

TEST(MomentumConservation, IndividualStepsToTheIntegratorsErrorFallingWithTheStep) {
    const double coarse = momentum_change_with_individual_steps(0.3);
    const double fine = momentum_change_with_individual_steps(0.15);
    // Measured 2026-12-12: 1.27e-3 at Courant 0.3, 3.8e-4 at 0.15, a ratio of 0.30 between
    // second order (0.25) and first (0.5). (An earlier block rule gave 8.5e-4, 2.4e-4, and
    // 1.1e-4 at 0.075: ratios 0.28, then 0.45.) The first-order part is expected: a particle in
    // mid-step shows its neighbours the density and pressure of its last step's end (no
    // prediction of rho or h, as in GADGET-2's simplest form). Bounds: twice the coarse
    // figure, and a fall with the step.
    EXPECT_LT(coarse, 2.5e-3);
    EXPECT_LT(fine, 0.6 * coarse);
}

INSTANTIATE_TEST_SUITE_P(
    EverySymmetrisation, MomentumConservation,
    ::testing::Combine(::testing::Values(Symmetrisation::arithmetic, Symmetrisation::geometric,
                                         Symmetrisation::harmonic, Symmetrisation::kernel_average),
                       ::testing::Values(DensityForm::gather, DensityForm::symmetric),
                       ::testing::Values(SmoothingLengthRule::neighbour_count,
                                         SmoothingLengthRule::weighted_count)),
    [](const auto& info) {
        return to_string(std::get<0>(info.param)) +
               (std::get<1>(info.param) == DensityForm::gather ? "_gather" : "_symmetric") + "_" +
               to_string(std::get<2>(info.param));
    });

} // namespace
} // namespace remora
