#pragma once
// A drag scene's medium or clump from an HDF5 file in the GADGET/SWIFT layout
// (io/initial_conditions_file.hpp), such as `solver ic export` writes: converted to the scene's
// internal units through the file's Units group, with internal energies from a Temperature
// dataset where the file has no InternalEnergy.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <filesystem>

namespace remora {

// The particles of the given phase (0 medium, 1 clump) when the file has a PartType0/Phase
// dataset, else all of them. The medium must lie inside the scene's box; a clump file may be
// centred anywhere. Throws SpecError naming the scene, the field (pointer) and the problem.
Particles read_phase(const std::filesystem::path& file, const Scene& scene, double phase,
                     const char* pointer);

} // namespace remora
