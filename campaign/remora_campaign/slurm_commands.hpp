#pragma once
// The three Slurm commands the manager needs, run from PATH with SLURM_CONF as the user set
// it: sbatch to submit, squeue to watch, scontrol to ask why a task ended. sacct would keep
// records longer, but many clusters (and the test cluster) have no accounting.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace remora::campaign {

// An array task still in the queue.
struct QueuedTask {
    std::string state; // PENDING, RUNNING, COMPLETING, ...
    std::string node;  // empty until it runs
};

// What Slurm says of a task that has left the queue.
struct TaskRecord {
    std::string state;     // COMPLETED, FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, ...
    std::string reason;    // None, NonZeroExitCode, TimeLimit, ...
    std::string exit_code; // exit status:signal, e.g. 3:0
    std::string node;      // where its batch script ran; empty when it never started
    double run_time_s = 0.0;
};

// `sbatch --parsable SCRIPT`: the array's job id. Throws std::runtime_error with sbatch's
// message when it refuses.
std::string submit_batch_script(const std::filesystem::path& script);

// `squeue -h -r --name JOB_NAME`: the tasks of the arrays of that name still queued or
// running, by task id ("123_4"). By name rather than by job id because squeue -j fails for
// an array the controller has already forgotten, the usual case after a long absence.
// Throws std::runtime_error when squeue fails.
std::map<std::string, QueuedTask> queued_tasks(const std::string& job_name);

// `scontrol show job TASK_ID`; nullopt once the controller has forgotten the task (MinJobAge
// after it ended, 300 s by default) or when scontrol fails.
std::optional<TaskRecord> task_record(const std::string& task_id);

// The parsers of the two outputs above, for the tests.
std::map<std::string, QueuedTask> parse_squeue(const std::string& text);
std::optional<TaskRecord> parse_scontrol_job(const std::string& text);

} // namespace remora::campaign
