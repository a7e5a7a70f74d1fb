#pragma once
// The one entry point for a scene's initial particles: a generator named in the scene, or an
// HDF5 file in the GADGET/SWIFT layout.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <nlohmann/json.hpp>

namespace remora {

// The scene must be in internal units. When report is given, the generator's own account of
// what it made (glass quality, clump radius, removed particles) is stored there. show_progress
// reports the long preparations (the glass, the clump) on stderr as the step loop does.
Particles assemble_initial_conditions(const Scene& scene, nlohmann::json* report = nullptr,
                                      bool show_progress = false);

} // namespace remora
