#pragma once
// Ideal gas: P = (gamma - 1) rho u, c = sqrt(gamma P / rho). What a scene's temperatures and
// speeds mean (the campaign's Mach numbers) as much as what the SPH passes compute.
#include <cmath>

namespace remora {

inline double ideal_gas_pressure(double gamma, double density, double internal_energy) {
    return (gamma - 1.0) * density * internal_energy;
}

inline double ideal_gas_sound_speed(double gamma, double internal_energy) {
    return std::sqrt(gamma * (gamma - 1.0) * internal_energy);
}

} // namespace remora
