#include "remora_campaign/commands.hpp"

#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/progress.hpp"
#include "remora_campaign/runner.hpp"
#include "remora_campaign/store.hpp"
#include "remora_campaign/tables.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <unistd.h>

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
    const std::string command = "'" + solver.string() + "' --version";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot run " + command);
    std::array<char, 256> buffer{};
    std::string version;
    while (fgets(buffer.data(), buffer.size(), pipe))
        version += buffer.data();
    if (pclose(pipe) != 0 || version.empty()) throw std::runtime_error(command + " failed");
    while (!version.empty() && (version.back() == '\n' || version.back() == ' '))
        version.pop_back();
    return version;
}

std::string host_name() {
    std::array<char, 256> name{};
    gethostname(name.data(), name.size() - 1);
    return name.data();
}

// Which jobs to run now: pending and unfinished ones always, failed ones with
// --retry-failed, stale results with --rerun-stale.
bool needs_run(const JobRow& row, const RunOptions& options) {
    switch (row.status) {
    case JobStatus::pending:
    case JobStatus::running:
        return true;
    case JobStatus::failed:
    case JobStatus::timed_out:
        return options.retry_failed;
    case JobStatus::done:
        return row.stale && options.rerun_stale;
    }
    return true;
}

std::string cell_text(const nlohmann::json& value) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_null()) return "";
    return value.dump();
}

void print_rows(const nlohmann::json& rows, const std::string& format) {
    if (format == "json") {
        std::cout << rows.dump(2) << '\n';
        return;
    }
    if (rows.empty()) return;
    std::vector<std::string> columns;
    for (const auto& [name, value] : rows.front().items())
        columns.push_back(name);
    const char separator = format == "csv" ? ',' : '\t';
    for (std::size_t c = 0; c < columns.size(); ++c)
        std::cout << (c ? std::string(1, separator) : "") << columns[c];
    std::cout << '\n';
    for (const auto& row : rows) {
        for (std::size_t c = 0; c < columns.size(); ++c)
            std::cout << (c ? std::string(1, separator) : "") << cell_text(row.at(columns[c]));
        std::cout << '\n';
    }
}

std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text)
        out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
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

} // namespace

int run_campaign(const CommonOptions& common, const RunOptions& options) {
    const CampaignSpec spec = load_campaign(find_campaign_file(options.spec));
    const std::vector<Job> jobs = restrict_jobs(spec, expand_jobs(spec), options.only);
    const fs::path solver = solver_of(common);
    const std::string version = solver_version(solver);
    Store store = Store::open(common.database);
    const ManagerLock lock(store, spec.name);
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
    store.requeue_running();

    std::map<std::string, const Job*> by_id;
    for (const Job& job : jobs)
        by_id[job.id] = &job;
    std::vector<JobToRun> to_run;
    const fs::path work_directory = fs::absolute(common.database).parent_path() / "runs";
    std::size_t cached = 0, stale = 0;
    for (const JobRow& row : store.jobs(spec.name, version)) {
        if (needs_run(row, options)) {
            // A stale result's run directory would be taken for a finished run: rerun afresh.
            if (row.status == JobStatus::done)
                fs::remove_all(run_directory_of(work_directory, row.id));
            to_run.push_back({row.id, by_id.at(row.id)->scene});
        } else {
            ++cached;
            stale += row.stale;
        }
    }
    RunnerOptions runner;
    runner.solver = solver;
    runner.work_directory = work_directory;
    runner.jobs = options.jobs > 0 ? options.jobs : spec.jobs;
    runner.timeout_s = spec.timeout_s;
    CampaignProgress progress(spec.name, jobs.size(), cached, stale, runner.jobs, !options.quiet);
    std::size_t failures = 0;
    const std::string host = host_name();
    run_jobs(
        to_run, runner,
        [&](const std::string& id) {
            store.mark_running(id, host, static_cast<double>(std::time(nullptr)));
            progress.started();
        },
        [&](const JobOutcome& outcome) {
            bool ok = outcome.status == "done";
            if (ok) {
                try {
                    store.ingest(outcome.id, outcome.run_directory, version, outcome.wall_time_s);
                } catch (const std::exception& error) {
                    ok = false;
                    store.mark_failed(outcome.id, JobStatus::failed,
                                      std::string("ingest failed: ") + error.what(),
                                      outcome.wall_time_s);
                }
            } else {
                store.mark_failed(outcome.id, parse_job_status(outcome.status), outcome.error,
                                  outcome.wall_time_s);
            }
            failures += !ok;
            progress.finished(ok, outcome.wall_time_s);
        });
    if (!options.quiet) std::fprintf(stderr, "\n%s\n", progress.summary().c_str());
    return failures == 0 ? 0 : 1;
}

