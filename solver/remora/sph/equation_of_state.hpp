#pragma once
// The ideal-gas equation of state over every particle.
#include "remora/core/particles.hpp"
#include "remora/spec/ideal_gas.hpp"
#include "remora/spec/scene.hpp"

namespace remora {

// Fills pressure and sound_speed from density and internal_energy.
void apply_equation_of_state(Particles& particles, const EosConfig& eos);

} // namespace remora
