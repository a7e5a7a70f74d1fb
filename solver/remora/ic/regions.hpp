#pragma once
// Initial conditions from regions of uniform gas: a lattice or random arrangement filling a
// box or a sphere, with a density, a thermal state and a velocity field; optionally a point
// energy injection (the Sedov blast).
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

namespace remora {

// How many particles generate_regions puts in the region, found without making them: exact for
// a box and for a random arrangement; for a lattice sphere, the lattice over its bounding box
// times the sphere's share of that box's volume (counting the points inside would take as long
// as making them). A double: a scene may ask for more particles than any integer type holds.
double region_particle_count(const Region& region, double particle_mass);

// Particles with positions, velocities, masses and internal energies set; ids from 1.
Particles generate_regions(const RegionsInitialConditions& spec, const Box& box, double gamma,
                           std::uint64_t seed);

} // namespace remora
