#pragma once
// The Slurm backend: the jobs a campaign still needs go to the cluster as one job array,
// whose task ids the manager records before it waits; it then polls the queue and hands each
// task that has left it over for ingest, as the local backend does with finished processes.
// Array tasks never touch the database. A manager killed while the array runs loses
// nothing: the next one is given the recorded tasks and watches them instead of submitting
// them again.
#include "remora_campaign/runner.hpp"
#include "remora_campaign/slurm_resources.hpp"
#include "remora_campaign/slurm_script.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace remora::campaign {

struct SlurmTask {
    std::string job_id;   // the campaign's job
    std::string task_id;  // <array job id>_<index>
    bool running = false; // already recorded as running
};

struct SlurmOptions {
    SlurmResources resources;
    std::string campaign; // names the array's files, WORK/slurm/<campaign>-<n>.*
    std::string job_name; // slurm_job_name(campaign, database)
    std::filesystem::path solver;
    std::filesystem::path work_directory;
    std::filesystem::path template_file = default_array_template();
    double poll_seconds = 5.0;
    int squeue_attempts = 3; // failures in a row before giving up
};

struct SlurmEvents {
    // Right after sbatch returns, before any waiting: the tasks to record.
    std::function<void(const std::vector<SlurmTask>&)> submitted;
    // Seen running, or seen finished without having been seen running. started_at: Unix time.
    std::function<void(const SlurmTask&, const std::string& node, double started_at)> started;
    std::function<void(const JobOutcome&)> finished;
};

// Submits `jobs` as one array (a job whose run directory is already complete is reported
// done at once instead), then watches those tasks and `attached` until each has left the
// queue. Throws std::runtime_error when sbatch refuses or squeue keeps failing; recorded
// tasks stay queued for the next manager.
void run_on_slurm(const std::vector<JobToRun>& jobs, std::vector<SlurmTask> attached,
                  const SlurmOptions& options, const SlurmEvents& events);

} // namespace remora::campaign
