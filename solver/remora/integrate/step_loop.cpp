#include "remora/integrate/step_loop.hpp"

#include "remora/core/health.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace remora {

namespace {

// Times closer than this fraction of the step count as reached, so that a step clipped to
// land on a target is not followed by a sliver of a step.
constexpr double time_slack = 1e-12;

class SnapshotSchedule {
public:
    SnapshotSchedule(std::vector<double> times) : times_(std::move(times)) {
        std::sort(times_.begin(), times_.end());
    }
    double next_after(double time) const {
        for (const double t : times_)
            if (t > time * (1.0 + time_slack) + time_slack) return t;
        return std::numeric_limits<double>::infinity();
    }
    bool due(double previous, double now) const {
        return std::any_of(times_.begin(), times_.end(), [&](double t) {
            return t > previous * (1.0 + time_slack) && t <= now * (1.0 + time_slack) + time_slack;
        });
    }
    bool includes_start() const { return !times_.empty() && times_.front() == 0.0; }

private:
    std::vector<double> times_;
};

bool finished(const Scene& scene, const Simulation& simulation) {
    const auto& integrator = scene.integrator;
    if (integrator.max_steps && simulation.steps() >= *integrator.max_steps) return true;
    return integrator.t_end && simulation.time() >= *integrator.t_end * (1.0 - time_slack);
}

// The next block: one global step, or with individual steps the span of the longest (both
// clipped to land on the next snapshot and on t_end).
double choose_block(const Scene& scene, const Simulation& simulation,
                    const SnapshotSchedule& snapshots) {
    const TimestepLimit limit = simulation.next_timestep();
    double dt = simulation.longest_block(limit);
    const double time = simulation.time();
    dt = std::min(dt, snapshots.next_after(time) - time);
    if (scene.integrator.t_end) dt = std::min(dt, *scene.integrator.t_end - time);
    const std::uint64_t id = simulation.particles().ids()[limit.particle];
    if (!std::isfinite(dt))
        throw NumericalError(id, simulation.steps(), "time_step",
                             "is unbounded: no force acts and no t_end is set");
    if (limit.dt < scene.integrator.dt_min) {
        // In %g form: std::to_string's six fixed decimals print 1e-13 as 0.000000.
        std::ostringstream problem;
        problem << "fell to " << limit.dt << ", below dt_min = " << scene.integrator.dt_min << " ("
                << limit.criterion << " limit)";
        throw NumericalError(id, simulation.steps(), "time_step", problem.str());
    }
    return dt;
}

} // namespace

bool snapshot_at_start(const Scene& scene) {
    return SnapshotSchedule(scene.output.snapshot_times).includes_start();
}

void integrate(Simulation& simulation, const StepCallback& after_step) {
    const Scene& scene = simulation.scene();
    const SnapshotSchedule snapshots(scene.output.snapshot_times);
    while (!finished(scene, simulation)) {
        if (simulation.synchronised())
            simulation.start_block(choose_block(scene, simulation, snapshots));
        const double previous = simulation.time();
        const double dt = simulation.advance();
        if (after_step) after_step(simulation, dt, snapshots.due(previous, simulation.time()));
    }
}

} // namespace remora
