#include "remora_campaign/store.hpp"

#include "remora_campaign/run_record.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace remora::campaign {

namespace {

// SQLite's own clock, so that every timestamp in the file has one format and one source.
constexpr std::string_view now_sql = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

constexpr std::array<std::string_view, 5> status_names{"pending", "running", "done", "failed",
                                                       "timed_out"};

constexpr std::array<std::string_view, 6> tables{"campaigns", "jobs",   "campaign_jobs",
                                                 "results",   "series", "manager_lock"};

constexpr std::array<ResultColumn, 21> columns_from_result{{
    {"particles", "/particles", ColumnKind::integer},
    {"steps", "/steps", ColumnKind::integer},
    {"wall_time_s", "/wall_time_s", ColumnKind::real},
    {"ns_per_particle_update", "/ns_per_particle_update", ColumnKind::real},
    {"mach", "/drag/mach", ColumnKind::real},
    {"estimator", "/drag/estimator", ColumnKind::text},
    {"r_eff", "/drag/r_eff", ColumnKind::real},
    {"r_eff_over_h_clump", "/drag/r_eff_over_h_clump", ColumnKind::real},
    {"r_eff_over_h_hot", "/drag/r_eff_over_h_hot", ColumnKind::real},
    {"r_eff_over_h_ij", "/drag/r_eff_over_h_ij", ColumnKind::real},
    {"h_clump", "/drag/h_clump", ColumnKind::real},
    {"h_hot", "/drag/h_hot", ColumnKind::real},
    {"h_ij", "/drag/h_ij", ColumnKind::real},
    {"fit_r_eff", "/drag/fit/r_eff", ColumnKind::real},
    {"fit_physical", "/drag/fit/physical", ColumnKind::boolean},
    {"early_radius", "/drag/early_radius", ColumnKind::real},
    {"force_mean", "/drag/force/mean", ColumnKind::real},
    {"force_error", "/drag/force/standard_error", ColumnKind::real},
    {"remoras_max", "/drag/remoras/max", ColumnKind::integer},
    {"energy_drift", "/conservation/energy_relative_drift", ColumnKind::real},
    {"momentum_change", "/conservation/momentum_relative_change", ColumnKind::real},
}};

// Parameters 1 to 4, then one per column taken from result.json. A replaced result loses
// the damage recorded for the one before.
constexpr int first_result_column_parameter = 5;

std::string insert_result_sql() {
    std::string names = "job_id, solver_version, result_json, manifest";
    std::string values = "?1, ?2, ?3, ?4";
    for (std::size_t index = 0; index < columns_from_result.size(); ++index) {
        names += ", " + std::string(columns_from_result[index].name);
        values += ", ?" + std::to_string(index + first_result_column_parameter);
    }
    return "INSERT OR REPLACE INTO results (" + names + ") VALUES (" + values + ")";
}

// Exactly representable in SQLite's 64-bit INTEGER: a signed or small enough unsigned integer,
// or a float with an integral value in range (2^63 itself is not).
bool fits_integer_column(const nlohmann::json& value) {
    constexpr double limit = 9223372036854775808.0;
    if (value.is_number_unsigned())
        return value.get<std::uint64_t>() <=
               static_cast<std::uint64_t>(std::numeric_limits<long long>::max());
    if (value.is_number_integer()) return true;
    const double number = value.get<double>();
    return std::trunc(number) == number && number >= -limit && number < limit;
}

// What a column of this kind needs, when the value is not that; nothing when it fits.
std::optional<std::string_view> unfit_for(ColumnKind kind, const nlohmann::json& value) {
    switch (kind) {
    case ColumnKind::integer:
        if (value.is_number() && fits_integer_column(value)) return std::nullopt;
        return "an integer that fits in 64 bits";
    case ColumnKind::real:
        if (value.is_number()) return std::nullopt;
        return "a number";
    case ColumnKind::text:
        if (value.is_string()) return std::nullopt;
        return "a string";
    default:
        if (value.is_boolean()) return std::nullopt;
        return "true or false";
    }
}

// Found by fuzz/result_ingest_fuzzer: the result schema leaves most drag fields untyped, and a
// string, an object or an integer beyond 2^63 was stored as it came (text in a REAL column, a
// wrapped negative count), a wrong number the tables would then read.
void bind_column(sqlite::Statement& statement, int index, const nlohmann::json& value,
                 const ResultColumn& column) {
    if (value.is_null()) {
        statement.bind_null(index);
        return;
    }
    if (const auto needed = unfit_for(column.kind, value)) {
        std::string shown = value.dump();
        if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
        throw std::runtime_error("result.json: " + std::string(column.pointer) + " is " + shown +
                                 ", not " + std::string(*needed) + " (results column " +
                                 std::string(column.name) + ")");
    }
    if (column.kind == ColumnKind::text)
        statement.bind(index, value.get<std::string>());
    else if (column.kind == ColumnKind::real)
        statement.bind(index, value.get<double>());
    else if (value.is_boolean())
        statement.bind(index, value.get<bool>());
    else
        statement.bind(index, value.is_number_float() ? static_cast<long long>(value.get<double>())
                                                      : value.get<long long>());
}

const nlohmann::json& value_at(const nlohmann::json& document, std::string_view pointer) {
    static const nlohmann::json absent;
    const nlohmann::json::json_pointer location{std::string(pointer)};
    return document.contains(location) ? document.at(location) : absent;
}

nlohmann::json column_value(const sqlite::Statement& statement, int column) {
    switch (statement.column_type(column)) {
    case SQLITE_INTEGER:
        return statement.column_integer(column);
    case SQLITE_FLOAT:
        return statement.column_real(column);
    case SQLITE_NULL:
        return nullptr;
    default:
        return statement.column_text(column);
    }
}

// The columns job_row_of reads, from jobs j and results r.
std::string job_row_columns(std::string_view coordinates, bool records_damage) {
    return "j.id, j.scene_json, " + std::string(coordinates) +
           ", j.status, r.solver_version, j.slurm_job_id, " +
           (records_damage ? "r.damage IS NOT NULL" : "0") + ", j.error_text";
}

JobRow job_row_of(const sqlite::Statement& statement, const std::string& current_solver_version) {
    JobRow row{statement.column_text(0),          statement.column_text(1),
               statement.column_text(2),          parse_job_status(statement.column_text(3)),
               statement.column_optional_text(4), false,
               statement.column_optional_text(5), statement.column_integer(6) != 0,
               statement.column_optional_text(7)};
    row.stale = row.result_solver_version && *row.result_solver_version != current_solver_version;
    return row;
}

void require_job(sqlite::Database& database, const std::string& job_id) {
    auto statement = database.prepare("SELECT 1 FROM jobs WHERE id = ?1");
    if (!statement.bind_all(job_id).step())
        throw std::runtime_error("unknown job " + job_id + " in " + database.file().string());
}

// Replaces an older result of the same job: the newest run is the one that counts.
void write_result(sqlite::Database& database, const std::string& job_id, const RunRecord& record) {
    auto insert = database.prepare(insert_result_sql());
    insert.bind_all(job_id, record.result.at("solver_version").get<std::string>(),
                    record.result_text, record.manifest);
    for (std::size_t index = 0; index < columns_from_result.size(); ++index)
        bind_column(insert, static_cast<int>(index + first_result_column_parameter),
                    value_at(record.result, columns_from_result[index].pointer),
                    columns_from_result[index]);
    insert.run();
}

void write_series(sqlite::Database& database, const std::string& job_id,
                  const std::vector<SeriesSample>& series) {
    database.prepare("DELETE FROM series WHERE job_id = ?1").bind_all(job_id).run();
    auto insert = database.prepare("INSERT INTO series (job_id, sample, time, speed, x, "
                                   "relative_vx, forcing_fx, remoras) "
                                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    for (std::size_t index = 0; index < series.size(); ++index) {
        const SeriesSample& row = series[index];
        insert.bind_all(job_id, index, row.time, row.speed, row.x, row.relative_vx, row.forcing_fx,
                        row.remoras);
        insert.run();
        insert.reset();
    }
}

// Without a measured wall time, the job ran from its start to now, or failing that (no start,
// or a start "after" now: the system clock was set back) for as long as the solver says it did.
void mark_done(sqlite::Database& database, const std::string& job_id, const nlohmann::json& result,
               std::optional<double> wall_time_s) {
    database
        .prepare("UPDATE jobs SET status = 'done', solver_version = ?2, error_text = NULL, "
                 "finished_at = " +
                 std::string(now_sql) +
                 ", wall_time_s = COALESCE(?3, CASE WHEN julianday('now') >= julianday(started_at)"
                 " THEN (julianday('now') - julianday(started_at)) * 86400.0 END, ?4) "
                 "WHERE id = ?1")
        .bind_all(job_id, result.at("solver_version").get<std::string>(), wall_time_s,
                  result.at("wall_time_s").get<double>())
        .run();
}

} // namespace

std::span<const ResultColumn> result_columns() {
    return columns_from_result;
}

std::string_view to_string(JobStatus status) {
    return status_names[static_cast<std::size_t>(status)];
}

JobStatus parse_job_status(std::string_view text) {
    for (std::size_t index = 0; index < status_names.size(); ++index)
        if (status_names[index] == text) return static_cast<JobStatus>(index);
    throw std::invalid_argument("unknown job status '" + std::string(text) + "'");
}

void Store::add_campaign(const std::string& name, const std::string& spec_json) {
    // A campaign run again with an edited spec keeps its creation time and its jobs.
    database_
        .prepare("INSERT INTO campaigns (name, spec_json, created_at) VALUES (?1, ?2, " +
                 std::string(now_sql) +
                 ") ON CONFLICT (name) DO UPDATE SET spec_json = excluded.spec_json")
        .bind_all(name, spec_json)
        .run();
}

void Store::add_jobs(const std::string& campaign, const std::vector<JobRow>& jobs) {
    sqlite::Transaction transaction(database_);
    auto known = database_.prepare("SELECT 1 FROM campaigns WHERE name = ?1");
    if (!known.bind_all(campaign).step())
        throw std::runtime_error("unknown campaign '" + campaign + "' in " + file().string());
    auto insert_job =
        database_.prepare("INSERT OR IGNORE INTO jobs (id, scene_json) VALUES (?1, ?2)");
    auto insert_link = database_.prepare(
        "INSERT OR IGNORE INTO campaign_jobs (campaign, job_id, coordinates_json) "
        "VALUES (?1, ?2, ?3)");
    for (const JobRow& job : jobs) {
        insert_job.bind_all(job.id, job.scene_json).run();
        insert_job.reset();
        const std::string coordinates = job.coordinates_json.empty() ? "{}" : job.coordinates_json;
        insert_link.bind_all(campaign, job.id, coordinates).run();
        insert_link.reset();
    }
    transaction.commit();
}

JobState Store::state(const std::string& job_id) {
    auto statement = database_.prepare(
        "SELECT j.status, j.attempts, j.host, j.started_at, j.finished_at, j.wall_time_s, "
        "j.error_text, r.solver_version FROM jobs j LEFT JOIN results r ON r.job_id = j.id "
        "WHERE j.id = ?1");
    if (!statement.bind_all(job_id).step())
        throw std::runtime_error("unknown job " + job_id + " in " + file().string());
    return {parse_job_status(statement.column_text(0)), statement.column_integer(1),
            statement.column_optional_text(2),          statement.column_optional_text(3),
            statement.column_optional_text(4),          statement.column_optional_real(5),
            statement.column_optional_text(6),          statement.column_optional_text(7)};
}

std::vector<JobRow> Store::jobs(const std::string& campaign,
                                const std::string& current_solver_version) {
    // Link order is the order the grid was expanded in.
    auto statement = database_.prepare(
        "SELECT " + job_row_columns("l.coordinates_json", records_file_checks()) +
        " FROM campaign_jobs l JOIN jobs j ON j.id = l.job_id "
        "LEFT JOIN results r ON r.job_id = j.id WHERE l.campaign = ?1 ORDER BY l.rowid");
    statement.bind_all(campaign);
    std::vector<JobRow> rows;
    while (statement.step())
        rows.push_back(job_row_of(statement, current_solver_version));
    return rows;
}

std::vector<JobRow> Store::known_jobs(const std::vector<std::string>& ids,
                                      const std::string& current_solver_version) {
    auto statement =
        database_.prepare("SELECT " + job_row_columns("''", records_file_checks()) +
                          " FROM jobs j LEFT JOIN results r ON r.job_id = j.id WHERE j.id = ?1");
    std::vector<JobRow> rows;
    for (const std::string& id : ids) {
        if (statement.bind_all(id).step())
            rows.push_back(job_row_of(statement, current_solver_version));
        statement.reset();
    }
    return rows;
}

void Store::mark_running(const std::string& job_id, const std::string& host, double started_at,
                         const std::optional<std::string>& slurm_job_id) {
    auto statement = database_.prepare(
        "UPDATE jobs SET status = 'running', host = ?2, "
        "started_at = strftime('%Y-%m-%dT%H:%M:%fZ', ?3, 'unixepoch'), finished_at = NULL, "
        "wall_time_s = NULL, error_text = NULL, attempts = attempts + 1, slurm_job_id = ?4 "
        "WHERE id = ?1");
    statement.bind_all(job_id, host, started_at, slurm_job_id).run();
    if (database_.changes() != 1)
        throw std::runtime_error("unknown job " + job_id + " in " + file().string());
}

void Store::mark_submitted(const std::vector<std::pair<std::string, std::string>>& job_and_task) {
    sqlite::Transaction transaction(database_);
    auto statement = database_.prepare(
        "UPDATE jobs SET status = 'pending', slurm_job_id = ?2, host = NULL, started_at = NULL, "
        "finished_at = NULL, wall_time_s = NULL, error_text = NULL WHERE id = ?1");
    for (const auto& [job_id, task_id] : job_and_task) {
        statement.bind_all(job_id, task_id).run();
        if (database_.changes() != 1)
            throw std::runtime_error("unknown job " + job_id + " in " + file().string());
        statement.reset();
    }
    transaction.commit();
}

void Store::mark_failed(const std::string& job_id, JobStatus status, const std::string& error_text,
                        double wall_time_s) {
    if (status != JobStatus::failed && status != JobStatus::timed_out)
        throw std::invalid_argument("mark_failed takes 'failed' or 'timed_out', not '" +
                                    std::string(to_string(status)) + "'");
    auto statement = database_.prepare("UPDATE jobs SET status = ?2, error_text = ?3, "
                                       "wall_time_s = ?4, finished_at = " +
                                       std::string(now_sql) + " WHERE id = ?1");
    statement.bind_all(job_id, to_string(status), error_text, wall_time_s).run();
    if (database_.changes() != 1)
        throw std::runtime_error("unknown job " + job_id + " in " + file().string());
}

long long Store::requeue_running() {
    database_.execute(
        "UPDATE jobs SET status = 'pending' WHERE status = 'running' AND slurm_job_id IS NULL");
    return database_.changes();
}

void Store::ingest(const std::string& job_id, const std::filesystem::path& run_directory,
                   const std::string& expected_solver_version, std::optional<double> wall_time_s) {
    const auto fault = [this](std::string_view stage) {
        if (ingest_fault_) ingest_fault_(stage);
    };
    try {
        const RunRecord record = read_run_record(run_directory, expected_solver_version);
        sqlite::Transaction transaction(database_);
        require_job(database_, job_id);
        write_result(database_, job_id, record);
        fault("results");
        write_series(database_, job_id, record.series);
        fault("series");
        mark_done(database_, job_id, record.result, wall_time_s);
        fault("job");
        transaction.commit();
    } catch (const std::exception& error) {
        throw std::runtime_error("cannot ingest job " + job_id + " from " + run_directory.string() +
                                 " into " + file().string() + ": " + error.what());
    }
}

long long Store::count(std::string_view table) {
    if (std::find(tables.begin(), tables.end(), table) == tables.end())
        throw std::invalid_argument("no table '" + std::string(table) + "' in the store");
    auto statement = database_.prepare("SELECT count(*) FROM " + std::string(table));
    statement.step();
    return statement.column_integer(0);
}

std::string Store::integrity_check() {
    auto statement = database_.prepare("PRAGMA integrity_check");
    std::string report;
    while (statement.step())
        report += (report.empty() ? "" : "\n") + statement.column_text(0);
    return report;
}

std::vector<IngestedRun> Store::ingested_runs(const std::string& campaign) {
    const std::string manifest = records_file_checks() ? "r.manifest" : "NULL";
    auto statement = database_.prepare(
        "SELECT r.job_id, r.result_json, " + manifest +
        " FROM results r WHERE ?1 = '' OR r.job_id IN "
        "(SELECT job_id FROM campaign_jobs WHERE campaign = ?1) ORDER BY r.job_id");
    statement.bind_all(campaign);
    std::vector<IngestedRun> runs;
    while (statement.step())
        runs.push_back({statement.column_text(0), statement.column_text(1),
                        statement.column_optional_text(2)});
    return runs;
}

void Store::record_damage(const std::string& job_id, const std::optional<std::string>& damage) {
    database_.prepare("UPDATE results SET damage = ?2 WHERE job_id = ?1")
        .bind_all(job_id, damage)
        .run();
}

long long Store::damaged_results() {
    if (!records_file_checks()) return 0;
    auto statement = database_.prepare("SELECT count(*) FROM results WHERE damage IS NOT NULL");
    statement.step();
    return statement.column_integer(0);
}

const nlohmann::json& QueryResult::at(std::size_t row, std::string_view name) const {
    const auto column = std::find(columns.begin(), columns.end(), name);
    if (column == columns.end())
        throw std::out_of_range("no column '" + std::string(name) + "' in the query's result");
    return rows.at(row).at(static_cast<std::size_t>(column - columns.begin()));
}

nlohmann::json QueryResult::object(std::size_t row) const {
    nlohmann::json object = nlohmann::json::object();
    for (std::size_t column = 0; column < columns.size(); ++column)
        if (!object.contains(columns[column])) object[columns[column]] = rows.at(row)[column];
    return object;
}

QueryResult Store::query(const std::string& sql) {
    auto statement = database_.prepare(sql);
    QueryResult result;
    for (int column = 0; column < statement.column_count(); ++column)
        result.columns.push_back(statement.column_name(column));
    while (statement.step()) {
        std::vector<nlohmann::json> row;
        for (int column = 0; column < statement.column_count(); ++column)
            row.push_back(column_value(statement, column));
        result.rows.push_back(std::move(row));
    }
    return result;
}

void Store::set_ingest_fault_for_testing(std::function<void(std::string_view)> fault) {
    ingest_fault_ = std::move(fault);
}

} // namespace remora::campaign
