#include "remora_campaign/runner.hpp"

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <map>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

double unix_time() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

struct Running {
    std::string id;
    std::chrono::steady_clock::time_point start;
    double started_at;
};

pid_t start_solver(const RunnerOptions& options, const JobToRun& job) {
    const fs::path scene_file = write_scene_file(options.work_directory, job.id, job.scene);
    const std::string log = (options.work_directory / job.id / "solver.log").string();
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error("cannot fork a solver process");
    if (child == 0) {
        const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out >= 0) {
            dup2(out, STDOUT_FILENO);
            dup2(out, STDERR_FILENO);
        }
        const std::string solver = options.solver.string(), scene = scene_file.string(),
                          run = run_directory_of(options.work_directory, job.id).string();
        execl(solver.c_str(), solver.c_str(), "run", scene.c_str(), "--out", run.c_str(), "--quiet",
              "--overwrite", "--threads", "1", static_cast<char*>(nullptr));
        _exit(127);
    }
    return child;
}

JobOutcome finish(const RunnerOptions& options, const Running& running, int wait_status,
                  bool timed_out) {
    JobOutcome outcome;
    outcome.id = running.id;
    outcome.started_at = running.started_at;
    outcome.run_directory = run_directory_of(options.work_directory, running.id);
    outcome.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - running.start).count();
    const fs::path log = options.work_directory / running.id / "solver.log";
    if (timed_out) {
        outcome.status = "timed_out";
        outcome.error =
            "killed after the per-job timeout of " + std::to_string(options.timeout_s) + " s";
    } else if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0 &&
               fs::exists(outcome.run_directory / "result.json")) {
        outcome.status = "done";
        stamp_result(outcome.run_directory);
    } else {
        outcome.status = "failed";
        std::ostringstream reason;
        if (WIFSIGNALED(wait_status))
            reason << "solver killed by signal " << WTERMSIG(wait_status);
        else
            reason << "solver exited with code " << WEXITSTATUS(wait_status);
        outcome.error = reason.str() + ": " + log_tail(log);
    }
    return outcome;
}

} // namespace

void run_jobs(const std::vector<JobToRun>& jobs, const RunnerOptions& options,
              const std::function<void(const std::string&)>& on_started,
              const std::function<void(const JobOutcome&)>& on_finished) {
    std::map<pid_t, Running> running;
    std::size_t next = 0;
    while (next < jobs.size() || !running.empty()) {
        while (next < jobs.size() && static_cast<int>(running.size()) < options.jobs) {
            const JobToRun& job = jobs[next++];
            const fs::path complete = run_directory_of(options.work_directory, job.id);
            if (stamp_if_complete(complete)) { // finished before the manager died
                on_finished({job.id, "done", "", 0.0, unix_time(), complete});
                continue;
            }
            const pid_t child = start_solver(options, job);
            running[child] = {job.id, std::chrono::steady_clock::now(), unix_time()};
            on_started(job.id);
        }
        int wait_status = 0;
        const pid_t ended = waitpid(-1, &wait_status, WNOHANG);
        if (ended > 0 && running.count(ended)) {
            const Running job = running[ended];
            running.erase(ended);
            on_finished(finish(options, job, wait_status, false));
            continue;
        }
        for (auto it = running.begin(); it != running.end();) {
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start)
                    .count();
            if (elapsed <= options.timeout_s) {
                ++it;
                continue;
            }
            kill(it->first, SIGKILL);
            waitpid(it->first, &wait_status, 0);
            on_finished(finish(options, it->second, wait_status, true));
            it = running.erase(it);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

} // namespace remora::campaign
