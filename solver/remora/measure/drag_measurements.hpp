#pragma once
// A drag scene's measurements, switched on by its phase field: the clump series (clump.csv),
// remoras (remora_path.csv) and the radial distribution (radial.csv) while running, the drag
// record at the end.
#include "remora/integrate/simulation.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/measure/remoras.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <vector>

namespace remora::measure {

class DragMeasurements {
public:
    // Inactive (and free) unless the particles carry phases. scene in internal units.
    DragMeasurements(const Scene& scene, const Simulation& simulation,
                     const std::filesystem::path& directory);

    bool active() const { return series_.has_value(); }
    void after_step(const Simulation& simulation, double dt);
    // Closes the files and returns the drag record (drag_summary.hpp).
    nlohmann::json finish(double gas_density);

private:
    void record(const ClumpSample& sample);

    const Scene& scene_;
    std::filesystem::path directory_;
    std::optional<ClumpSeriesWriter> series_;
    std::optional<RemoraTracker> remoras_;
    std::optional<RadialDistribution> radial_;
    std::vector<ClumpSample> samples_;
};

} // namespace remora::measure
