#include "remora/integrate/leapfrog.hpp"

namespace remora {

void HalfStep::resize(std::size_t count) {
    for (auto* values : {&vx, &vy, &vz, &u})
        values->assign(count, 0.0);
}

void HalfStep::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch) {
    for (auto* values : {&vx, &vy, &vz, &u})
        reorder_values(order, *values, scratch);
}

namespace {

// What a kick reads and writes.
struct KickFields {
    double *vx, *vy, *vz, *u;
    const double *ax, *ay, *az, *du;
};

KickFields kick_fields(Particles& particles) {
    return {particles.data(Field::velocity_x),     particles.data(Field::velocity_y),
            particles.data(Field::velocity_z),     particles.data(Field::internal_energy),
            particles.data(Field::acceleration_x), particles.data(Field::acceleration_y),
            particles.data(Field::acceleration_z), particles.data(Field::internal_energy_rate)};
}

// to = from + (dt_i / 2) rate for each listed particle, dt_i its step: both half kicks.
void half_kicks(const double* const from[4], double* const to[4], const KickFields& rates,
                const TimeBins& bins, const ActiveSet& listed) {
    const double* const rate[4] = {rates.ax, rates.ay, rates.az, rates.du};
    const std::size_t count = listed.size();
#pragma omp parallel for
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = listed[n];
        const double half_dt = 0.5 * bins.step_length(i);
        for (int k = 0; k < 4; ++k)
            to[k][i] = from[k][i] + half_dt * rate[k][i];
    }
}

} // namespace

void open_steps(Particles& particles, HalfStep& half, const TimeBins& bins,
                const ActiveSet& starting) {
    const KickFields f = kick_fields(particles);
    const double* const now[4] = {f.vx, f.vy, f.vz, f.u};
    double* const half_step[4] = {half.vx.data(), half.vy.data(), half.vz.data(), half.u.data()};
    half_kicks(now, half_step, f, bins, starting);
}

void drift(Particles& particles, const HalfStep& half, const Box& box, double dt) {
    double* x = particles.data(Field::position_x);
    double* y = particles.data(Field::position_y);
    double* z = particles.data(Field::position_z);
    const std::size_t count = particles.size();
#pragma omp parallel for
    for (std::size_t i = 0; i < count; ++i) {
        x[i] = box.wrap(x[i] + dt * half.vx[i], 0);
        y[i] = box.wrap(y[i] + dt * half.vy[i], 1);
        z[i] = box.wrap(z[i] + dt * half.vz[i], 2);
    }
}

void predict(Particles& particles, const HalfStep& half, const TimeBins& bins) {
    const KickFields f = kick_fields(particles);
    const std::size_t count = particles.size();
#pragma omp parallel for
    for (std::size_t i = 0; i < count; ++i) {
        const double since_midpoint = bins.since_midpoint(i);
        f.vx[i] = half.vx[i] + since_midpoint * f.ax[i];
        f.vy[i] = half.vy[i] + since_midpoint * f.ay[i];
        f.vz[i] = half.vz[i] + since_midpoint * f.az[i];
        f.u[i] = half.u[i] + since_midpoint * f.du[i];
    }
}

void close_steps(Particles& particles, const HalfStep& half, const TimeBins& bins,
                 const ActiveSet& ending) {
    const KickFields f = kick_fields(particles);
    const double* const half_step[4] = {half.vx.data(), half.vy.data(), half.vz.data(),
                                        half.u.data()};
    double* const now[4] = {f.vx, f.vy, f.vz, f.u};
    half_kicks(half_step, now, f, bins, ending);
}

void shorten_step(Particles& particles, HalfStep& half, const TimeBins& bins, const Box& box,
                  std::size_t i, double former_length) {
    const KickFields f = kick_fields(particles);
    // The opening kick was a dt/2 for the former dt; the drift since ran at that v_half.
    const double kick_change = 0.5 * (bins.step_length(i) - former_length);
    const double since_start = bins.since_start(i);
    double* position[3] = {particles.data(Field::position_x), particles.data(Field::position_y),
                           particles.data(Field::position_z)};
    double* velocity[3] = {&half.vx[i], &half.vy[i], &half.vz[i]};
    const double acceleration[3] = {f.ax[i], f.ay[i], f.az[i]};
    for (int axis = 0; axis < 3; ++axis) {
        *velocity[axis] += kick_change * acceleration[axis];
        position[axis][i] =
            box.wrap(position[axis][i] + since_start * kick_change * acceleration[axis], axis);
    }
    half.u[i] += kick_change * f.du[i];
}

} // namespace remora