int show_status(const CommonOptions& common, const std::string& campaign) {
    Store store = Store::open_read_only(common.database);
    std::string sql =
        "SELECT c.campaign, j.status, COUNT(*) AS jobs FROM campaign_jobs c JOIN jobs j ON "
        "j.id = c.job_id";
    if (!campaign.empty()) sql += " WHERE c.campaign = " + quoted(campaign);
    sql += " GROUP BY c.campaign, j.status ORDER BY c.campaign, j.status";
    print_rows(store.query(sql), "table");
    return 0;
}

int run_query(const CommonOptions& common, const QueryOptions& options) {
    Store store = Store::open_read_only(common.database);
    std::string sql = options.sql;
    if (sql.empty()) {
        sql = "SELECT c.campaign, j.id, c.coordinates_json AS coordinates, r.* FROM results r "
              "JOIN jobs j ON j.id = r.job_id JOIN campaign_jobs c ON c.job_id = j.id";
        for (std::size_t k = 0; k < options.where.size(); ++k) {
            const auto equals = options.where[k].find('=');
            if (equals == std::string::npos)
                throw SpecError("--where " + options.where[k] + ": expected KEY=VALUE");
            const std::string key = options.where[k].substr(0, equals);
            const std::string value = options.where[k].substr(equals + 1);
            // Coordinates are stored as JSON: compare as text, so that 1 and "1" both match.
            sql += (k ? " AND " : " WHERE ") +
                   std::string("CAST(json_extract(c.coordinates_json, ") + quoted("$." + key) +
                   ") AS TEXT) = " + quoted(value);
        }
    }
    print_rows(store.query(sql), options.format);
    return 0;
}

int write_table(const CommonOptions& common, const TableOptions& options) {
    const CampaignSpec spec = load_campaign(find_campaign_file(options.spec));
    if (!spec.table) throw SpecError(spec.file.string() + ": has no table section");
    Store store = Store::open_read_only(common.database);
    const nlohmann::json rows = store.query(
        "SELECT c.coordinates_json, r.* FROM results r JOIN jobs j ON j.id = r.job_id JOIN "
        "campaign_jobs c ON c.job_id = j.id WHERE c.campaign = " +
        quoted(spec.name));
    std::vector<ResultRow> results;
    for (const auto& row : rows)
        results.push_back(
            {nlohmann::json::parse(row.at("coordinates_json").get<std::string>()), row});
    std::ifstream paper(spec.table->paper);
    if (!paper) throw SpecError(spec.table->paper.string() + ": cannot open the paper's table");
    std::ostringstream paper_text;
    paper_text << paper.rdbuf();
    const std::string csv = comparison_csv(*spec.table, paper_text.str(), results);
    if (options.csv.empty()) {
        std::cout << csv;
        return 0;
    }
    if (options.csv.has_parent_path()) fs::create_directories(options.csv.parent_path());
    const fs::path partial = options.csv.string() + ".partial";
    std::ofstream(partial) << csv;
    fs::rename(partial, options.csv);
    std::cerr << "wrote " << options.csv << '\n';
    return 0;
}

int export_job(const CommonOptions& common, const std::string& job_id) {
    Store store = Store::open_read_only(common.database);
    const nlohmann::json rows =
        store.query("SELECT scene_json FROM jobs WHERE id = " + quoted(job_id));
    if (rows.empty()) throw SpecError(job_id + ": no such job in " + common.database.string());
    std::cout << nlohmann::json::parse(rows.front().at("scene_json").get<std::string>()).dump(2)
              << '\n';
    return 0;
}

} // namespace remora::campaign
