// The schema and its migrations. A database records its version in PRAGMA user_version;
// opening it applies, in order, every migration after that version. Migrations are never
// edited once released: a change to the schema is a new entry at the end of the list.
#include "remora_campaign/store.hpp"

#include <array>
#include <stdexcept>

namespace remora::campaign {

namespace {

// Version 1. Coordinates live on the link, not the job: the same scene can be a different
// grid point in each campaign that contains it. Results keep the whole record as JSON and,
// as columns, the quantities the paper's tables are made of.
constexpr std::string_view initial_schema = R"sql(
CREATE TABLE campaigns (
    name TEXT PRIMARY KEY,
    spec_json TEXT NOT NULL,
    created_at TEXT NOT NULL
);
CREATE TABLE jobs (
    id TEXT PRIMARY KEY,
    scene_json TEXT NOT NULL,
    status TEXT NOT NULL DEFAULT 'pending'
        CHECK (status IN ('pending', 'running', 'done', 'failed', 'timed_out')),
    solver_version TEXT,
    host TEXT,
    started_at TEXT,
    finished_at TEXT,
    wall_time_s REAL,
    error_text TEXT,
    attempts INTEGER NOT NULL DEFAULT 0,
    slurm_job_id TEXT
);
CREATE TABLE campaign_jobs (
    campaign TEXT NOT NULL REFERENCES campaigns (name) ON DELETE CASCADE,
    job_id TEXT NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
    coordinates_json TEXT NOT NULL DEFAULT '{}',
    PRIMARY KEY (campaign, job_id)
);
CREATE INDEX campaign_jobs_by_job ON campaign_jobs (job_id);
CREATE TABLE results (
    job_id TEXT PRIMARY KEY REFERENCES jobs (id) ON DELETE CASCADE,
    solver_version TEXT NOT NULL,
    result_json TEXT NOT NULL,
    particles INTEGER,
    steps INTEGER,
    wall_time_s REAL,
    ns_per_particle_update REAL,
    mach REAL,
    estimator TEXT,
    r_eff REAL,
    r_eff_over_h_clump REAL,
    r_eff_over_h_hot REAL,
    r_eff_over_h_ij REAL,
    h_clump REAL,
    h_hot REAL,
    h_ij REAL,
    fit_r_eff REAL,
    fit_physical INTEGER,
    early_radius REAL,
    force_mean REAL,
    force_error REAL,
    remoras_max INTEGER,
    energy_drift REAL,
    momentum_change REAL
);
CREATE TABLE series (
    job_id TEXT NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
    sample INTEGER NOT NULL,
    time REAL NOT NULL,
    speed REAL,
    x REAL,
    relative_vx REAL,
    forcing_fx REAL,
    remoras INTEGER,
    PRIMARY KEY (job_id, sample)
);
CREATE TABLE manager_lock (
    id INTEGER PRIMARY KEY CHECK (id = 1),
    pid INTEGER NOT NULL,
    pid_start_ticks INTEGER,
    host TEXT NOT NULL,
    campaign TEXT NOT NULL,
    since TEXT NOT NULL
);
)sql";

// Version 2 (issue 18). A result keeps the manifest its solver wrote (every file of the run
// directory with its SHA-256), so that `campaign verify` can check the files against the
// database long after the run; damage is what verify last found wrong with them (NULL: nothing
// known), so that no query serves a damaged result without saying so.
constexpr std::string_view checked_files = R"sql(
ALTER TABLE results ADD COLUMN manifest TEXT;
ALTER TABLE results ADD COLUMN damage TEXT;
)sql";

constexpr std::array migrations{initial_schema, checked_files};

int user_version(sqlite::Database& database) {
    auto statement = database.prepare("PRAGMA user_version");
    statement.step();
    return static_cast<int>(statement.column_integer(0));
}

void require_known_version(sqlite::Database& database, int version) {
    if (version > Store::schema_version())
        throw std::runtime_error("database " + database.file().string() + " has schema version " +
                                 std::to_string(version) + ", newer than this build's " +
                                 std::to_string(Store::schema_version()) +
                                 "; use a newer campaign binary");
}

} // namespace

int Store::schema_version() {
    return static_cast<int>(migrations.size());
}

bool Store::records_file_checks() {
    return user_version(database_) >= 2;
}

void configure_connection(sqlite::Database& database, bool writable) {
    // Two managers racing for the file, or a reader during a write, wait rather than fail.
    database.execute("PRAGMA busy_timeout = 5000");
    database.execute("PRAGMA foreign_keys = ON");
    if (!writable) return;
    // WAL lets `campaign query` read while the manager writes, and survives kill -9.
    auto journal = database.prepare("PRAGMA journal_mode = WAL");
    if (!journal.step() || journal.column_text(0) != "wal")
        throw std::runtime_error("database " + database.file().string() +
                                 " cannot use write-ahead logging");
}

void migrate(sqlite::Database& database) {
    for (;;) {
        const int version = user_version(database);
        require_known_version(database, version);
        if (version == Store::schema_version()) return;
        sqlite::Transaction transaction(database);
        // Another process may have migrated between our read and our write lock: look again.
        if (user_version(database) != version) continue;
        database.execute(migrations[static_cast<std::size_t>(version)]);
        database.execute("PRAGMA user_version = " + std::to_string(version + 1));
        transaction.commit();
    }
}

Store Store::open(const std::filesystem::path& file) {
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    sqlite::Database database(file, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    configure_connection(database, true);
    migrate(database);
    return Store(std::move(database));
}

Store Store::open_read_only(const std::filesystem::path& file) {
    if (!std::filesystem::exists(file))
        throw std::runtime_error("database " + file.string() + " does not exist");
    sqlite::Database database(file, SQLITE_OPEN_READONLY);
    configure_connection(database, false);
    require_known_version(database, user_version(database));
    return Store(std::move(database));
}

} // namespace remora::campaign
