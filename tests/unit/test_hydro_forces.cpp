// The force loop of the study's scheme packs each particle's neighbours into columns and runs
// the pair function over them in SIMD lanes. It must give what a plain loop of the one-sided
// pair function gives, bit for bit, for each force policy, in a periodic and an open box, with
// and without the Balsara switch (its factor is packed too).
#include "remora/ic/regions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/equation_of_state.hpp"
#include "remora/sph/hydro_forces.hpp"
#include "remora/sph/hydro_forces_kern.hpp"
#include "remora/sph/smoothing_length.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <random>
#include <tuple>

namespace remora {
namespace {

struct Stirred {
    Scene scene;
    Particles particles;
    NeighbourList list;
};

// A 12^3 lattice, jittered and stirred, with its densities and pressures.
Stirred stirred_box(bool periodic, bool balsara) {
    Stirred made;
    made.scene = testing::periodic_box_scene();
    made.scene.box.periodic = periodic;
    made.scene.viscosity.balsara = balsara;
    auto& ic = std::get<RegionsInitialConditions>(made.scene.initial_conditions);
    ic.particle_mass = 1.0 / 1728.0;
    made.particles = generate_regions(ic, made.scene.box, made.scene.eos.gamma, 1);
    for (const Field field : fields_for(made.scene))
        made.particles.enable(field);
    std::mt19937_64 random(5);
    std::normal_distribution<double> jitter(0.0, 0.02), velocity(0.0, 0.5);
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z})
        for (double& x : made.particles[field])
            x = made.scene.box.wrap(x + jitter(random), 0);
    for (const Field field : {Field::velocity_x, Field::velocity_y, Field::velocity_z})
        for (double& v : made.particles[field])
            v = velocity(random);
    const ActiveSet all = ActiveSet::all(made.particles.size());
    CellGrid grid;
    solve_smoothing_lengths(made.particles, made.scene.box, made.scene.sph, grid, 0, all);
    build_neighbour_list(made.particles, made.scene.box, grid, made.list);
    compute_density(made.particles, made.list, made.scene.sph, all);
    apply_equation_of_state(made.particles, made.scene.eos);
    if (balsara) {
        compute_velocity_derivatives(made.particles, made.scene.box, made.list, all);
        compute_balsara_factor(made.particles, all);
    }
    return made;
}

// The plain loop: each neighbour's one-sided result, added in list order.
template <class Policy>
std::vector<PairResult> plain_loop(const Stirred& made, const PairParameters& parameters) {
    const Particles& p = made.particles;
    const Box& box = made.scene.box;
    auto side = [&](std::size_t k) {
        return HydroSide{.mass = p[Field::mass][k],
                         .smoothing_length = p[Field::smoothing_length][k],
                         .density = p[Field::density][k],
                         .pressure = p[Field::pressure][k],
                         .sound_speed = p[Field::sound_speed][k],
                         .viscosity_factor =
                             p.has(Field::balsara_factor) ? p[Field::balsara_factor][k] : 1.0};
    };
    std::vector<PairResult> sums(p.size(), PairResult{0.0, 0.0, 0.0, 0.0, 0.0});
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint64_t k = made.list.offsets[i]; k < made.list.offsets[i + 1]; ++k) {
            const std::uint32_t j = made.list.indices[k];
            const PairGeometry pair{
                box.separation(p[Field::position_x][i], p[Field::position_x][j], 0),
                box.separation(p[Field::position_y][i], p[Field::position_y][j], 1),
                box.separation(p[Field::position_z][i], p[Field::position_z][j], 2),
                p[Field::velocity_x][i] - p[Field::velocity_x][j],
                p[Field::velocity_y][i] - p[Field::velocity_y][j],
                p[Field::velocity_z][i] - p[Field::velocity_z][j],
                made.list.distances[k]};
            const PairResult r =
                interact_one_sided<Policy, false>(pair, side(i), side(j), parameters);
            PairResult& sum = sums[i];
            sum = {sum.ax + r.ax, sum.ay + r.ay, sum.az + r.az, sum.du + r.du,
                   std::max(sum.abs_mu, r.abs_mu)};
        }
    return sums;
}

template <class Policy> class PackedForceLoop : public ::testing::Test {};
using Policies =
    ::testing::Types<ArithmeticMean, GeometricMean, HarmonicMean, KernelAverage, SplitKernel>;
TYPED_TEST_SUITE(PackedForceLoop, Policies);

TYPED_TEST(PackedForceLoop, GivesThePlainLoopsBits) {
    for (const auto& [periodic, balsara] :
         {std::tuple{true, false}, std::tuple{false, false}, std::tuple{true, true}}) {
        Stirred made = stirred_box(periodic, balsara);
        if constexpr (splits_pressure<TypeParam>)
            made.scene.sph.force_form = ForceForm::split;
        else if constexpr (std::is_same_v<TypeParam, GeometricMean>)
            made.scene.sph.symmetrisation = Symmetrisation::geometric;
        else if constexpr (std::is_same_v<TypeParam, HarmonicMean>)
            made.scene.sph.symmetrisation = Symmetrisation::harmonic;
        else if constexpr (std::is_same_v<TypeParam, KernelAverage>)
            made.scene.sph.symmetrisation = Symmetrisation::kernel_average;
        const PairParameters parameters{.viscosity = {.alpha = made.scene.viscosity.alpha,
                                                      .beta = made.scene.viscosity.beta,
                                                      .eta2 = made.scene.viscosity.eta2}};
        const std::vector<PairResult> expected = plain_loop<TypeParam>(made, parameters);
        compute_hydro_forces(made.particles, made.scene.box, made.list, made.scene,
                             ActiveSet::all(made.particles.size()));
        const Particles& p = made.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const PairResult found{p[Field::acceleration_x][i], p[Field::acceleration_y][i],
                                   p[Field::acceleration_z][i], p[Field::internal_energy_rate][i],
                                   p[Field::max_viscous_mu][i]};
            ASSERT_EQ(found, expected[i])
                << "particle " << i << ", periodic " << periodic << ", Balsara " << balsara;
        }
    }
}

} // namespace
} // namespace remora
