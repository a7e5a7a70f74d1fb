#pragma once
// Kick-drift-kick leapfrog over each particle's own step (time_bins.hpp). A step from t0 to
// t0 + dt opens with a half kick, v_half = v + a dt/2; every particle drifts at its v_half;
// forces are evaluated at the end with v and u predicted there; the closing kick is
// v = v_half + a' dt/2. With global steps every particle opens and closes together.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/integrate/time_bins.hpp"

#include <vector>

namespace remora {

// The half-step velocities and energies: integrator state, not particle fields.
struct HalfStep {
    std::vector<double> vx, vy, vz, u;

    void resize(std::size_t count);
    void reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch);
};

// Opening half kicks of the particles that start a step now.
void open_steps(Particles& particles, HalfStep& half, const TimeBins& bins,
                const ActiveSet& starting);

// Moves every particle by dt at its half-step velocity.
void drift(Particles& particles, const HalfStep& half, const Box& box, double dt);

// Velocities and energies now, from each particle's half step and last forces: predicted for
// particles in mid-step, and those the forces of the particles whose step ends now see.
void predict(Particles& particles, const HalfStep& half, const TimeBins& bins);

// Closing half kicks, with the new forces, of the particles whose step ends now.
void close_steps(Particles& particles, const HalfStep& half, const TimeBins& bins,
                 const ActiveSet& ending);

// After the limiter cut particle i's step from former_length to its present one: the opening
// kick, and the drift since, become those of the shorter step.
void shorten_step(Particles& particles, HalfStep& half, const TimeBins& bins, const Box& box,
                  std::size_t i, double former_length);

} // namespace remora
