#include "remora/measure/diagnostics.hpp"

#include <cmath>

namespace remora {

ConservedTotals conserved_totals(const Particles& particles) {
    const double* mass = particles.data(Field::mass);
    const double* vx = particles.data(Field::velocity_x);
    const double* vy = particles.data(Field::velocity_y);
    const double* vz = particles.data(Field::velocity_z);
    const double* u = particles.data(Field::internal_energy);
    double total_mass = 0, px = 0, py = 0, pz = 0, scale = 0, kinetic = 0, thermal = 0;
    const std::size_t count = particles.size();
#pragma omp parallel for reduction(+ : total_mass, px, py, pz, scale, kinetic, thermal)
    for (std::size_t i = 0; i < count; ++i) {
        const double speed_squared = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
        total_mass += mass[i];
        px += mass[i] * vx[i];
        py += mass[i] * vy[i];
        pz += mass[i] * vz[i];
        scale += mass[i] * std::sqrt(speed_squared);
        kinetic += 0.5 * mass[i] * speed_squared;
        thermal += mass[i] * u[i];
    }
    ConservedTotals totals;
    totals.mass = total_mass;
    totals.momentum = {px, py, pz};
    totals.momentum_scale = scale;
    totals.kinetic_energy = kinetic;
    totals.thermal_energy = thermal;
    return totals;
}

} // namespace remora
