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

// Version 3 (issue 18). What every measured column holds and in which unit, and the two
// tables in astro units with the unit in each column's name. A column holds what its run wrote:
// the scene's output units (remora/spec/output_units.hpp: Gyr, Mpc, km/s, dyn for an astro scene;
// "code" for a code-unit one), or, for a record without "units" (a solver before issue 18),
// internal units, which series_astro converts: time by 1 Mpc / (km/s) = 977.79222168 Gyr and
// force by 1e10 Msun km/s per that time = 6.4441923937e28 dyn (a test checks both against
// OutputUnits). The results columns were already Mpc and dyn before.
constexpr std::string_view documented_units = R"sql(
CREATE TABLE column_units (
    table_name TEXT NOT NULL,
    column_name TEXT NOT NULL,
    astro_unit TEXT NOT NULL,
    meaning TEXT NOT NULL,
    PRIMARY KEY (table_name, column_name)
);
INSERT INTO column_units VALUES
    ('results', 'particles', 'count', 'gas particles'),
    ('results', 'steps', 'count', 'time steps'),
    ('results', 'wall_time_s', 's', 'the solver''s wall time'),
    ('results', 'ns_per_particle_update', 'ns', 'wall time per particle update'),
    ('results', 'mach', '1', 'initial clump speed over the hot sound speed'),
    ('results', 'estimator', 'text', 'how r_eff was measured'),
    ('results', 'r_eff', 'Mpc', 'effective drag radius'),
    ('results', 'r_eff_over_h_clump', '1', 'r_eff / h_clump'),
    ('results', 'r_eff_over_h_hot', '1', 'r_eff / h_hot'),
    ('results', 'r_eff_over_h_ij', '1', 'r_eff / h_ij'),
    ('results', 'h_clump', 'Mpc', 'mean clump smoothing length after the transient'),
    ('results', 'h_hot', 'Mpc', 'mean hot smoothing length after the transient'),
    ('results', 'h_ij', 'Mpc', 'h_clump and h_hot under the run''s symmetrisation'),
    ('results', 'fit_r_eff', 'Mpc', 'r_eff of the Eq. 8 fit'),
    ('results', 'fit_physical', 'boolean', 'whether the fit is physical'),
    ('results', 'early_radius', 'Mpc', 'the early-time radius R0'),
    ('results', 'force_mean', 'dyn', 'mean forcing force after the transient'),
    ('results', 'force_error', 'dyn', 'its block-averaged standard error'),
    ('results', 'remoras_max', 'count', 'most remoras at one time'),
    ('results', 'energy_drift', '1', 'relative total-energy drift'),
    ('results', 'momentum_change', '1', 'relative momentum change'),
    ('series', 'sample', 'count', 'row of clump.csv'),
    ('series', 'time', 'Gyr', 'time'),
    ('series', 'speed', 'km/s', 'clump speed relative to the hot gas'),
    ('series', 'x', 'Mpc', 'clump centre of mass, x'),
    ('series', 'relative_vx', 'km/s', 'clump velocity relative to the hot gas, x'),
    ('series', 'forcing_fx', 'dyn', 'forcing force, x'),
    ('series', 'remoras', 'count', 'remoras under the main rule');
CREATE VIEW results_astro AS
SELECT r.job_id, r.solver_version, r.particles, r.steps, r.wall_time_s, r.ns_per_particle_update,
       r.mach, r.estimator, r.r_eff AS r_eff_mpc, r.r_eff_over_h_clump, r.r_eff_over_h_hot,
       r.r_eff_over_h_ij, r.h_clump AS h_clump_mpc, r.h_hot AS h_hot_mpc, r.h_ij AS h_ij_mpc,
       r.fit_r_eff AS fit_r_eff_mpc, r.fit_physical, r.early_radius AS early_radius_mpc,
       r.force_mean AS force_mean_dyn, r.force_error AS force_error_dyn, r.remoras_max,
       r.energy_drift, r.momentum_change, r.damage
FROM results r JOIN jobs j ON j.id = r.job_id
WHERE json_extract(j.scene_json, '$.units') = 'astro';
CREATE VIEW series_astro AS
SELECT s.job_id, s.sample,
       CASE WHEN json_extract(r.result_json, '$.units') IS NULL THEN s.time * 977.7922216807891
            ELSE s.time END AS time_gyr,
       s.speed AS speed_km_s, s.x AS x_mpc, s.relative_vx AS relative_vx_km_s,
       CASE WHEN json_extract(r.result_json, '$.units') IS NULL
            THEN s.forcing_fx * 6.444192393681437e28 ELSE s.forcing_fx END AS forcing_fx_dyn,
       s.remoras
FROM series s JOIN jobs j ON j.id = s.job_id JOIN results r ON r.job_id = s.job_id
WHERE json_extract(j.scene_json, '$.units') = 'astro';
)sql";

constexpr std::array migrations{initial_schema, checked_files, documented_units};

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
