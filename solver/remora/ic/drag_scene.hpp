#pragma once
// The study's scene assembled (brief, "The scene"): the medium from a cached glass scaled to
// the box, the relaxed clump placed at its position with its velocity, and the medium
// particles that overlap the clump removed. Either part may come from an HDF5 file instead
// (medium.file, clump.file; ic/phase_file.hpp).
//
// A file medium takes medium.temperature, as a file clump takes clump.temperature: the
// measurements' sound speed and Mach number are the spec's, so the particles must be too.
//
// Overlap rule: a medium particle is removed when it lies closer to the clump's centre of
// mass than the clump's outermost particle. The clump then sits in a cavity no larger than
// itself; for the study's setup this removes about one particle.
#include "remora/core/particles.hpp"
#include "remora/ic/clump.hpp"
#include "remora/ic/glass.hpp"
#include "remora/spec/scene.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace remora {

struct DragSceneReport {
    GlassQuality glass;
    ClumpReport clump;
    long medium_particles = 0;
    long removed_medium_particles = 0;
    double medium_particle_mass = 0.0;
    double medium_density = 0.0;
    std::string medium_file, clump_file; // where a part came from a file
    // A file medium's mass-weighted mean temperature in K before medium.temperature replaced
    // it; none for the glass, made at medium.temperature.
    std::optional<double> medium_file_temperature;
};

// Internal units, as the scene.
nlohmann::json to_json(const DragSceneReport& report);

// The scene must be in internal units. Medium ids are 1..N, clump ids follow; phase marks
// the clump with 1. show_progress reports the glass's and the clump's relaxation on stderr.
Particles assemble_drag_scene(const Scene& scene, DragSceneReport* report = nullptr,
                              bool show_progress = false);

} // namespace remora
