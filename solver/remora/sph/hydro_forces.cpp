#include "remora/sph/hydro_forces.hpp"

#include "remora/sph/hydro_forces_kern.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <algorithm>

namespace remora {

namespace {

struct HydroArrays {
    const double *x, *y, *z, *vx, *vy, *vz, *mass, *h, *density, *pressure, *sound_speed;
    const double* balsara; // null when the switch is off
    const double* alpha;   // per-particle alpha; null when alpha is constant
    const double* internal_energy;
    const double* grad_h_factor;  // null without grad-h terms
    const double* energy_density; // null outside pressure-energy SPH
    double *ax, *ay, *az, *du, *max_mu;
    double alpha_max;
};

const double* optional_field(Particles& particles, Field field) {
    return particles.has(field) ? particles.data(field) : nullptr;
}

HydroArrays arrays_of(Particles& particles, const Scene& scene) {
    return {particles.data(Field::position_x),
            particles.data(Field::position_y),
            particles.data(Field::position_z),
            particles.data(Field::velocity_x),
            particles.data(Field::velocity_y),
            particles.data(Field::velocity_z),
            particles.data(Field::mass),
            particles.data(Field::smoothing_length),
            particles.data(Field::density),
            particles.data(Field::pressure),
            particles.data(Field::sound_speed),
            optional_field(particles, Field::balsara_factor),
            optional_field(particles, Field::viscosity_alpha),
            particles.data(Field::internal_energy),
            optional_field(particles, Field::grad_h_factor),
            optional_field(particles, Field::energy_density),
            particles.data(Field::acceleration_x),
            particles.data(Field::acceleration_y),
            particles.data(Field::acceleration_z),
            particles.data(Field::internal_energy_rate),
            particles.data(Field::max_viscous_mu),
            scene.viscosity.alpha};
}

// The study's scheme reads only the first six fields; the scheme switches (an evolving alpha,
// grad-h terms, pressure-energy SPH, conduction) read the rest, so that the default pair loop
// loads no more per neighbour than it did before them.
template <bool Switches> HydroSide side_of(const HydroArrays& a, std::size_t k) {
    const double switch_factor = a.balsara ? a.balsara[k] : 1.0;
    if constexpr (!Switches)
        return {.mass = a.mass[k],
                .smoothing_length = a.h[k],
                .density = a.density[k],
                .pressure = a.pressure[k],
                .sound_speed = a.sound_speed[k],
                .viscosity_factor = switch_factor,
                .internal_energy = 0.0,
                .grad_h_factor = 1.0,
                .energy_density = 0.0};
    else
        return {.mass = a.mass[k],
                .smoothing_length = a.h[k],
                .density = a.density[k],
                .pressure = a.pressure[k],
                .sound_speed = a.sound_speed[k],
                .viscosity_factor =
                    a.alpha ? switch_factor * (a.alpha[k] / a.alpha_max) : switch_factor,
                .internal_energy = a.internal_energy[k],
                .grad_h_factor = a.grad_h_factor ? a.grad_h_factor[k] : 1.0,
                .energy_density = a.energy_density ? a.energy_density[k] : 0.0};
}

// Each particle gathers what its neighbours exert on it: no two threads write one particle.
// The one-sided form gives the same bits as the symmetric one, so momentum balances exactly
// when both particles of a pair are active.
template <class Symmetrisation, bool Switches>
std::uint64_t accumulate(const HydroArrays& a, const ActiveSet& active, const Box& box,
                         const NeighbourList& neighbours, const PairParameters& parameters) {
    std::uint64_t interactions = 0;
    const std::size_t count = active.size();
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : interactions)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        const HydroSide self = side_of<Switches>(a, i);
        double ax = 0.0, ay = 0.0, az = 0.0, du = 0.0, max_mu = 0.0;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const std::uint32_t j = neighbours.indices[k];
            const PairGeometry pair{box.separation(a.x[i], a.x[j], 0),
                                    box.separation(a.y[i], a.y[j], 1),
                                    box.separation(a.z[i], a.z[j], 2),
                                    a.vx[i] - a.vx[j],
                                    a.vy[i] - a.vy[j],
                                    a.vz[i] - a.vz[j],
                                    neighbours.distances[k]};
            const PairResult result = interact_one_sided<Symmetrisation, Switches>(
                pair, self, side_of<Switches>(a, j), parameters);
            ax += result.ax;
            ay += result.ay;
            az += result.az;
            du += result.du;
            max_mu = std::max(max_mu, result.abs_mu);
        }
        a.ax[i] = ax;
        a.ay[i] = ay;
        a.az[i] = az;
        a.du[i] = du;
        a.max_mu[i] = max_mu;
        interactions += neighbours.count(i);
    }
    return interactions;
}

} // namespace

std::uint64_t compute_hydro_forces(Particles& particles, const Box& box,
                                   const NeighbourList& neighbours, const Scene& scene,
                                   const ActiveSet& active) {
    const HydroArrays arrays = arrays_of(particles, scene);
    const PairParameters parameters{
        .viscosity = {.alpha = scene.viscosity.alpha,
                      .beta = scene.viscosity.beta,
                      .eta2 = scene.viscosity.eta2,
                      .signal_velocity = scene.viscosity.type == ViscosityType::signal_velocity},
        .pressure_energy = scene.sph.formulation == Formulation::pressure_energy,
        .gamma = scene.eos.gamma,
        .conduction_alpha = scene.sph.conduction.type == ConductionType::price2008
                                ? scene.sph.conduction.alpha
                                : 0.0};
    const bool switches = arrays.alpha || arrays.grad_h_factor || arrays.energy_density ||
                          parameters.conduction_alpha > 0.0 || parameters.viscosity.signal_velocity;
    return with_force_kernel(scene.sph, [&](auto policy) {
        using Policy = decltype(policy);
        return switches ? accumulate<Policy, true>(arrays, active, box, neighbours, parameters)
                        : accumulate<Policy, false>(arrays, active, box, neighbours, parameters);
    });
}

} // namespace remora
