#pragma once
// The application: a scene run through the step loop, with a run's outputs written:
//   DIR/resolved.json, DIR/snapshot_NNNN.hdf5, DIR/series.csv, DIR/result.json (last).
#include "remora/spec/scene.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>

namespace remora {

struct RunOptions {
    std::filesystem::path out;
    bool quiet = false;
    bool overwrite = false;
    // The most the run may take, in bytes (--memory-limit), beside the memory available.
    std::optional<double> memory_limit;
};

// Runs the scene to its end and returns the result record. Throws SpecError for bad input
// (a scene whose estimated memory exceeds the memory available among it, before anything is
// allocated) and NumericalError for numerical trouble; in both cases nothing appears at
// options.out.
nlohmann::json run_scene(const Scene& scene, const RunOptions& options);

} // namespace remora
