#include "remora_campaign/runner.hpp"

#include "remora/files/output_directory.hpp"
#include "remora_campaign/process_identity.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/resource.h>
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

fs::path log_of(const RunnerOptions& options, const std::string& id) {
    return options.work_directory / id / "solver.log";
}

// Opened by the manager rather than the child: a log that cannot be created is a storage
// failure to stop at, not a run whose last words silently go nowhere.
int open_log(const fs::path& log) {
    const int descriptor = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (descriptor < 0)
        throw StorageError("cannot create " + log.string() + ": " + std::strerror(errno));
    return descriptor;
}

fs::path solver_record_of(const RunnerOptions& options, const std::string& id) {
    return options.work_directory / id / "solver.pid";
}

// In the child, between fork and exec. No solver outlives its manager: it stays in the
// manager's process group (a ^C or a kill of the group reaches it), and the kernel kills it
// when the manager dies, kill -9 included (the parent-death signal survives the exec). A manager
// that died before the signal was set would never send it: the child then stops at once. The
// memory limit caps the address space, so that a job needing more fails there (the solver
// reports std::bad_alloc as out of memory) instead of taking the machine's memory from every
// other job.
[[noreturn]] void exec_solver(const RunnerOptions& options, pid_t manager, int log,
                              const char* solver, const char* scene, const char* run) {
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != manager) _exit(127);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    if (options.memory_limit_mb) {
        const rlim_t bytes = static_cast<rlim_t>(*options.memory_limit_mb) << 20;
        const rlimit limit{bytes, bytes};
        if (setrlimit(RLIMIT_AS, &limit) != 0) {
            static constexpr char message[] = "campaign: cannot set the memory limit\n";
            (void)!write(STDERR_FILENO, message, sizeof message - 1);
            _exit(127);
        }
    }
    execl(solver, solver, "run", scene, "--out", run, "--quiet", "--overwrite", "--threads", "1",
          static_cast<char*>(nullptr));
    _exit(127);
}

// WORK/<id>/solver.pid: "PID START_TICKS HOST" of the job's solver, so that a later manager
// can tell whether it still runs (START_TICKS is -1 where /proc cannot say).
void record_solver(const RunnerOptions& options, const std::string& id, pid_t solver) {
    const std::string text = std::to_string(solver) + " " +
                             std::to_string(process_start_ticks(solver).value_or(-1)) + " " +
                             host_name() + "\n";
    write_file_whole(solver_record_of(options, id), text);
}

// A solver an earlier manager started that still runs (one from a manager without the
// parent-death signal, or whose signal never came) is stopped before its job runs again: a job
// directory has one writer. A solver recorded on another host cannot be seen from here.
void stop_leftover_solver(const RunnerOptions& options, const std::string& id) {
    std::ifstream record(solver_record_of(options, id));
    long long pid = 0, ticks = 0;
    std::string host;
    if (!(record >> pid >> ticks >> host) || host != host_name()) return;
    const std::optional<long long> start =
        ticks >= 0 ? std::optional<long long>(ticks) : std::nullopt;
    if (!process_alive(pid, start)) return;
    std::fprintf(stderr, "stopping solver pid %lld, left running in %s by an earlier manager\n",
                 pid, (options.work_directory / id).c_str());
    kill(static_cast<pid_t>(pid), SIGKILL);
    for (int wait = 0; wait < 200 && process_alive(pid, start); ++wait)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (process_alive(pid, start))
        throw std::runtime_error("cannot stop solver pid " + std::to_string(pid) +
                                 ", left running in " + (options.work_directory / id).string() +
                                 " by an earlier manager");
}

pid_t start_solver(const RunnerOptions& options, const JobToRun& job) {
    const std::string scene = write_scene_file(options.work_directory, job.id, job.scene).string(),
                      solver = options.solver.string(),
                      run = run_directory_of(options.work_directory, job.id).string();
    const int log = open_log(log_of(options, job.id));
    const pid_t manager = getpid();
    const pid_t child = fork();
    if (child == 0) exec_solver(options, manager, log, solver.c_str(), scene.c_str(), run.c_str());
    close(log);
    if (child < 0)
        throw std::runtime_error(std::string("cannot fork a solver process: ") +
                                 std::strerror(errno));
    try {
        record_solver(options, job.id, child);
    } catch (...) { // an unrecorded solver would be a writer no later manager could see
        kill(child, SIGKILL);
        waitpid(child, nullptr, 0);
        throw;
    }
    return child;
}

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%g s", seconds);
    return text;
}

