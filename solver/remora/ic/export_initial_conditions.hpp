#pragma once
// `solver ic export`: a scene's assembled initial conditions in the GADGET/SWIFT layout, so that
// another code can start from exactly remora's particles, and remora from them again (a drag
// scene's medium.file and clump.file).
#include "remora/spec/scene.hpp"

#include <cstddef>
#include <filesystem>

namespace remora {

// Assembles the scene's initial conditions and evaluates them once as the solver's first step
// does, for their smoothing lengths and densities. Writes them with write_snapshot (Header,
// Units in cgs, PartType0 with Coordinates, Velocities, Masses, InternalEnergy,
// SmoothingLength, Density, ParticleIDs; PartType0/Phase = 1 marks a drag scene's clump), in id
// order, atomically. The scene is in the user's units; the file is in the snapshots' units
// (GADGET's kpc, 1e10 Msun and km/s for an astro scene, README "Snapshot units"), which its
// Units group states. Returns the number of particles written.
std::size_t export_initial_conditions(const Scene& user_scene, const std::filesystem::path& file);

} // namespace remora
