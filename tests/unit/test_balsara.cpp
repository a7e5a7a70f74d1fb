// The Balsara switch f = |div v| / (|div v| + |curl v| + 1e-4 c/h): near 0 in a pure shear,
// near 1 in a pure compression, so that it keeps viscosity in shocks and removes it in shear.
#include "remora/ic/regions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/equation_of_state.hpp"
#include "remora/sph/smoothing_length.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace remora {
namespace {

// Balsara factors of a 16^3 lattice with v_x = sin(2 pi s), s = y (shear) or x (compression).
std::vector<double> balsara_factors(bool shear) {
    Scene scene = testing::periodic_box_scene();
    scene.viscosity.balsara = true;
    auto& ic = std::get<RegionsInitialConditions>(scene.initial_conditions);
    ic.particle_mass = 1.0 / 4096.0;
    Particles particles = generate_regions(ic, scene.box, scene.eos.gamma, 1);
    for (const Field field : fields_for(scene))
        particles.enable(field);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double s = shear ? particles[Field::position_y][i] : particles[Field::position_x][i];
        particles[Field::velocity_x][i] = std::sin(2.0 * std::numbers::pi * s);
    }
    CellGrid grid;
    NeighbourList list;
    solve_smoothing_lengths(particles, scene.box, scene.sph, grid, 0,
                            ActiveSet::all(particles.size()));
    build_neighbour_list(particles, scene.box, grid, list);
    compute_density(particles, list, scene.sph, ActiveSet::all(particles.size()));
    apply_equation_of_state(particles, scene.eos);
    compute_velocity_derivatives(particles, scene.box, list, ActiveSet::all(particles.size()));
    compute_balsara_factor(particles, ActiveSet::all(particles.size()));
    return particles[Field::balsara_factor];
}

TEST(Balsara, SwitchesOffInShear) {
    // On a lattice, div v of a pure shear cancels to round-off.
    for (const double factor : balsara_factors(true))
        EXPECT_LT(factor, 1e-6);
}

TEST(Balsara, StaysOnInCompression) {
    // curl v of a 1D compression cancels likewise; only the 1e-4 c/h floor lowers f, and
    // only where div v itself passes through zero.
    int strongly_compressive = 0;
    for (const double factor : balsara_factors(false)) {
        EXPECT_GE(factor, 0.0);
        strongly_compressive += factor > 0.99;
    }
    EXPECT_GT(strongly_compressive, 3000); // of 4096
}

} // namespace
} // namespace remora
