// `campaign run`: the campaign's jobs into the database, then the missing ones through the
// local backend or Slurm, each outcome recorded as it comes.
#include "remora_campaign/commands.hpp"

#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/plan.hpp"
#include "remora_campaign/process_identity.hpp"
#include "remora_campaign/progress.hpp"
#include "remora_campaign/runner.hpp"
#include "remora_campaign/slurm_backend.hpp"
#include "remora_campaign/store.hpp"
#include "remora_campaign/subprocess.hpp"
#include "remora_campaign/work_directory_lock.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <iostream>
#include <map>
#include <set>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

fs::path solver_of(const CommonOptions& common) {
    if (!common.solver.empty()) return common.solver;
    // Built side by side: build/campaign/campaign and build/solver/solver.
    const fs::path beside =
        fs::absolute(common.program).parent_path().parent_path() / "solver/solver";
    if (fs::exists(beside)) return beside;
    throw std::runtime_error("cannot find the solver binary beside " + common.program.string() +
                             "; give it with --solver");
}

// The cache key's second half: what `solver --version` says (git describe plus a hash of
// the sources that built it).
std::string solver_version(const fs::path& solver) {
    const ProgramOutput output = run_program({solver.string(), "--version"});
    std::string version = output.out;
    while (!version.empty() && (version.back() == '\n' || version.back() == ' '))
        version.pop_back();
    if (output.exit_code != 0 || version.empty())
        throw std::runtime_error(solver.string() + " --version failed" +
                                 (output.err.empty() ? "" : ": " + output.err));
    return version;
}

// The points --only keeps: for each AXIS=VALUES, those whose AXIS takes one of VALUES. An axis
// the campaign lacks, or a value the axis lacks, is an error: it would silently drop the run.
std::vector<Job> restrict_jobs(const CampaignSpec& spec, std::vector<Job> jobs,
                               const std::vector<std::string>& only) {
    for (const std::string& restriction : only) {
        const auto equals = restriction.find('=');
        const std::string name = restriction.substr(0, equals);
        const auto axis = std::find_if(spec.axes.begin(), spec.axes.end(),
                                       [&](const Axis& a) { return a.name == name; });
        if (equals == std::string::npos || axis == spec.axes.end())
            throw SpecError("--only " + restriction + ": campaign " + spec.name +
                            " has no axis \"" + name + "\"");
        nlohmann::json values;
        try {
            values = nlohmann::json::parse(restriction.substr(equals + 1));
        } catch (const nlohmann::json::parse_error&) {
            throw SpecError("--only " + restriction + ": the values are not JSON");
        }
        if (!values.is_array()) values = nlohmann::json::array({values});
        for (const auto& value : values)
            if (std::find(axis->values.begin(), axis->values.end(), value) == axis->values.end())
                throw SpecError("--only " + restriction + ": axis " + name + " has no value " +
                                value.dump());
        std::erase_if(jobs, [&](const Job& job) {
            return std::find(values.begin(), values.end(), job.coordinates.at(name)) ==
                   values.end();
        });
    }
    return jobs;
}

// The local backend leaves the spec's slurm_only points to a cluster, and says so (also with
// --quiet, since a table missing those cells needs the reason).
std::vector<Job> without_slurm_only(const CampaignSpec& spec, std::vector<Job> jobs,
                                    const RunOptions& options) {
    const auto skipped =
        std::erase_if(jobs, [&](const Job& job) { return is_slurm_only(spec, job); });
    if (skipped > 0)
        std::fprintf(stderr,
                     "%s: %zu %s marked slurm_only in the spec, too costly here, and left out; "
                     "`campaign run %s --backend slurm` runs them\n",
                     spec.name.c_str(), static_cast<std::size_t>(skipped),
                     skipped == 1 ? "point is" : "points are", options.spec.c_str());
    return jobs;
}

// What a run has to do: the jobs to start, the jobs already in Slurm's hands, and how many
// of this run's points are cached, failed before (and not retried) or damaged (and rerun).
struct Work {
    std::vector<JobToRun> to_run;
    std::vector<SlurmTask> in_slurm;
    std::size_t cached = 0, stale = 0, failed_before = 0, damaged = 0;
};

