#include "remora/integrate/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace remora {

TimestepCriteria::TimestepCriteria(const Particles& particles, const IntegratorConfig& integrator,
                                   const ViscosityConfig& viscosity)
    : h_(particles.data(Field::smoothing_length)), c_(particles.data(Field::sound_speed)),
      max_mu_(particles.data(Field::max_viscous_mu)), ax_(particles.data(Field::acceleration_x)),
      ay_(particles.data(Field::acceleration_y)), az_(particles.data(Field::acceleration_z)),
      u_(particles.data(Field::internal_energy)), du_(particles.data(Field::internal_energy_rate)),
      integrator_(integrator), viscosity_(viscosity) {}

namespace {
// The viscous signal speed's weight in the Courant step, dt = C h / (c + 1.2 (alpha c + beta
// max mu)) (brief, "Integration").
constexpr double viscous_signal_weight = 1.2;
} // namespace

TimestepCriteria::Limit TimestepCriteria::of(std::size_t i) const {
    const double signal =
        c_[i] + viscous_signal_weight * (viscosity_.alpha * c_[i] + viscosity_.beta * max_mu_[i]);
    Limit limit{integrator_.courant * h_[i] / signal, courant};
    const double magnitude = std::sqrt(ax_[i] * ax_[i] + ay_[i] * ay_[i] + az_[i] * az_[i]);
    if (magnitude > 0.0) {
        const double by_acceleration =
            integrator_.acceleration_factor * std::sqrt(h_[i] / magnitude);
        if (by_acceleration < limit.dt) limit = {by_acceleration, acceleration};
    }
    if (du_[i] < 0.0) {
        const double by_energy = integrator_.energy_factor * u_[i] / -du_[i];
        if (by_energy < limit.dt) limit = {by_energy, energy};
    }
    return limit;
}

const char* TimestepCriteria::name(Criterion criterion) {
    static const char* const names[] = {"courant", "acceleration", "energy"};
    return names[criterion];
}

namespace {

struct Candidate {
    double dt = std::numeric_limits<double>::infinity();
    std::size_t particle = 0;
    TimestepCriteria::Criterion criterion = TimestepCriteria::courant;
};

} // namespace

TimestepLimit compute_timestep(const Particles& particles, const IntegratorConfig& integrator,
                               const ViscosityConfig& viscosity) {
    const TimestepCriteria criteria(particles, integrator, viscosity);
    const std::size_t count = particles.size();
    Candidate best;
    double longest = 0.0;
#pragma omp declare reduction(smallest:Candidate                                                   \
                              : omp_out = omp_in.dt < omp_out.dt ? omp_in : omp_out)
#pragma omp parallel for reduction(smallest : best) reduction(max : longest)
    for (std::size_t i = 0; i < count; ++i) {
        const TimestepCriteria::Limit limit = criteria.of(i);
        if (limit.dt < best.dt) best = {limit.dt, i, limit.criterion};
        longest = std::max(longest, limit.dt);
    }
    return {best.dt, best.particle, TimestepCriteria::name(best.criterion), longest};
}

} // namespace remora
