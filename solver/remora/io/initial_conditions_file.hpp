#pragma once
// Initial conditions from an HDF5 file in the GADGET/SWIFT layout, as written by write_snapshot
// or by the usual IC generators. Anything the solver could not run on is rejected up front,
// with a message that names the file, the dataset and the first offending particle.
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/unit_system.hpp"

#include <filesystem>
#include <functional>

namespace remora {

// How a file's numbers become the solver's.
struct InitialConditionsReading {
    // The solver's internal units in cgs. A file with a Units group (SWIFT's attribute names,
    // which remora's snapshots and exports carry) is converted into them; a file without one
    // is taken to be in them already.
    UnitSystem internal_units{};
    // Where the file has no InternalEnergy, u = energy_from_temperature(T) from
    // PartType0/Temperature (in K); unset, InternalEnergy is required.
    std::function<double(double)> energy_from_temperature;
};

// Reads PartType0/{Coordinates, Velocities, Masses, InternalEnergy (or Temperature),
// ParticleIDs} and, if present, PartType0/SmoothingLength and PartType0/Phase. Reals may be
// stored as float or double, ids and Phase as any integer type (Phase also as a real, as
// solvers before issue 18 wrote it). Returns particles with position_*,
// velocity_*, mass and internal_energy (and smoothing_length and phase if present) enabled and
// the ids set. Throws std::runtime_error for a missing, non-HDF5 or truncated file, a missing
// group or dataset, a wrong shape or element type, zero particles, a dataset not fully written
// (its shape declares more than the file holds), NaN or Inf, a mass <= 0, an internal energy,
// temperature or smoothing length < 0, a negative or duplicate id, a non-positive unit, or (on a
// periodic box) a position outside [0, L).
Particles read_initial_conditions(const std::filesystem::path& file, const Box& box,
                                  const InitialConditionsReading& reading = {});

} // namespace remora
