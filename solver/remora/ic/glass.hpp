#pragma once
// Glass initial conditions for the medium (brief, "The scene"): random positions in a periodic
// unit cube relaxed by SPH with damping until the density scatter is small. Each glass is
// cached on disk as HDF5, keyed by its particle count and every parameter that shapes it.
#include "remora/spec/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace remora {

struct GlassQuality {
    double density_scatter = 0.0;  // rms of rho / <rho> - 1
    double neighbour_mean = 0.0;   // particles within 2h
    double neighbour_spread = 0.0; // their rms
    long steps = 0;                // relaxation steps taken; 0 when read from the cache
    bool from_cache = false;
};

struct Glass {
    std::vector<Vector3> positions; // in the unit cube
    GlassQuality quality;
};

// The scene a glass relaxes under (the hydro uses N_SPH = neighbours), in the unit cube: also
// what the memory estimate sizes the relaxation by.
Scene glass_relaxation_scene(double neighbours);

// Relaxes a glass of the given size. With show_progress, a line on stderr every few seconds
// gives the step, the bound config.max_steps and the density scatter against its target.
Glass make_glass(long particles, const GlassConfig& config, double neighbours,
                 bool show_progress = false);

// The file a glass is cached in: the key holds every input, so a changed parameter never
// reads a stale glass.
std::filesystem::path glass_cache_file(const std::filesystem::path& directory, long particles,
                                       const GlassConfig& config, double neighbours);

// $REMORA_GLASS_CACHE, else $XDG_CACHE_HOME/remora/glass, else ~/.cache/remora/glass.
std::filesystem::path default_glass_cache();

// Reads the glass from the cache, or makes it and stores it (written to a unique temporary
// file, then renamed into place, so that two processes making the same glass never clash).
Glass cached_glass(long particles, const GlassConfig& config, double neighbours,
                   const std::filesystem::path& directory = default_glass_cache(),
                   bool show_progress = false);

} // namespace remora
