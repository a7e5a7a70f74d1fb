#pragma once
// Numerical trouble stops a run: a NaN or Inf, a negative density or internal energy, a time
// step below its floor, or an h iteration that fails. The error names the particle id, the
// step and the quantity, and the solver exits with code 3 without writing a result.
#include "remora/core/active_set.hpp"
#include "remora/core/particles.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace remora {

class NumericalError : public std::runtime_error {
public:
    NumericalError(std::uint64_t particle_id, long step, const std::string& quantity,
                   const std::string& problem);
    std::uint64_t particle_id;
    long step;
    std::string quantity;
};

// Checks every enabled field for NaN/Inf, and density > 0, internal energy >= 0 and
// smoothing length > 0. Throws NumericalError for the first bad particle found, looking at the
// particles' own state before the pair sums (accelerations, du/dt, ...) that a bad value
// spreads to.
void check_particles(const Particles& particles, long step);
// The same for the active particles only: with individual steps the others keep the state of
// their last step's end, checked then (every particle is active at a block's end).
void check_particles(const Particles& particles, long step, const ActiveSet& active);

} // namespace remora
