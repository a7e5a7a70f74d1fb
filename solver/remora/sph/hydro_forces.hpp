#pragma once
// The thin driver over the pair interaction of hydro_forces_kern.hpp: fills acceleration,
// internal_energy_rate and max_viscous_mu from density, pressure and sound speed.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <cstdint>

namespace remora {

// Fills the active particles. Returns the number of pair interactions evaluated.
std::uint64_t compute_hydro_forces(Particles& particles, const Box& box,
                                   const NeighbourList& neighbours, const Scene& scene,
                                   const ActiveSet& active);

} // namespace remora
