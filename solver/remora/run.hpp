#pragma once
// The step loop that ties the modules together and writes a run's outputs:
//   DIR/resolved.json, DIR/snapshot_NNNN.hdf5, DIR/series.csv, DIR/result.json (last).
#include "remora/simulation.hpp"
#include "remora/spec/scene.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>

namespace remora {

struct RunOptions {
    std::filesystem::path out;
    bool quiet = false;
    bool overwrite = false;
    // The most the run may take, in bytes (--memory-limit), beside the memory available.
    std::optional<double> memory_limit;
};

// Called after every step; at_output_time is true when the step landed on a snapshot time.
using StepCallback = std::function<void(const Simulation&, double dt, bool at_output_time)>;

// Advances the simulation to the end its scene sets (t_end or max_steps), landing exactly on
// each of the scene's snapshot times. Throws NumericalError on a bad time step.
void integrate(Simulation& simulation, const StepCallback& after_step = {});

// Runs the scene to its end and returns the result record. Throws SpecError for bad input
// (a scene whose estimated memory exceeds the memory available among it, before anything is
// allocated) and NumericalError for numerical trouble; in both cases nothing appears at
// options.out.
nlohmann::json run_scene(const Scene& scene, const RunOptions& options);

} // namespace remora
