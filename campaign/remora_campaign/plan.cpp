#include "remora_campaign/plan.hpp"

#include "remora_campaign/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace remora::campaign {

namespace {

std::size_t differing_fields(const nlohmann::json& a, const nlohmann::json& b) {
    std::size_t count = 0;
    for (const auto& [pointer, value] : a.items())
        count += !b.contains(pointer) || b.at(pointer) != value;
    for (const auto& [pointer, value] : b.items())
        count += !a.contains(pointer);
    return count;
}

// The scene's particle counts added up: every numeric field named "particles" (a drag scene's
// medium and clump). Zero when it names none (a lattice of regions).
double named_particles(const nlohmann::json& flat_scene) {
    double total = 0.0;
    for (const auto& [pointer, value] : flat_scene.items())
        if (pointer.ends_with("/particles") && value.is_number()) total += value.get<double>();
    return total;
}

std::optional<double> number_at(const nlohmann::json& flat_scene, const std::string& pointer) {
    if (!flat_scene.contains(pointer) || !flat_scene.at(pointer).is_number()) return std::nullopt;
    return flat_scene.at(pointer).get<double>();
}

// The job's over the recorded run's, where both are known and positive; else 1.
double ratio(std::optional<double> job, std::optional<double> recorded) {
    return job && recorded && *job > 0 && *recorded > 0 ? *job / *recorded : 1.0;
}

const RecordedRun& nearest_run(const nlohmann::json& flat_scene,
                               const std::vector<RecordedRun>& runs, std::size_t& differences) {
    const RecordedRun* nearest = &runs.front();
    differences = std::numeric_limits<std::size_t>::max();
    for (const RecordedRun& run : runs)
        if (const std::size_t count = differing_fields(flat_scene, run.flat_scene);
            count < differences) {
            differences = count;
            nearest = &run;
        }
    return *nearest;
}

std::string factor_text(const std::string& name, double factor) {
    if (factor == 1.0) return "";
    char text[64];
    std::snprintf(text, sizeof text, "; %s x%.3g", name.c_str(), factor);
    return text;
}

// Sub-second jobs say so rather than "0s".
std::string estimate_text(double seconds) {
    return seconds < 1.0 ? "<1s" : duration_text(seconds);
}

std::string cell_of(const nlohmann::json& value) {
    return value.is_string() ? value.get<std::string>() : value.dump();
}

// Columns padded to their widest cell, two spaces apart.
void print_aligned(std::ostream& out, const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> widths;
    for (const auto& row : rows)
        for (std::size_t column = 0; column < row.size(); ++column) {
            widths.resize(std::max(widths.size(), row.size()));
            widths[column] = std::max(widths[column], row[column].size());
        }
    for (const auto& row : rows) {
        std::string line;
        for (std::size_t column = 0; column < row.size(); ++column)
            line += row[column] + std::string(widths[column] - row[column].size() + 2, ' ');
        out << line.substr(0, line.find_last_not_of(' ') + 1) << '\n';
    }
}

struct PlannedJob {
    const Job* job;
    std::string state;
    bool runs;
    std::optional<CostEstimate> cost;
};

std::vector<PlannedJob> planned_jobs(const PlanInput& input) {
    std::map<std::string, const JobRow*> known;
    for (const JobRow& row : input.known)
        known[row.id] = &row;
    std::vector<PlannedJob> planned;
    for (const Job& job : input.jobs) {
        const auto row = known.find(job.id);
        const JobRow unknown{job.id, "", "", JobStatus::pending, {}, false, {}, false, {}};
        const JobRow& state = row == known.end() ? unknown : *row->second;
        const bool runs = needs_run(state, input.options) && !in_slurm(state);
        planned.push_back({&job, state_of(state), runs,
                           runs ? estimate_cost(job.scene, input.runs) : std::nullopt});
    }
    return planned;
}

void print_jobs(std::ostream& out, const PlanInput& input, const std::vector<PlannedJob>& jobs) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> header = {"state", "run", "job id"};
    for (const Axis& axis : input.spec.axes)
        header.push_back(axis.name);
    header.insert(header.end(), {"estimate", "estimated from"});
    rows.push_back(header);
    for (const PlannedJob& planned : jobs) {
        std::vector<std::string> row = {planned.state, planned.runs ? "run" : "-", planned.job->id};
        for (const Axis& axis : input.spec.axes)
            row.push_back(planned.job->coordinates.contains(axis.name)
                              ? cell_of(planned.job->coordinates.at(axis.name))
                              : "");
        row.push_back(planned.cost ? estimate_text(planned.cost->seconds) : "");
        row.push_back(planned.cost ? planned.cost->basis : "");
        rows.push_back(row);
    }
    print_aligned(out, rows);
}

void print_counts(std::ostream& out, const std::vector<PlannedJob>& jobs) {
    std::map<std::string, std::size_t> by_state, running_by_state;
    for (const PlannedJob& planned : jobs) {
        ++by_state[planned.state];
        running_by_state[planned.state] += planned.runs;
    }
    std::string counts, running;
    std::size_t will_run = 0;
    for (const auto& [state, count] : by_state) {
        counts += (counts.empty() ? "" : ", ") + std::to_string(count) + " " + state;
        if (running_by_state[state] == 0) continue;
        running +=
            (running.empty() ? "" : ", ") + std::to_string(running_by_state[state]) + " " + state;
        will_run += running_by_state[state];
    }
    out << jobs.size() << " jobs: " << counts << '\n';
    out << "campaign run would start " << will_run << (will_run ? " (" + running + ")" : "")
        << "; --retry-failed also reruns failed and timed-out jobs, --rerun-stale stale ones\n";
}

