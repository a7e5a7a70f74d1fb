#pragma once
// The campaign cache: one SQLite database that says which jobs exist, which have run, and
// what each run measured. The manager is its only writer, and every change a job causes is
// one transaction, so a manager killed at any moment (kill -9 included) leaves each job
// either fully recorded or not recorded at all. Readers (`campaign query`) open it read-only.
#include "remora_campaign/sqlite.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace remora::campaign {

enum class JobStatus { pending, running, done, failed, timed_out };

std::string_view to_string(JobStatus status);

// What a results column holds; ingest refuses a result.json value of another kind.
enum class ColumnKind { integer, real, text, boolean };

// A column of the results table and where ingest finds its value in result.json.
struct ResultColumn {
    std::string_view name;
    std::string_view pointer;
    ColumnKind kind;
};

// The results table's columns taken from result.json, in table order.
std::span<const ResultColumn> result_columns();
JobStatus parse_job_status(std::string_view text); // throws std::invalid_argument

// One job as a campaign sees it. add_jobs reads id, scene_json and coordinates_json;
// Store::jobs fills in the rest.
struct JobRow {
    std::string id;               // SHA-256 of the canonical scene
    std::string scene_json;       // the resolved scene
    std::string coordinates_json; // the grid point, e.g. {"mach":"1","n_hot_factor":2}
    JobStatus status = JobStatus::pending;
    std::optional<std::string> result_solver_version; // of the stored result, if any
    bool stale = false; // a stored result from a solver other than the current one
    std::optional<std::string> slurm_job_id; // <array>_<index> of its last Slurm task
    bool damaged = false;                    // `campaign verify` found its files damaged
    std::optional<std::string> error_text;   // why it failed
};

// The rows of one SQL statement: its columns in the statement's order, names shared by two
// columns kept (SELECT a.id, b.id gives two columns "id").
struct QueryResult {
    std::vector<std::string> columns;
    std::vector<std::vector<nlohmann::json>> rows;

    // The value in row `row` of the first column called `name`; throws std::out_of_range.
    const nlohmann::json& at(std::size_t row, std::string_view name) const;
    // Row `row` as an object from column name to value (of columns sharing a name, the first).
    nlohmann::json object(std::size_t row) const;
};

// An ingested result as `campaign verify` checks it.
struct IngestedRun {
    std::string job_id;
    std::string result_json;             // result.json as ingested
    std::optional<std::string> manifest; // as the solver wrote it; absent before manifests
};

struct JobState {
    JobStatus status = JobStatus::pending;
    long long attempts = 0;
    std::optional<std::string> host;
    std::optional<std::string> started_at; // ISO 8601, UTC
    std::optional<std::string> finished_at;
    std::optional<double> wall_time_s;
    std::optional<std::string> error_text;
    std::optional<std::string> result_solver_version;
};

class Store {
public:
    // Creates the file, its parent directories and the schema as needed, and applies any
    // migration the file lacks.
    static Store open(const std::filesystem::path& file);
    // For readers: nothing can be written through it. The file must exist.
    static Store open_read_only(const std::filesystem::path& file);

    // The schema version this build writes (PRAGMA user_version).
    static int schema_version();

    void add_campaign(const std::string& name, const std::string& spec_json);
    // New jobs are pending; jobs already known keep their state and gain the link.
    void add_jobs(const std::string& campaign, const std::vector<JobRow>& jobs);
    JobState state(const std::string& job_id); // throws for an unknown job
    std::vector<JobRow> jobs(const std::string& campaign,
                             const std::string& current_solver_version);
    // The jobs among ids that the database knows, in the order of ids, without coordinates:
    // what `campaign plan` sees of a grid that may not be linked to its campaign yet.
    std::vector<JobRow> known_jobs(const std::vector<std::string>& ids,
                                   const std::string& current_solver_version);

    // started_at is Unix time in seconds, as the runner measures it. A job run by the local
    // backend has no Slurm task: slurm_job_id is cleared unless given.
    void mark_running(const std::string& job_id, const std::string& host, double started_at,
                      const std::optional<std::string>& slurm_job_id = std::nullopt);
    // Jobs just submitted to Slurm, with their tasks (<array>_<index>), in one transaction:
    // pending again (queued) until their task is seen running.
    void mark_submitted(const std::vector<std::pair<std::string, std::string>>& job_and_task);
    void mark_failed(const std::string& job_id, JobStatus status, const std::string& error_text,
                     double wall_time_s);
    // Jobs left running by a manager that died are unfinished: back to pending. Jobs running
    // as Slurm tasks are left alone: they outlive their manager.
    long long requeue_running();

    // Records a finished run from its directory (result.json, clump.csv, and the manifest the
    // solver wrote, which the result keeps): the result, its time series and the job's
    // completion, in one transaction. An empty expected_solver_version accepts a result from
    // any solver. Without wall_time_s the job's wall time runs from its started_at to now.
    // Throws, changing nothing, when the files are missing, corrupt, do not match their
    // manifest, or are not a completed result. The backends hand over only runs with a
    // manifest (job_directory.hpp, run_is_complete).
    void ingest(const std::string& job_id, const std::filesystem::path& run_directory,
                const std::string& expected_solver_version,
                std::optional<double> wall_time_s = std::nullopt);

    // Every ingested result, or a campaign's; for `campaign verify`.
    std::vector<IngestedRun> ingested_runs(const std::string& campaign = "");
    // What `campaign verify` found wrong with a result's files; nothing: they are sound.
    void record_damage(const std::string& job_id, const std::optional<std::string>& damage);
    // Results whose files are known to be damaged.
    long long damaged_results();
    // False for a database from before schema version 2, opened read-only: it records no
    // manifests and no damage.
    bool records_file_checks();

    long long count(std::string_view table);
    std::string integrity_check(); // "ok" when the file is sound
    QueryResult query(const std::string& sql);

    const std::filesystem::path& file() const { return database_.file(); }

    // Tests only: called inside the ingest transaction after each write ("results",
    // "series", "job"), so that a crash there can be simulated.
    void set_ingest_fault_for_testing(std::function<void(std::string_view stage)> fault);

private:
    friend class ManagerLock;
    explicit Store(sqlite::Database database) : database_(std::move(database)) {}

    sqlite::Database database_;
    std::function<void(std::string_view)> ingest_fault_;
};

// At most one manager writes to a database. The lock is a row in the database itself,
// written under BEGIN IMMEDIATE so that two managers starting together cannot both win. A
// row left by a manager killed with -9 is taken over when its pid no longer runs on this
// host; a row from another host cannot be checked and keeps refusing until removed by hand.
// The lock must not outlive the store it was taken on.
class ManagerLock {
public:
    // Throws std::runtime_error "database X is in use by campaign manager pid N on host H
    // since T" when a live manager holds the database.
    ManagerLock(Store& store, const std::string& campaign);
    ManagerLock(const ManagerLock&) = delete;
    ManagerLock& operator=(const ManagerLock&) = delete;
    ~ManagerLock();

private:
    Store& store_;
    long long pid_;
    std::string host_;
};

// Applies the settings every connection needs: busy timeout, foreign keys, WAL when writable.
void configure_connection(sqlite::Database& database, bool writable);
// Brings the schema of a writable connection to Store::schema_version().
void migrate(sqlite::Database& database);

} // namespace remora::campaign
