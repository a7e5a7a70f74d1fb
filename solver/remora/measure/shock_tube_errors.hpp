#pragma once
// A shock tube's L1 errors against the exact Riemann solution (analytic/riemann.hpp): the mean
// over the particles in a window of |rho - rho_exact|, |v_x - v_exact| and |P - P_exact|, at
// the particles' own x and the run's time. The window keeps out the waves of a periodic box's
// mirrored interface.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <cstddef>

namespace remora::measure {

struct ShockTubeErrors {
    double density = 0.0, velocity = 0.0, pressure = 0.0;
    std::size_t particles = 0; // within the window
};

// Throws std::invalid_argument when no particle lies in the window or time is not positive.
ShockTubeErrors shock_tube_errors(const Particles& particles, const ShockTubeConfig& config,
                                  double gamma, double time);

} // namespace remora::measure