// "killed by signal 9 (SIGKILL; out of memory?)": the kernel's OOM killer sends SIGKILL, and
// this manager's own kills are reported as timeouts instead.
std::string ending_of(const RunnerOptions& options, int wait_status, const fs::path& run) {
    if (WIFSIGNALED(wait_status)) {
        const int signal = WTERMSIG(wait_status);
        const char* name = sigabbrev_np(signal);
        return "solver killed by signal " + std::to_string(signal) + " (SIG" + (name ? name : "?") +
               (signal == SIGKILL ? "; out of memory?)" : ")");
    }
    std::string text = "solver exited with code " + std::to_string(WEXITSTATUS(wait_status));
    if (WEXITSTATUS(wait_status) == 0)
        text += " but left no finished run (no " + std::string(manifest_file_name) + " in " +
                run.string() + ")";
    if (options.memory_limit_mb)
        text += " (memory_limit_mb " + std::to_string(*options.memory_limit_mb) + ")";
    return text;
}

// Throws StorageError for a failure the job's file system explains (full, read-only): the job
// then stays unfinished, to run again once the space is back.
JobOutcome finish(const RunnerOptions& options, const Running& running, int wait_status,
                  bool timed_out) {
    JobOutcome outcome;
    outcome.id = running.id;
    outcome.started_at = running.started_at;
    outcome.run_directory = run_directory_of(options.work_directory, running.id);
    outcome.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - running.start).count();
    const std::string last_words = log_tail(log_of(options, running.id));
    if (timed_out) {
        outcome.status = "timed_out";
        outcome.error = "killed after the per-job timeout of " + seconds_text(options.timeout_s) +
                        " (timeout_s): " + last_words;
    } else if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0 &&
               run_is_complete(outcome.run_directory)) {
        outcome.status = "done";
    } else {
        const std::string ending = ending_of(options, wait_status, outcome.run_directory);
        if (const auto problem = storage_problem(options.work_directory / running.id))
            throw StorageError(*problem + "; " + ending + ": " + last_words);
        outcome.status = "failed";
        outcome.error = ending + ": " + last_words;
    }
    return outcome;
}

} // namespace

void run_jobs(const std::vector<JobToRun>& jobs, const RunnerOptions& options,
              const std::function<void(const std::string&)>& on_started,
              const std::function<void(const JobOutcome&)>& on_finished) {
    std::map<pid_t, Running> running;
    // The first storage failure: no job starts after it, the running ones are seen to the end.
    std::optional<StorageError> stopped;
    const auto unless_storage_fails = [&](const std::function<void()>& step) {
        try {
            step();
        } catch (const StorageError& error) {
            if (!stopped) stopped = error;
        }
    };
    std::size_t next = 0;
    while ((!stopped && next < jobs.size()) || !running.empty()) {
        while (!stopped && next < jobs.size() && static_cast<int>(running.size()) < options.jobs)
            unless_storage_fails([&] {
                const JobToRun& job = jobs[next++];
                stop_leftover_solver(options, job.id);
                const fs::path run = run_directory_of(options.work_directory, job.id);
                if (run_is_complete(run)) { // finished before the manager died
                    on_finished({job.id, "done", "", 0.0, unix_time(), run});
                    return;
                }
                remove_leftovers(options.work_directory, job.id);
                const pid_t child = start_solver(options, job);
                running[child] = {job.id, std::chrono::steady_clock::now(), unix_time()};
                on_started(job.id);
            });
        int wait_status = 0;
        const pid_t ended = waitpid(-1, &wait_status, WNOHANG);
        if (ended > 0 && running.count(ended)) {
            const Running job = running[ended];
            running.erase(ended);
            unless_storage_fails([&] { on_finished(finish(options, job, wait_status, false)); });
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
    if (stopped) throw *stopped;
}

} // namespace remora::campaign
