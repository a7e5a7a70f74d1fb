#pragma once
// A campaign's grid: named axes over a resolved base scene, expanded into one scene per point.
#include "remora_campaign/presets.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace remora::campaign {

// One dimension of a grid. path is either
// - a JSON pointer into the scene ("/sph/symmetrisation"; "" is the whole scene), each value
//   being written there. A value that is a non-empty object whose keys all begin with '/' is a
//   preset point instead: each key is a pointer relative to path and all of its pairs are
//   written together, e.g. path "/initial_conditions/medium" with
//   {"/particles": 26000, "/overdensity": 20};
// - or the name of a preset, which turns each value into several edits:
//   - "regime": a name of the presets' regimes (the study's mach_1/3, mach_1 and mach_2,
//     Table 1) sets the medium's temperature and the clump's velocity (along +x), and nothing
//     else;
//   - "medium": a name of the presets' media (hot, very_hot) sets the medium's temperature;
//   - "mach_number" M: the clump's speed M times the medium's sound speed, along its base
//     direction, and the presets' scaled times by the ratio of the base speed to the new one;
//   - "n_hot_factor" f (Table 2): the medium's particle count times f at fixed overdensity;
//   - "rho_hot_factor" f (Table 3): the medium's particle count and overdensity both times f,
//     so the particle mass is unchanged;
//   - "clump_particles" N (issue 21): the same clump mass in N particles, the particle mass
//     times N0/N and h_min and the softening times (N0/N)^(1/3), N0 the base scene's count;
//   - "seed" s: the scene's, the glass's and the clump's seeds all set to s;
//   - "settings": a name of the presets' settings (paper, reference, fast), or an object of
//     JSON pointers -> values, written into the scene.
// Every pointer must already exist in the scene: the base is the fully resolved scene, so a
// missing field is a misspelling, not something to create.
struct Axis {
    std::string name;
    std::string path;
    std::vector<nlohmann::json> values;
};

struct GridPoint {
    nlohmann::json coordinates; // axis name -> that axis's value at this point
    nlohmann::json scene;       // the base scene with every axis's value applied
};

// The grid's points. By default the cross product of the axes, first axis slowest (so the last
// axis varies fastest); with zip, the i-th point takes the i-th value of every axis. Axes are
// applied in order, and the factor presets scale the scene as the earlier axes left it, so
// factors on two axes multiply. No axes give the base scene alone.
// Throws std::invalid_argument, naming the axis, for an axis with no values, a repeated axis
// name, a pointer the scene lacks, a value a preset does not accept, or, with zip, axes of
// different lengths.
std::vector<GridPoint> expand(const Presets& presets, const nlohmann::json& base_scene,
                              const std::vector<Axis>& axes, bool zip = false);

} // namespace remora::campaign
