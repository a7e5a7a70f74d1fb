#pragma once
// What `campaign run` does with each point of a grid, and what that will cost: the choice the
// run itself makes, and `campaign plan` (or `campaign run --dry-run`), which shows it before
// anything runs, as `snakemake -n` does.
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/commands.hpp"
#include "remora_campaign/store.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace remora::campaign {

// Whether `campaign run` starts a job now: pending and unfinished ones always, damaged results
// always, failed ones with --retry-failed, stale results with --rerun-stale. A job in Slurm's
// hands is watched instead (in_slurm).
bool needs_run(const JobRow& row, const RunOptions& options);

// Handed to Slurm and not seen finished yet: watched again, never run a second time.
bool in_slurm(const JobRow& row);

// cached, stale, damaged, failed, timed_out, running, queued (in Slurm's queue) or missing.
std::string state_of(const JobRow& row);

// A finished run in the database, as a yardstick for the cost of jobs not yet run.
struct RecordedRun {
    std::string job_id;
    nlohmann::json flat_scene; // the scene flattened: JSON pointer -> value
    double wall_time_s = 0.0;
    double particles = 0.0;
    double steps = 0.0;
};

// Every finished run of the database, the newest first.
std::vector<RecordedRun> recorded_runs(Store& store);

struct CostEstimate {
    double seconds = 0.0;
    std::string basis; // "like job 3f2a1b2c3d4e (2 scene fields differ; particles x2)"
};

// A job's cost from the recorded run nearest to it, the one whose scene differs from the
// job's in the fewest fields (the newest of equals): its time per particle per step, times the
// job's particles (the recorded run's, scaled by the scene's particle counts, the fields named
// "particles") and expected steps (the recorded run's, scaled by the scene's t_end and by the
// inverse of its h_min, and capped at its max_steps). Nothing when there is no recorded run.
std::optional<CostEstimate> estimate_cost(const nlohmann::json& scene,
                                          const std::vector<RecordedRun>& runs);

// What a job is expected to cost, to order jobs by: estimate_cost's seconds where the database
// has a run, else the scene's particles^(4/3) times its t_end (the cost per step grows as N
// and the step count as 1/h, as N^(1/3)), a relative figure only.
double expected_cost(const nlohmann::json& scene, const std::vector<RecordedRun>& runs);

struct PlanInput {
    const CampaignSpec& spec;
    const std::vector<Job>& jobs;         // the points, --only applied
    const std::vector<JobRow>& known;     // those the database knows
    const std::vector<RecordedRun>& runs; // for the estimates
    const RunOptions& options;
    std::string solver_version;
    std::filesystem::path database;
    int parallel = 1; // solver processes at once
};

// Every point with its axis values, job id, state and whether the run would start it, then the
// counts and the estimated cost of what would run, saying how it was estimated.
void print_plan(std::ostream& out, const PlanInput& input);

} // namespace remora::campaign
