#include "remora_campaign/slurm_backend.hpp"

#include "remora_campaign/slurm_commands.hpp"

#include <chrono>
#include <fstream>
#include <map>
#include <stdexcept>
#include <thread>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double unix_time() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// The first free WORK/slurm/<campaign>-<n>: every array keeps its own tasks file and script,
// so that what an older array ran can still be read while it is reattached to.
fs::path next_array_stem(const fs::path& directory, const std::string& campaign) {
    for (int n = 1;; ++n) {
        const fs::path stem = directory / (campaign + "-" + std::to_string(n));
        if (!fs::exists(stem.string() + ".tasks")) return stem;
    }
}

fs::path task_log(const SlurmOptions& options, const SlurmTask& task) {
    return options.work_directory / "slurm" / (task.task_id + ".out");
}

fs::path solver_log(const SlurmOptions& options, const std::string& job_id) {
    return options.work_directory / job_id / "slurm.log";
}

std::vector<SlurmTask> submit_array(const std::vector<JobToRun>& jobs,
                                    const SlurmOptions& options) {
    const fs::path directory = options.work_directory / "slurm";
    fs::create_directories(directory);
    const fs::path stem = next_array_stem(directory, options.campaign);
    const fs::path tasks_file = stem.string() + ".tasks", script_file = stem.string() + ".sbatch";
    const ArrayScript script{options.job_name,       jobs.size(),
                             options.resources,      tasks_file,
                             options.solver,         options.work_directory,
                             directory / "%A_%a.out"};
    const std::string script_text = array_script(script, options.template_file);
    std::ofstream tasks(tasks_file);
    for (const JobToRun& job : jobs) {
        write_scene_file(options.work_directory, job.id, job.scene);
        // An older attempt's log would be taken for this one's if the task never starts.
        fs::remove(solver_log(options, job.id));
        tasks << job.id << '\n';
    }
    tasks.close();
    if (!tasks) throw std::runtime_error(tasks_file.string() + ": cannot write the task list");
    std::ofstream(script_file) << script_text;
    const std::string array = submit_batch_script(script_file);
    std::vector<SlurmTask> submitted;
    for (std::size_t index = 0; index < jobs.size(); ++index)
        submitted.push_back({jobs[index].id, array + "_" + std::to_string(index + 1)});
    return submitted;
}

std::string failure_reason(const SlurmTask& task, const std::optional<TaskRecord>& record) {
    const std::string name = "Slurm task " + task.task_id;
    if (!record) return name + " finished without a result (Slurm no longer knows the task)";
    const std::string without = record->state == "COMPLETED" ? " without a result" : "";
    return name + " " + record->state + without + " (reason " + record->reason + ", exit code " +
           record->exit_code + ")";
}

// The solver's last words, or the task's own when the solver never started.
std::string last_words(const SlurmOptions& options, const SlurmTask& task) {
    const std::string solver = log_tail(solver_log(options, task.job_id));
    if (!solver.empty()) return solver;
    const std::string own = log_tail(task_log(options, task));
    return own.empty() ? "no log" : own;
}

// A task that has left the queue: done when the solver published its run directory, else
// failed (timed out when Slurm stopped it at its time limit) with what Slurm and the logs say.
JobOutcome outcome_of(const SlurmTask& task, const std::optional<TaskRecord>& record,
                      const SlurmOptions& options, double watched_s) {
    JobOutcome outcome;
    outcome.id = task.job_id;
    outcome.run_directory = run_directory_of(options.work_directory, task.job_id);
    outcome.wall_time_s = record && record->run_time_s > 0.0 ? record->run_time_s : watched_s;
    if (run_is_complete(outcome.run_directory)) {
        outcome.status = "done";
        return outcome;
    }
    outcome.status = record && record->state == "TIMEOUT" ? "timed_out" : "failed";
    outcome.error = failure_reason(task, record) + ": " + last_words(options, task);
    return outcome;
}

void pause(const SlurmOptions& options) {
    std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_seconds));
}

// squeue, retried: a controller that restarts or is busy answers again within seconds.
std::map<std::string, QueuedTask> poll_queue(const SlurmOptions& options) {
    for (int attempt = 1;; ++attempt) {
        try {
            return queued_tasks(options.job_name);
        } catch (const std::runtime_error& error) {
            if (attempt >= options.squeue_attempts)
                throw std::runtime_error(std::string(error.what()) + " (" +
                                         std::to_string(attempt) +
                                         " times in a row); the jobs stay queued in the "
                                         "database: run the same command again to reattach");
        }
        pause(options);
    }
}

double seconds_since(const std::map<std::string, Clock::time_point>& starts,
                     const std::string& task_id) {
    const auto start = starts.find(task_id);
    if (start == starts.end()) return 0.0;
    return std::chrono::duration<double>(Clock::now() - start->second).count();
}

void watch(std::vector<SlurmTask> tasks, const SlurmOptions& options, const SlurmEvents& events) {
    std::map<std::string, Clock::time_point> seen_running;
    while (!tasks.empty()) {
        const std::map<std::string, QueuedTask> queue = poll_queue(options);
        for (auto task = tasks.begin(); task != tasks.end();) {
            const auto queued = queue.find(task->task_id);
            if (queued == queue.end()) {
                const std::optional<TaskRecord> record = task_record(task->task_id);
                // Started and ended between two polls: it ran all the same.
                if (!task->running && record && !record->node.empty())
                    events.started(*task, record->node, unix_time() - record->run_time_s);
                events.finished(
                    outcome_of(*task, record, options, seconds_since(seen_running, task->task_id)));
                task = tasks.erase(task);
                continue;
            }
            if (queued->second.state == "RUNNING" && !task->running) {
                task->running = true;
                seen_running[task->task_id] = Clock::now();
                events.started(*task, queued->second.node, unix_time());
            }
            ++task;
        }
        if (!tasks.empty()) pause(options);
    }
}

} // namespace

void run_on_slurm(const std::vector<JobToRun>& jobs, std::vector<SlurmTask> attached,
                  const SlurmOptions& options, const SlurmEvents& events) {
    std::vector<JobToRun> to_submit;
    for (const JobToRun& job : jobs) {
        const fs::path run = run_directory_of(options.work_directory, job.id);
        if (run_is_complete(run)) { // finished before the last manager could ingest it
            events.finished({job.id, "done", "", 0.0, 0.0, run});
        } else {
            remove_leftovers(options.work_directory, job.id);
            to_submit.push_back(job);
        }
    }
    if (!to_submit.empty()) {
        const std::vector<SlurmTask> submitted = submit_array(to_submit, options);
        events.submitted(submitted);
        attached.insert(attached.end(), submitted.begin(), submitted.end());
    }
    watch(std::move(attached), options, events);
}

} // namespace remora::campaign
