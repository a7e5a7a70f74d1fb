#pragma once
// The local backend: each job is its own `solver` process, at most `jobs` at once, so that a
// crash in one never takes down the others or the manager, and none outlives the manager. A
// job writes into WORK/<id>/run, which the solver creates whole or not at all, its manifest of
// checksums last; the manager hands the directory over for ingest, which checks the manifest.
#include "remora_campaign/job_directory.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace remora::campaign {

struct JobToRun {
    std::string id;
    nlohmann::json scene; // resolved, in the scene's own units
};

struct JobOutcome {
    std::string id;
    std::string status; // done, failed or timed_out
    std::string error;  // why it failed, with the solver's last words
    double wall_time_s = 0.0;
    double started_at = 0.0; // Unix time
    std::filesystem::path run_directory;
};

struct RunnerOptions {
    std::filesystem::path solver;
    std::filesystem::path work_directory;
    int jobs = 2;
    double timeout_s = 7200.0;                // a job running longer is killed (SIGKILL)
    std::optional<long long> memory_limit_mb; // each solver's address space (RLIMIT_AS)
};

// Runs every job and calls on_started / on_finished from the calling thread, in the order
// things happen. Each solver's pid is recorded in WORK/<id>/solver.pid; before a job runs, a
// solver recorded there that still runs (left by an earlier manager) is stopped, and what an
// interrupted run left (.partial files and directories) is removed. A job whose run directory
// is already complete (a manager killed after the solver finished) is not run again: it is
// reported done at once. When the job directories
// cannot be written (StorageError, also for a solver that failed on a full or read-only file
// system), no further job starts; the running ones are seen to the end, then the first such
// error is thrown. A job whose outcome it prevented is never reported finished: to the caller
// it is still running.
void run_jobs(const std::vector<JobToRun>& jobs, const RunnerOptions& options,
              const std::function<void(const std::string& id)>& on_started,
              const std::function<void(const JobOutcome&)>& on_finished);

} // namespace remora::campaign
