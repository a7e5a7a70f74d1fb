#pragma once
// Remoras (brief, "The question"): hot particles trapped with the clump. The rule, also in
// the README: a hot particle is trapped while it lies within radius_h_hot x h_hot of the
// clump's centre of mass, and it is a remora once it has stayed trapped without a break for
// longer than 2 r / (speed_fraction x V), V the clump's speed relative to the hot gas. A
// particle that stays inside a sphere of radius r for that long has moved, on average, with
// the clump to within speed_fraction x V; gas that flows past crosses the sphere in 2 r / V.
// The rule asks for co-motion on average, not at every instant, because remoras oscillate.
//
// The tracker counts under a main rule and a few variants (the main radius x 0.75 and x 1.5,
// the main speed fraction x 2 and x 0.5), so that a run reports how the count moves with the
// rule. It also keeps the clump-frame path of every hot particle that comes within the
// largest radius, and writes the path of the longest-trapped one (remora_path.csv).
//
// Also the radial distribution of hot particles about the clump's centre: the pair count
// in 2.5 kpc shells out to 0.5 Mpc, normalised by the count a uniform medium would give, and
// accumulated over the steps after the transient.
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/measure/clump_tracker.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <unordered_map>
#include <vector>

namespace remora::measure {

struct RemoraRule {
    double radius_h_hot = 2.0;   // trap radius in units of the mean hot smoothing length
    double speed_fraction = 1.0; // the mean co-motion it implies, in units of V
};

// The main rule first, then its variants.
std::vector<RemoraRule> remora_rules(const RemoraRule& main);

class RemoraTracker {
public:
    // Counts after transient enter the time means; remora_path.csv is in the output units.
    RemoraTracker(std::uint64_t max_id, std::vector<RemoraRule> rules, double transient,
                  const OutputUnits& units);

    // Advances every hot particle's trapped time by dt; returns the count under the main rule.
    long update(const Particles& particles, const Box& box, const ClumpSample& clump, double dt);

    // Per rule: the time mean after the transient, the maximum and the final count; and which
    // particle remora_path.csv follows (its longest trap in internal units).
    nlohmann::json summary() const;
    // time, clump-frame position and velocity, and whether the main rule counts it then.
    void write_path_csv(const std::filesystem::path& file) const;

private:
    struct PathPoint {
        double time;
        Vector3 offset, relative_velocity;
        bool remora;
    };
    struct RuleCount {
        RemoraRule rule;
        std::vector<double> trapped_time; // by particle id
        double weighted_count = 0.0;      // integral of the count over time after the transient
        long max = 0, final = 0;
    };
    std::uint64_t longest_trapped_id() const; // paths_ must not be empty

    std::vector<RuleCount> counts_;
    std::vector<double> longest_trap_; // by particle id, main rule
    // The ids with a nonzero trapped time under some rule, and the update at which each id
    // was last within the watch radius.
    std::vector<std::uint64_t> timed_, newly_timed_;
    std::vector<long> last_seen_;
    long updates_ = 0;
    std::unordered_map<std::uint64_t, std::vector<PathPoint>> paths_;
    double transient_;
    OutputUnits units_;
    double measured_time_ = 0.0;
};

class RadialDistribution {
public:
    RadialDistribution(double shell_width, double max_radius);
    void accumulate(const Particles& particles, const Box& box, const ClumpSample& clump);
    // radius (in the output units), 1 + xi(r)
    void write_csv(const std::filesystem::path& file, const OutputUnits& units) const;

private:
    double shell_width_;
    std::vector<double> counts_;
    double expected_per_volume_ = 0.0; // sum over samples of the hot number density
};

} // namespace remora::measure