void print_cost(std::ostream& out, const PlanInput& input, const std::vector<PlannedJob>& jobs) {
    double seconds = 0.0;
    std::size_t estimated = 0, runs = 0;
    for (const PlannedJob& planned : jobs) {
        runs += planned.runs;
        if (!planned.cost) continue;
        seconds += planned.cost->seconds;
        ++estimated;
    }
    if (runs == 0) return;
    if (estimated == 0) {
        out << "estimated cost: unknown, " << input.database.string()
            << " holds no finished run to compare with\n";
        return;
    }
    out << "estimated cost: " << estimate_text(seconds) << " of solver time, about "
        << estimate_text(seconds /
                         static_cast<double>(std::clamp<std::size_t>(
                             runs, 1, static_cast<std::size_t>(std::max(input.parallel, 1)))))
        << " at " << input.parallel << " jobs at a time\n"
        << "  (each job: the nearest finished run in the database, the one whose scene differs in "
           "the fewest fields: its time per particle per step x this job's particles x its "
           "expected steps, the particles scaled by the scene's particle counts and the steps "
           "by its t_end, capped at max_steps)\n";
}

} // namespace

bool needs_run(const JobRow& row, const RunOptions& options) {
    switch (row.status) {
    case JobStatus::pending:
    case JobStatus::running:
        return true;
    case JobStatus::failed:
    case JobStatus::timed_out:
        return options.retry_failed;
    case JobStatus::done:
        return row.damaged || (row.stale && options.rerun_stale);
    }
    return true;
}

bool in_slurm(const JobRow& row) {
    return row.slurm_job_id &&
           (row.status == JobStatus::pending || row.status == JobStatus::running);
}

std::string state_of(const JobRow& row) {
    switch (row.status) {
    case JobStatus::pending:
        return row.slurm_job_id ? "queued" : "missing";
    case JobStatus::running:
        return "running";
    case JobStatus::failed:
    case JobStatus::timed_out:
        return std::string(to_string(row.status));
    case JobStatus::done:
        return row.damaged ? "damaged" : row.stale ? "stale" : "cached";
    }
    return "missing";
}

std::vector<RecordedRun> recorded_runs(Store& store) {
    const QueryResult rows =
        store.query("SELECT r.job_id, j.scene_json, r.wall_time_s, r.particles, r.steps FROM "
                    "results r JOIN jobs j ON j.id = r.job_id ORDER BY r.rowid DESC");
    std::vector<RecordedRun> runs;
    for (std::size_t row = 0; row < rows.rows.size(); ++row) {
        const auto number = [&](std::string_view name) {
            const nlohmann::json& value = rows.at(row, name);
            return value.is_number() ? value.get<double>() : 0.0;
        };
        runs.push_back(
            {rows.at(row, "job_id").get<std::string>(),
             nlohmann::json::parse(rows.at(row, "scene_json").get<std::string>()).flatten(),
             number("wall_time_s"), number("particles"), number("steps")});
    }
    return runs;
}

std::optional<CostEstimate> estimate_cost(const nlohmann::json& scene,
                                          const std::vector<RecordedRun>& runs) {
    if (runs.empty()) return std::nullopt;
    const nlohmann::json flat = scene.flatten();
    std::size_t differences = 0;
    const RecordedRun& nearest = nearest_run(flat, runs, differences);
    const double particle_factor =
        ratio(named_particles(flat), named_particles(nearest.flat_scene));
    // A drag run's step is set by its clump, at the h floor: the steps go as 1/h_min.
    double steps =
        nearest.steps *
        ratio(number_at(flat, "/integrator/t_end"),
              number_at(nearest.flat_scene, "/integrator/t_end")) *
        ratio(number_at(nearest.flat_scene, "/sph/h_min"), number_at(flat, "/sph/h_min"));
    if (const auto cap = number_at(flat, "/integrator/max_steps")) steps = std::min(steps, *cap);
    const double step_factor = nearest.steps > 0 ? steps / nearest.steps : 1.0;
    return CostEstimate{
        nearest.wall_time_s * particle_factor * step_factor,
        "like job " + nearest.job_id.substr(0, 12) + " (" + std::to_string(differences) +
            (differences == 1 ? " scene field differs" : " scene fields differ") +
            factor_text("particles", particle_factor) + factor_text("steps", step_factor) + ")"};
}

double expected_cost(const nlohmann::json& scene, const std::vector<RecordedRun>& runs) {
    if (const auto estimate = estimate_cost(scene, runs)) return estimate->seconds;
    const nlohmann::json flat = scene.flatten();
    return std::pow(named_particles(flat), 4.0 / 3.0) *
           number_at(flat, "/integrator/t_end").value_or(1.0);
}

void print_plan(std::ostream& out, const PlanInput& input) {
    out << "plan for campaign " << input.spec.name << " (" << input.spec.file.string()
        << ") with solver " << input.solver_version << ", database " << input.database.string()
        << '\n';
    const std::vector<PlannedJob> jobs = planned_jobs(input);
    print_jobs(out, input, jobs);
    print_counts(out, jobs);
    print_cost(out, input, jobs);
}

} // namespace remora::campaign
