#pragma once
// The step loop: blocks of steps from the start to the end the scene sets (t_end or
// max_steps), each clipped to land exactly on the scene's snapshot times. The application
// (app/run) and the clump's relaxation (ic/clump) both drive a simulation through it.
#include "remora/integrate/simulation.hpp"
#include "remora/spec/scene.hpp"

#include <functional>

namespace remora {

// Called after every step; at_output_time is true when the step landed on a snapshot time.
using StepCallback = std::function<void(const Simulation&, double dt, bool at_output_time)>;

// Advances the simulation to the end its scene sets. Throws NumericalError on a bad time step.
void integrate(Simulation& simulation, const StepCallback& after_step = {});

// Whether the scene asks for a snapshot of its initial state (a snapshot time of 0).
bool snapshot_at_start(const Scene& scene);

} // namespace remora
