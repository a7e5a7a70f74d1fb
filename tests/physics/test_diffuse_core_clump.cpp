// The diffuse_core clump (clump.profile, ic/clump.hpp): the compact clump of the same seed with
// its core spread to a uniform sphere's enclosed mass inside the same outermost radius, held in
// the run by the Eq. 14 law at gravity.repulsion_scale. The scene is
// drag_constant_velocity.json's (the clump_profile campaign's) with its full 3 Gyr relaxation,
// which takes about 15 steps.
#include "remora/ic/clump.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace remora {
namespace {

// The clump_profile campaign's diffuse_core length: the mean of seeds 1-3's
// equilibrium_repulsion_scale (0.321, 0.310, 0.311).
constexpr double campaign_repulsion_scale = 0.315;

Scene profile_scene(ClumpProfile profile) {
    Scene scene = units::to_internal_units(
        load_scene(REMORA_SOURCE_DIR "/solver/scenes/drag_constant_velocity.json"));
    auto& clump = std::get<DragInitialConditions>(scene.initial_conditions).clump;
    clump.profile = profile;
    if (profile == ClumpProfile::diffuse_core) {
        scene.gravity.law = SofteningLaw::repulsive;
        scene.gravity.repulsion_scale = campaign_repulsion_scale;
    }
    return scene;
}

RelaxedClump clump_of(const Scene& scene, std::uint64_t seed) {
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    ClumpConfig clump = drag.clump;
    clump.seed = seed;
    return make_clump(scene, clump, drag.mean_molecular_weight);
}

struct Radii {
    double outermost, half_mass;
};

Radii radii_about_centre(const Particles& particles) {
    Vector3 centre{};
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    const auto count = static_cast<double>(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
        for (int a = 0; a < 3; ++a)
            centre[a] += particles[coordinates[a]][i] / count;
    std::vector<double> radii;
    for (std::size_t i = 0; i < particles.size(); ++i)
        radii.push_back(std::hypot(particles[Field::position_x][i] - centre[0],
                                   particles[Field::position_y][i] - centre[1],
                                   particles[Field::position_z][i] - centre[2]));
    std::sort(radii.begin(), radii.end());
    return {radii.back(), radii[radii.size() / 2]};
}

TEST(DiffuseCoreClump, KeepsTheCompactOuterRadiusAndSpreadsTheCore) {
    const Scene compact_scene = profile_scene(ClumpProfile::compact);
    const Scene diffuse_scene = profile_scene(ClumpProfile::diffuse_core);
    for (const std::uint64_t seed : {1, 2, 3}) {
        const ClumpReport compact = clump_of(compact_scene, seed).report;
        const ClumpReport diffuse = clump_of(diffuse_scene, seed).report;
        ASSERT_TRUE(diffuse.diffuse_core);
        const DiffuseCoreReport& spread = *diffuse.diffuse_core;
        std::printf("seed %d: outer radius %.4f / %.4f Mpc, half-mass radius %.4f -> %.4f Mpc, "
                    "central density %.0f -> %.0f; virial ratio at %.3f: %+.3f, balanced at "
                    "%.4f\n",
                    static_cast<int>(seed), compact.radius, diffuse.radius,
                    compact.half_mass_radius, diffuse.half_mass_radius, compact.central_density,
                    diffuse.central_density, campaign_repulsion_scale, spread.virial_ratio,
                    spread.equilibrium_repulsion_scale.value_or(0.0));
        // The spread starts from the compact clump itself: relaxed under the spline law
        // whatever the run's law, to the last bit.
        EXPECT_EQ(spread.compact_half_mass_radius, compact.half_mass_radius);
        EXPECT_EQ(diffuse.steps, compact.steps);
        // The outermost particle is put back at the compact radius after re-centring, so the
        // radii agree to round-off.
        EXPECT_NEAR(diffuse.radius, compact.radius, 1e-12 * compact.radius);
        // Measured 1.075, 1.055, 1.152 (seeds 1-3): the relaxed compact clump is already
        // nearly uniform (half-mass over outer radius 0.69-0.76 against 0.79), so a uniform
        // core at the same outer radius spreads it by 5-15%. Bound: 3%.
        EXPECT_GT(diffuse.half_mass_radius, 1.03 * compact.half_mass_radius);
        // Measured 0.77, 0.84, 0.70. Bound: 0.9.
        EXPECT_LT(diffuse.central_density, 0.9 * compact.central_density);
        // The campaign's one length balances each seed's sphere: measured -0.040, +0.032,
        // +0.027, balanced at 0.321, 0.310, 0.311. Bounds: 0.1 and 5%.
        EXPECT_LT(std::abs(spread.virial_ratio), 0.1);
        ASSERT_TRUE(spread.equilibrium_repulsion_scale);
        EXPECT_NEAR(*spread.equilibrium_repulsion_scale, campaign_repulsion_scale,
                    0.05 * campaign_repulsion_scale);
    }
}

// Isolated for 1 Gyr without damping (the constant-velocity run's transient is 0.3 Gyr, its
// length 2 Gyr): the Eq. 14 law holds the spread clump, which breathes out and back in (its
// sphere is balanced as a whole, not shell by shell) as the compact clump under the spline law
// has not settled either (its half-mass radius falls from 0.044 to 0.029 Mpc in 3 Gyr,
// Clump.IsolatedClumpStaysBoundForThreeGyr). The spline law would pull the spread core back
// in, which is why diffuse_core needs the repulsive law.
TEST(DiffuseCoreClump, StaysBoundUnderTheRepulsiveLaw) {
    const Scene diffuse_scene = profile_scene(ClumpProfile::diffuse_core);
    for (const std::uint64_t seed : {1, 2}) {
        const RelaxedClump clump = clump_of(diffuse_scene, seed);
        const Radii start = radii_about_centre(clump.particles);
        for (const SofteningLaw law : {SofteningLaw::repulsive, SofteningLaw::spline}) {
            Scene isolated = diffuse_scene;
            isolated.box.periodic = false;
            isolated.initial_conditions = RegionsInitialConditions{};
            isolated.gravity.law = law;
            isolated.integrator.t_end = 1.0 / units::internal_time_gyr;
            Simulation simulation(isolated, clump.particles);
            double largest_outer_radius = start.outermost;
            integrate(simulation, [&](const Simulation& state, double, bool) {
                largest_outer_radius =
                    std::max(largest_outer_radius, radii_about_centre(state.particles()).outermost);
            });
            const Radii end = radii_about_centre(simulation.particles());
            std::printf("seed %d, %s law, 1 Gyr: outer radius %.4f -> %.4f (largest %.4f) Mpc, "
                        "half-mass radius %.4f -> %.4f Mpc\n",
                        static_cast<int>(seed),
                        law == SofteningLaw::repulsive ? "repulsive" : "spline", start.outermost,
                        end.outermost, largest_outer_radius, start.half_mass, end.half_mass);
            if (law == SofteningLaw::repulsive) {
                // Measured 1.24 and 1.44 (seeds 1, 2; the largest over 6 Gyr are 1.42 and 1.79,
                // after which they shrink again). Bound: 1.6.
                EXPECT_LT(largest_outer_radius, 1.6 * start.outermost);
                // Measured 1.08, 1.09. Bound: 1.2.
                EXPECT_LT(end.half_mass, 1.2 * start.half_mass);
            } else {
                // Measured 0.83, 0.83. Bound: 0.9.
                EXPECT_LT(end.half_mass, 0.9 * start.half_mass);
            }
        }
    }
}

} // namespace
} // namespace remora
