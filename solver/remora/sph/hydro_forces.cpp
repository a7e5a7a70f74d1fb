#include "remora/sph/hydro_forces.hpp"

#include "remora/sph/hydro_forces_kern.hpp"
#include "remora/sph/neighbour_pack.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <algorithm>
#include <span>
#include <vector>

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

// What i receives from each neighbour, summed in list order.
struct Received {
    double ax = 0.0, ay = 0.0, az = 0.0, du = 0.0, max_mu = 0.0;
    void add(const PairResult& result) {
        ax += result.ax;
        ay += result.ay;
        az += result.az;
        du += result.du;
        max_mu = std::max(max_mu, result.abs_mu);
    }
    void store(const HydroArrays& a, std::size_t i) const {
        a.ax[i] = ax;
        a.ay[i] = ay;
        a.az[i] = az;
        a.du[i] = du;
        a.max_mu[i] = max_mu;
    }
};

// The pair geometry of i and j: minimum-image separation (Box::separation's bits), relative
// velocity and the listed distance.
PairGeometry geometry_of(const HydroArrays& a, const Box& box, std::size_t i, std::uint32_t j,
                         double distance) {
    return {box.separation(a.x[i], a.x[j], 0),
            box.separation(a.y[i], a.y[j], 1),
            box.separation(a.z[i], a.z[j], 2),
            a.vx[i] - a.vx[j],
            a.vy[i] - a.vy[j],
            a.vz[i] - a.vz[j],
            distance};
}

// The thin driver: forces(i) sums what i's neighbours exert on it and returns how many they
// are. Each particle gathers its own: no two threads write one particle.
template <class Forces>
std::uint64_t for_each_active(const ActiveSet& active, const Forces& forces) {
    std::uint64_t interactions = 0;
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static) reduction(+ : interactions)
    for (std::size_t n = 0; n < count; ++n)
        interactions += forces(active[n]);
    return interactions;
}

// One loop over i's neighbours, for the scheme switches and for steps of few active particles.
// The one-sided form gives the same bits as the symmetric one, so momentum balances exactly
// when both particles of a pair are active.
template <class Symmetrisation>
std::size_t accumulate(const HydroArrays& a, const Box& box, const NeighbourList& neighbours,
                       const PairParameters& parameters, std::size_t i) {
    const HydroSide self = side_of<true>(a, i);
    Received received;
    for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
        const std::uint32_t j = neighbours.indices[k];
        received.add(interact_one_sided<Symmetrisation, true>(
            geometry_of(a, box, i, j, neighbours.distances[k]), self, side_of<true>(a, j),
            parameters));
    }
    received.store(a, i);
    return neighbours.count(i);
}

void fill_records(const HydroArrays& a, std::size_t count, std::vector<ParticleRecord>& records) {
    records.resize(count);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < count; ++i)
        records[i] = {a.x[i],        a.y[i],           a.z[i],
                      a.vx[i],       a.vy[i],          a.vz[i],
                      a.mass[i],     a.h[i],           a.density[i],
                      a.pressure[i], a.sound_speed[i], a.balsara ? a.balsara[i] : 1.0};
}

// The pair function over the columns, each pair independent of the others: GCC runs it in
// SIMD lanes. lanes is a whole number of blocks (the pack pads the last), so that no pair runs
// in a scalar tail.
template <class Symmetrisation>
void interact_packed(const HydroSide& self, std::size_t lanes, const PairParameters& parameters,
                     PackedNeighbours& p) {
#if !defined(__clang__) // GCC's pragma; Clang would warn that it does not know it
#pragma GCC ivdep
#endif
    for (std::size_t k = 0; k < lanes; ++k) {
        const HydroSide other{.mass = p.mass[k],
                              .smoothing_length = p.h[k],
                              .density = p.density[k],
                              .pressure = p.pressure[k],
                              .sound_speed = p.sound_speed[k],
                              .viscosity_factor = p.viscosity_factor[k]};
        const PairResult result = interact_one_sided<Symmetrisation, false>(
            {p.dx[k], p.dy[k], p.dz[k], p.dvx[k], p.dvy[k], p.dvz[k], p.distance[k]}, self, other,
            parameters);
        p.ax[k] = result.ax;
        p.ay[k] = result.ay;
        p.az[k] = result.az;
        p.du[k] = result.du;
        p.abs_mu[k] = result.abs_mu;
    }
}

// The study's scheme (no switches) in three passes over i's neighbours: a gather copies their
// data into columns, the pair function runs over the columns in SIMD lanes (GCC gathers
// nothing itself under this machine's tuning, so a loop over scattered neighbours stays
// scalar), and the results are summed in list order. The sums, and so the bits, are those of
// the one loop above.
template <class Symmetrisation>
std::size_t accumulate_packed(const HydroArrays& a, std::span<const ParticleRecord> records,
                              const Box& box, const NeighbourList& neighbours,
                              const PairParameters& parameters, std::size_t i) {
    thread_local PackedNeighbours packed; // reused, never shrunk
    const std::uint64_t first = neighbours.offsets[i];
    const std::size_t pairs = neighbours.count(i);
    packed.reserve(pairs);
    const std::size_t lanes = pack_neighbours(
        records, box, i,
        {{neighbours.indices.data() + first, pairs}, neighbours.distances.data() + first}, packed);
    interact_packed<Symmetrisation>(side_of<false>(a, i), lanes, parameters, packed);
    Received received;
    for (std::size_t k = 0; k < pairs; ++k)
        received.add({packed.ax[k], packed.ay[k], packed.az[k], packed.du[k], packed.abs_mu[k]});
    received.store(a, i);
    return pairs;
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
        // The records cost a pass over every particle: not worth it for a step of few.
        if (switches || 4 * active.size() < particles.size())
            return for_each_active(active, [&](std::size_t i) {
                return accumulate<Policy>(arrays, box, neighbours, parameters, i);
            });
        // This thread's, reused and never shrunk; the OpenMP threads see it through the span
        // (a thread_local named inside the loop would be each thread's own).
        thread_local std::vector<ParticleRecord> storage;
        fill_records(arrays, particles.size(), storage);
        const std::span<const ParticleRecord> records = storage;
        return for_each_active(active, [&](std::size_t i) {
            return accumulate_packed<Policy>(arrays, records, box, neighbours, parameters, i);
        });
    });
}

} // namespace remora
