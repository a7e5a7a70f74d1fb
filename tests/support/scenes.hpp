#pragma once
// Scenes and particle sets that several tests build.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <cstdint>

namespace remora::testing {

// A periodic unit box with gas at the given pressure and the default scheme.
Scene periodic_box_scene(double pressure = 1.0);

// drag_mach1.json with a 2000-particle medium and a short clump relaxation, in the user's
// units; glasses cached in /tmp as the other drag tests do.
Scene user_drag_scene();

// N particles at random positions in the scene's box, with random masses in [0.5, 1.5] m,
// random velocities of rms speed velocity_scale and random internal energies in [0.5, 1.5].
Particles random_hot_particles(const Scene& scene, std::size_t count, double velocity_scale,
                               std::uint64_t seed);

// |x_i - x_j| with the minimum image, for brute-force sums.
double minimum_image_distance(const Particles& particles, const Box& box, std::size_t i,
                              std::size_t j);

} // namespace remora::testing