bool failed(const JobRow& row) {
    return row.status == JobStatus::failed || row.status == JobStatus::timed_out;
}

// The costliest jobs start first, so that the last to finish are short ones and no worker
// idles while one long job runs alone (Tables 2 and 3 had ended on a ×5 job for a minute).
void order_longest_first(Store& store, std::vector<JobToRun>& jobs) {
    const std::vector<RecordedRun> runs = recorded_runs(store);
    std::vector<std::pair<double, JobToRun>> costed;
    for (JobToRun& job : jobs)
        costed.emplace_back(expected_cost(job.scene, runs), std::move(job));
    std::stable_sort(costed.begin(), costed.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    jobs.clear();
    for (auto& [cost, job] : costed)
        jobs.push_back(std::move(job));
}

// Only this run's points count: the campaign may hold others, from an --only run or from
// an earlier version of its spec.
Work work_to_do(Store& store, const CampaignSpec& spec, const std::vector<Job>& jobs,
                const std::string& version, const RunOptions& options,
                const fs::path& work_directory) {
    std::map<std::string, const Job*> by_id;
    for (const Job& job : jobs)
        by_id[job.id] = &job;
    Work work;
    for (const JobRow& row : store.jobs(spec.name, version)) {
        if (!by_id.count(row.id)) continue;
        if (!needs_run(row, options)) {
            (failed(row) ? work.failed_before : work.cached) += 1;
            work.stale += row.stale;
        } else if (in_slurm(row)) {
            work.in_slurm.push_back({row.id, *row.slurm_job_id, row.status == JobStatus::running});
        } else {
            // A stale or damaged result's run directory, or a failed job's (a run that ended, or
            // one whose result the ingest refused), would be taken for a finished run: rerun
            // afresh. An unfinished job's run directory is kept: a finished run there is
            // ingested.
            if (row.status != JobStatus::pending && row.status != JobStatus::running)
                fs::remove_all(run_directory_of(work_directory, row.id));
            work.damaged += row.damaged;
            work.to_run.push_back({row.id, by_id.at(row.id)->scene});
        }
    }
    order_longest_first(store, work.to_run);
    return work;
}

// Ingests a finished job, or records why it failed; false when it failed.
bool record_outcome(Store& store, const std::string& version, const JobOutcome& outcome) {
    if (outcome.status != "done") {
        store.mark_failed(outcome.id, parse_job_status(outcome.status), outcome.error,
                          outcome.wall_time_s);
        return false;
    }
    try {
        store.ingest(outcome.id, outcome.run_directory, version, outcome.wall_time_s);
        return true;
    } catch (const std::exception& error) {
        store.mark_failed(outcome.id, JobStatus::failed,
                          std::string("ingest failed: ") + error.what(), outcome.wall_time_s);
        return false;
    }
}

void check_backend_flags(const RunOptions& options) {
    const SlurmResources& flags = options.slurm;
    const bool given =
        !flags.partition.empty() || !flags.time.empty() || !flags.mem_per_cpu.empty();
    if (given && options.backend != "slurm")
        throw SpecError("--partition, --time and --mem-per-cpu need --backend slurm");
    validate_flags(flags);
}

// The local backend cannot see into Slurm's queue: a job there may still run, so running it
// here as well could record it twice.
void refuse_jobs_in_slurm(const Work& work, const CampaignSpec& spec, const RunOptions& options) {
    if (work.in_slurm.empty()) return;
    std::string tasks;
    for (const SlurmTask& task : work.in_slurm)
        tasks += (tasks.empty() ? "" : ", ") + task.task_id;
    throw std::runtime_error("campaign " + spec.name + ": " + std::to_string(work.in_slurm.size()) +
                             " jobs are queued or running as Slurm tasks (" + tasks +
                             "); the local backend would run them twice. `campaign run " +
                             options.spec +
                             " --backend slurm` reattaches to them and records how they end");
}

// A storage failure stops the campaign, not one job: the jobs it left unfinished are pending
// again, so that the same command runs them once there is space or permission.
void run_locally(Store& store, const Work& work, const RunnerOptions& runner,
                 CampaignProgress& progress,
                 const std::function<void(const JobOutcome&)>& finished) {
    const std::string host = host_name();
    try {
        run_jobs(
            work.to_run, runner,
            [&](const std::string& id) {
                store.mark_running(id, host, static_cast<double>(std::time(nullptr)));
                progress.started();
            },
            finished);
    } catch (const StorageError& error) {
        store.requeue_running();
        throw StorageError(std::string(error.what()) +
                           "\nthe campaign stopped; its unfinished jobs are pending: run it "
                           "again once the job directories can be written");
    }
}

SlurmOptions slurm_options(const CommonOptions& common, const RunOptions& options,
                           const CampaignSpec& spec, const fs::path& solver,
                           const fs::path& work_directory) {
    SlurmOptions cluster;
    cluster.resources = merge(spec.slurm, options.slurm);
    cluster.campaign = spec.name;
    cluster.job_name = slurm_job_name(spec.name, common.database);
    cluster.solver = solver;
    cluster.work_directory = work_directory;
    cluster.poll_seconds = options.poll_seconds;
    return cluster;
}

// "12_3" -> "12".
std::string array_of(const std::string& task_id) {
    return task_id.substr(0, task_id.find('_'));
}

std::string arrays_of(const std::vector<SlurmTask>& tasks) {
    std::set<std::string> arrays;
    for (const SlurmTask& task : tasks)
        arrays.insert(array_of(task.task_id));
    std::string text;
    for (const std::string& array : arrays)
        text += (text.empty() ? "" : ", ") + array;
    return text;
}

void run_on_cluster(Store& store, const Work& work, const SlurmOptions& cluster,
                    CampaignProgress& progress,
                    const std::function<void(const JobOutcome&)>& finished) {
    if (!work.in_slurm.empty())
        progress.note("reattached to " + std::to_string(work.in_slurm.size()) +
                      " jobs queued or running in Slurm array " + arrays_of(work.in_slurm));
    for (const SlurmTask& task : work.in_slurm)
        if (task.running) progress.started();
    SlurmEvents events;
    events.submitted = [&](const std::vector<SlurmTask>& tasks) {
        std::vector<std::pair<std::string, std::string>> job_and_task;
        for (const SlurmTask& task : tasks)
            job_and_task.emplace_back(task.job_id, task.task_id);
        store.mark_submitted(job_and_task);
        progress.note("submitted " + std::to_string(tasks.size()) + " jobs as Slurm array " +
                      arrays_of(tasks) + " (" + cluster.job_name + ")");
    };
    events.started = [&](const SlurmTask& task, const std::string& node, double started_at) {
        store.mark_running(task.job_id, node, started_at, task.task_id);
        progress.started();
    };
    events.finished = finished;
    run_on_slurm(work.to_run, work.in_slurm, cluster, events);
}

// The campaign, its points and their links in the database: new points are pending.
void add_points(Store& store, const CampaignSpec& spec, const std::vector<Job>& jobs) {
    store.add_campaign(spec.name, spec.document.dump());
    std::vector<JobRow> rows;
    for (const Job& job : jobs) {
        JobRow row;
        row.id = job.id;
        row.scene_json = job.scene.dump();
        row.coordinates_json = job.coordinates.dump();
        rows.push_back(row);
    }
    store.add_jobs(spec.name, rows);
}

// Read-only: a plan changes nothing, not even by creating the database.
int show_plan(const CommonOptions& common, const RunOptions& options, const CampaignSpec& spec,
              const std::vector<Job>& jobs, const std::string& version, int parallel) {
    std::vector<JobRow> known;
    std::vector<RecordedRun> runs;
    if (fs::exists(common.database)) {
        Store store = Store::open_read_only(common.database);
        std::vector<std::string> ids;
        for (const Job& job : jobs)
            ids.push_back(job.id);
        known = store.known_jobs(ids, version);
        runs = recorded_runs(store);
    }
    print_plan(std::cout, {spec, jobs, known, runs, options, version, common.database, parallel});
    return 0;
}

// The first line of an error, shortened: the summary names each failure, the database keeps
// the whole text.
std::string first_line(const std::optional<std::string>& text) {
    std::string line = text ? text->substr(0, text->find('\n')) : "no error recorded";
    return line.size() > 160 ? line.substr(0, 157) + "..." : line;
}

// Every point of this run that is failed or timed out now, from this run or an earlier one,
// named on stderr (also with --quiet: they are why the exit code is 1). True when there are
// any.
bool report_failures(Store& store, const CampaignSpec& spec, const std::vector<Job>& jobs,
                     const std::string& version, const RunOptions& options) {
    std::set<std::string> points;
    for (const Job& job : jobs)
        points.insert(job.id);
    std::vector<JobRow> failures;
    for (const JobRow& row : store.jobs(spec.name, version))
        if (points.contains(row.id) && failed(row)) failures.push_back(row);
    if (failures.empty()) return false;
    std::fprintf(stderr,
                 "%s: %zu %s failed or timed out (`campaign run %s --retry-failed` runs them "
                 "again; `campaign query` shows jobs.error_text in full):\n",
                 spec.name.c_str(), failures.size(), failures.size() == 1 ? "job" : "jobs",
                 options.spec.c_str());
    for (const JobRow& row : failures)
        std::fprintf(stderr, "  %s %s %s: %s\n", std::string(to_string(row.status)).c_str(),
                     row.id.c_str(), row.coordinates_json.c_str(),
                     first_line(row.error_text).c_str());
    return true;
}

} // namespace

