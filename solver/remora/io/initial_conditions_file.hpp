#pragma once
// Initial conditions from an HDF5 file in the GADGET/SWIFT layout, as written by write_snapshot
// or by the usual IC generators. Anything the solver could not run on is rejected up front,
// with a message that names the file, the dataset and the first offending particle.
#include "remora/box.hpp"
#include "remora/particles.hpp"

#include <filesystem>

namespace remora {

// Reads PartType0/{Coordinates, Velocities, Masses, InternalEnergy, ParticleIDs} and, if
// present, PartType0/SmoothingLength. Reals may be stored as float or double, ids as any
// integer type. Returns particles with position_*, velocity_*, mass and internal_energy (and
// smoothing_length if present) enabled and the ids set. Throws std::runtime_error for a missing,
// non-HDF5 or truncated file, a missing group or dataset, a wrong shape or element type, zero
// particles, NaN or Inf, a mass <= 0, an internal energy or smoothing length < 0, a negative or
// duplicate id, or (on a periodic box) a position outside [0, L).
Particles read_initial_conditions(const std::filesystem::path& file, const Box& box);

} // namespace remora
