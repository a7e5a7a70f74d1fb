#pragma once
// Conserved totals, logged every step into the time series.
#include "remora/core/particles.hpp"

#include <array>

namespace remora {

struct ConservedTotals {
    double mass = 0.0;
    std::array<double, 3> momentum{};
    double momentum_scale = 0.0; // sum_i m_i |v_i|, the scale for relative momentum errors
    double kinetic_energy = 0.0;
    double thermal_energy = 0.0;
    double total_energy() const { return kinetic_energy + thermal_energy; }
};

ConservedTotals conserved_totals(const Particles& particles);

} // namespace remora