int run_campaign(const CommonOptions& common, const RunOptions& options) {
    check_backend_flags(options);
    const CampaignSpec spec = load_campaign(find_campaign_file(options.spec));
    std::vector<Job> jobs = restrict_jobs(spec, expand_jobs(spec), options.only);
    if (options.backend != "slurm") jobs = without_slurm_only(spec, std::move(jobs), options);
    const fs::path solver = fs::absolute(solver_of(common));
    const std::string version = solver_version(solver);
    const int local_jobs = options.jobs > 0 ? options.jobs : spec.jobs;
    if (options.dry_run) // a cluster may run every task at once
        return show_plan(common, options, spec, jobs, version,
                         options.backend == "slurm" ? static_cast<int>(jobs.size()) : local_jobs);
    Store store = Store::open(common.database);
    const ManagerLock lock(store, spec.name);
    const fs::path work_directory = work_directory_of(common.database);
    const WorkDirectoryLock work_lock(work_directory, common.database);
    add_points(store, spec, jobs);
    store.requeue_running();

    const Work work = work_to_do(store, spec, jobs, version, options, work_directory);
    const bool slurm = options.backend == "slurm";
    if (!slurm) refuse_jobs_in_slurm(work, spec, options);
    // For the ETA: a cluster may run every task at once.
    const int parallel =
        slurm ? static_cast<int>(work.to_run.size() + work.in_slurm.size()) : local_jobs;
    CampaignProgress progress(spec.name, jobs.size(), work.cached, work.stale, parallel,
                              !options.quiet);
    progress.failed_before(work.failed_before);
    if (work.damaged > 0)
        progress.note("rerunning " + std::to_string(work.damaged) +
                      " jobs whose files `campaign verify` found damaged");
    const auto finished = [&](const JobOutcome& outcome) {
        progress.finished(record_outcome(store, version, outcome), outcome.wall_time_s);
    };
    if (slurm) {
        const SlurmOptions cluster = slurm_options(common, options, spec, solver, work_directory);
        run_on_cluster(store, work, cluster, progress, finished);
    } else {
        RunnerOptions runner;
        runner.solver = solver;
        runner.work_directory = work_directory;
        runner.jobs = local_jobs;
        runner.timeout_s = spec.timeout_s;
        runner.memory_limit_mb = spec.memory_limit_mb;
        run_locally(store, work, runner, progress, finished);
    }
    if (!options.quiet) std::fprintf(stderr, "\n%s\n", progress.summary().c_str());
    return report_failures(store, spec, jobs, version, options) ? 1 : 0;
}

} // namespace remora::campaign
