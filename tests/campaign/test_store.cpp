#include "remora/spec/output_units.hpp"
#include "remora_campaign/canonical.hpp"
#include "remora_campaign/store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using remora::campaign::JobRow;
using remora::campaign::JobStatus;
using remora::campaign::ManagerLock;
using remora::campaign::Store;
namespace fs = std::filesystem;

#ifdef REMORA_SOURCE_DIR
const fs::path source_directory = REMORA_SOURCE_DIR;
#else
const fs::path source_directory = fs::path(__FILE__).parent_path().parent_path().parent_path();
#endif

const std::string m1_version = "993e028-dirty+src.211e91261ec6";

std::string read_text(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(stream), {}};
}

void write_text(const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

std::string message_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const std::exception& error) {
        return error.what();
    }
    return "no exception";
}

JobRow job(const std::string& id, const std::string& coordinates = "{}") {
    JobRow row;
    row.id = id;
    row.scene_json = R"({"scene":")" + id + R"("})";
    row.coordinates_json = coordinates;
    return row;
}

class StoreTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        root =
            fs::temp_directory_path() / ("remora_store_" + std::to_string(getpid())) / test->name();
        fs::remove_all(root);
        database = root / "nested" / "campaign.sqlite";
        run = root / "run";
        fs::create_directories(run);
        for (const char* name : {"result.json", "clump.csv"})
            fs::copy_file(source_directory / "results/drag/m1" / name, run / name);
    }
    void TearDown() override {
        fs::remove_all(root);
        std::error_code still_in_use; // by the next test's directory
        fs::remove(root.parent_path(), still_in_use);
    }

    // A campaign "drag" with the jobs a, b and c, a running on this host.
    Store store_with_jobs() {
        Store store = Store::open(database);
        store.add_campaign("drag", R"({"name":"drag"})");
        store.add_jobs("drag", {job("a", R"({"mach":"1"})"), job("b", R"({"mach":"2"})"),
                                job("c", R"({"mach":"3"})")});
        store.mark_running("a", "host1", 1.7e9);
        return store;
    }

    void expect_untouched(Store& store) {
        EXPECT_EQ(store.count("results"), 0);
        EXPECT_EQ(store.count("series"), 0);
        EXPECT_EQ(store.state("a").status, JobStatus::running);
        EXPECT_EQ(store.integrity_check(), "ok");
    }

    // The message must name the run directory and contain the expected text.
    void expect_rejected(Store& store, const std::string& expected,
                         const std::string& version = m1_version) {
        const std::string message = message_of([&] { store.ingest("a", run, version); });
        EXPECT_NE(message.find(expected), std::string::npos) << message;
        EXPECT_NE(message.find(run.string()), std::string::npos) << message;
    }

    long long clump_rows() const {
        const std::string text = read_text(run / "clump.csv");
        return std::count(text.begin(), text.end(), '\n') - 1;
    }

    fs::path root, database, run;
};

TEST_F(StoreTest, CreatesSchemaInWalModeWithUserVersion) {
    Store store = Store::open(database);
    EXPECT_TRUE(fs::exists(database));
    EXPECT_EQ(Store::schema_version(), 3);
    EXPECT_EQ(store.query("PRAGMA user_version").at(0, "user_version"), 3);
    EXPECT_EQ(store.query("PRAGMA journal_mode").at(0, "journal_mode"), "wal");
    EXPECT_EQ(store.query("PRAGMA foreign_keys").at(0, "foreign_keys"), 1);
    for (const char* table : {"campaigns", "jobs", "campaign_jobs", "results", "series"})
        EXPECT_EQ(store.count(table), 0) << table;
    EXPECT_THROW(store.count("sqlite_master; DROP TABLE jobs"), std::invalid_argument);
}

TEST_F(StoreTest, ReopeningKeepsDataAndVersion) {
    store_with_jobs();
    Store store = Store::open(database);
    EXPECT_EQ(store.count("jobs"), 3);
    EXPECT_EQ(store.query("PRAGMA user_version").at(0, "user_version"), 3);
    EXPECT_EQ(store.integrity_check(), "ok");
}

TEST_F(StoreTest, RefusesADatabaseFromANewerSchema) {
    Store::open(database).query("PRAGMA user_version = 99");
    EXPECT_NE(message_of([&] { Store::open(database); }).find("schema version 99"),
              std::string::npos);
}

TEST_F(StoreTest, AddingJobsTwiceAddsNoDuplicate) {
    Store store = store_with_jobs();
    store.add_jobs("drag", {job("a"), job("b")});
    store.add_campaign("other", "{}");
    store.add_jobs("other", {job("b", R"({"n":1})"), job("d")});
    EXPECT_EQ(store.count("jobs"), 4);
    EXPECT_EQ(store.count("campaign_jobs"), 5);
    const auto rows = store.jobs("drag", m1_version);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].id, "a");
    EXPECT_EQ(rows[0].status, JobStatus::running);
    EXPECT_EQ(rows[1].coordinates_json, R"({"mach":"2"})");
    EXPECT_EQ(rows[2].status, JobStatus::pending);
    EXPECT_THROW(store.add_jobs("missing", {job("x")}), std::runtime_error);
}

TEST_F(StoreTest, JobLifecycle) {
    Store store = store_with_jobs();
    const auto running = store.state("a");
    EXPECT_EQ(running.attempts, 1);
    EXPECT_EQ(running.host, "host1");
    EXPECT_EQ(running.started_at, "2023-11-14T22:13:20.000Z");
    store.mark_failed("a", JobStatus::timed_out, "ran past 7200 s", 7200.5);
    EXPECT_EQ(store.state("a").status, JobStatus::timed_out);
    EXPECT_EQ(store.state("a").error_text, "ran past 7200 s");
    EXPECT_THROW(store.mark_failed("a", JobStatus::done, "", 0), std::invalid_argument);
    store.mark_running("b", "host1", 1.7e9);
    EXPECT_EQ(store.requeue_running(), 1);
    EXPECT_EQ(store.state("b").status, JobStatus::pending);
    EXPECT_THROW(store.state("nope"), std::runtime_error);
    EXPECT_THROW(store.mark_running("nope", "host1", 0), std::runtime_error);
}

TEST_F(StoreTest, IngestFillsResultColumnsAndSeries) {
    Store store = store_with_jobs();
    store.ingest("a", run, m1_version, 21.5);
    const auto row = store.query("SELECT * FROM results WHERE job_id = 'a'").object(0);
    EXPECT_EQ(row["particles"], 13099);
    EXPECT_EQ(row["estimator"], "early_radius");
    EXPECT_DOUBLE_EQ(row["mach"].get<double>(), 1.0441875370802827);
    EXPECT_DOUBLE_EQ(row["r_eff"].get<double>(), 0.09713028582752266);
    EXPECT_DOUBLE_EQ(row["fit_r_eff"].get<double>(), 0.1333357454707836);
    EXPECT_EQ(row["fit_physical"], 0);
    EXPECT_EQ(row["remoras_max"], 0);
    EXPECT_TRUE(row["force_mean"].is_null());
    EXPECT_EQ(row["solver_version"], m1_version);
    EXPECT_EQ(nlohmann::json::parse(row["result_json"].get<std::string>())["steps"], 291);
    EXPECT_EQ(store.count("series"), clump_rows());
    const auto first = store.query("SELECT * FROM series WHERE sample = 0").object(0);
    EXPECT_EQ(first["speed"], 500.0);
    EXPECT_EQ(first["x"], 0.2);
    const auto state = store.state("a");
    EXPECT_EQ(state.status, JobStatus::done);
    EXPECT_EQ(state.wall_time_s, 21.5);
    EXPECT_TRUE(state.finished_at.has_value());

    store.ingest("a", run, m1_version);
    EXPECT_EQ(store.count("results"), 1);
    EXPECT_EQ(store.count("series"), clump_rows());
    EXPECT_EQ(store.integrity_check(), "ok");
}

// The database says what unit each measured column holds, and its astro views give every
// run in astro units with the unit in the column's name: a run of the current solver as it
// wrote it (clump.csv's time_gyr, forcing_fx_dyn), one from before issue 18 (bare names,
// internal units: its time and force are converted, by the factors output_units.cpp uses).
TEST_F(StoreTest, AstroViewsGiveEveryRunInAstroUnitsAndEachColumnIsDocumented) {
    Store store = Store::open(database);
    store.add_campaign("drag", R"({"name":"drag"})");
    JobRow legacy = job("legacy"), current = job("current");
    legacy.scene_json = current.scene_json = R"({"units":"astro"})";
    store.add_jobs("drag", {legacy, current});
    store.mark_running("legacy", "host1", 1.7e9);
    store.ingest("legacy", run, m1_version);

    // The same run as the current solver writes it: units named in clump.csv and result.json.
    const remora::OutputUnits astro(remora::UnitSystemName::astro);
    const double to_gyr = astro.factor(remora::Quantity::time);
    const double to_dyn = astro.factor(remora::Quantity::force);
    std::istringstream legacy_rows(read_text(run / "clump.csv"));
    std::string line,
        converted = "time_gyr,x_mpc,y_mpc,z_mpc,relative_vx_km_s,relative_vy_km_s,relative_vz_km_s,"
                    "speed_km_s,forcing_fx_dyn,forcing_fy_dyn,forcing_fz_dyn,mean_h_clump_mpc,"
                    "mean_h_hot_mpc,remoras\n";
    std::getline(legacy_rows, line);
    while (std::getline(legacy_rows, line)) {
        const auto comma = line.find(',');
        std::ostringstream time;
        time.precision(17);
        time << std::stod(line.substr(0, comma)) * to_gyr;
        converted += time.str() + line.substr(comma) + "\n";
    }
    write_text(run / "clump.csv", converted);
    nlohmann::json record = nlohmann::json::parse(read_text(run / "result.json"));
    record["units"] = {{"/time", "Gyr"}};
    write_text(run / "result.json", record.dump());
    store.mark_running("current", "host1", 1.7e9);
    store.ingest("current", run, m1_version);

    const auto times =
        store.query("SELECT job_id, time_gyr, forcing_fx_dyn FROM series_astro WHERE sample = 1 "
                    "ORDER BY job_id");
    ASSERT_EQ(times.rows.size(), 2u);
    const double legacy_time = times.at(1, "time_gyr").get<double>();
    EXPECT_NEAR(times.at(0, "time_gyr").get<double>() / legacy_time, 1.0, 1e-15);
    EXPECT_NEAR(legacy_time, 4.00862259984e-06 * to_gyr, 1e-12 * legacy_time);
    const auto raw = store.query("SELECT time FROM series WHERE job_id = 'legacy' AND sample = 1");
    EXPECT_DOUBLE_EQ(raw.at(0, "time").get<double>() * to_gyr, legacy_time);
    // The view's factors are the solver's (m1 is free: its forcing is zero, so read the SQL).
    const std::string view = store
                                 .query("SELECT sql FROM sqlite_master WHERE name = "
                                        "'series_astro'")
                                 .at(0, "sql")
                                 .get<std::string>();
    auto factor_after = [&](const std::string& product) {
        const auto at = view.find(product);
        EXPECT_NE(at, std::string::npos) << product << " not in " << view;
        return at == std::string::npos ? 0.0 : std::stod(view.substr(at + product.size()));
    };
    EXPECT_NEAR(factor_after("s.time * ") / to_gyr, 1.0, 1e-15);
    EXPECT_NEAR(factor_after("s.forcing_fx * ") / to_dyn, 1.0, 1e-15);
    const auto radii = store.query("SELECT r_eff_mpc FROM results_astro ORDER BY job_id");
    ASSERT_EQ(radii.rows.size(), 2u);
    EXPECT_DOUBLE_EQ(radii.at(0, "r_eff_mpc").get<double>(), 0.09713028582752266);

    // Every measured column of results and series has its unit and meaning documented.
    for (const char* table : {"results", "series"}) {
        const auto columns = store.query(std::string("PRAGMA table_info(") + table + ")");
        for (std::size_t row = 0; row < columns.rows.size(); ++row) {
            const std::string name = columns.at(row, "name").get<std::string>();
            if (name == "job_id" || name == "solver_version" || name == "result_json" ||
                name == "manifest" || name == "damage")
                continue;
            const auto documented =
                store.query("SELECT astro_unit FROM column_units WHERE table_name = '" +
                            std::string(table) + "' AND column_name = '" + name + "'");
            EXPECT_EQ(documented.rows.size(), 1u) << table << "." << name;
        }
    }
}

TEST_F(StoreTest, IngestAcceptsAMatchingChecksum) {
    Store store = store_with_jobs();
    write_text(run / "result.sha256",
               remora::campaign::sha256_hex(read_text(run / "result.json")) + "  result.json\n");
    store.ingest("a", run, "");
    EXPECT_EQ(store.count("results"), 1);
}

TEST_F(StoreTest, StaleWhenTheSolverChanged) {
    Store store = store_with_jobs();
    store.ingest("a", run, m1_version);
    EXPECT_FALSE(store.jobs("drag", m1_version)[0].stale);
    const auto rows = store.jobs("drag", "new-version");
    EXPECT_TRUE(rows[0].stale);
    EXPECT_EQ(rows[0].result_solver_version, m1_version);
    EXPECT_FALSE(rows[1].stale);
}

TEST_F(StoreTest, RejectsCorruptResultsAndChangesNothing) {
    Store store = store_with_jobs();
    const std::string good = read_text(run / "result.json");
    const auto with = [&](const std::string& text, const std::string& expected,
                          const std::string& version = m1_version) {
        write_text(run / "result.json", text);
        expect_rejected(store, expected, version);
        expect_untouched(store);
    };
    nlohmann::json failed = nlohmann::json::parse(good);
    failed["status"] = "failed";
    with(failed.dump(), "records status 'failed', not 'completed'");
    with(good.substr(0, good.size() / 2), "not a readable result");
    nlohmann::json incomplete = nlohmann::json::parse(good);
    incomplete.erase("particles");
    with(incomplete.dump(), "particles");
    with(std::string(good).replace(good.find("20.555275579"), 12, "1e999"),
         "not a readable result");
    with(good, "not the expected other-version", "other-version");
    fs::remove(run / "result.json");
    expect_rejected(store, "the run did not finish");
    expect_untouched(store);
}

// Found by fuzz/result_ingest_fuzzer: the result schema leaves most drag fields untyped, and
// ingest stored what came (text or an object's JSON in a REAL column, 2.5 as a count, an
// integer beyond 2^63 wrapped to a negative number).
TEST_F(StoreTest, RejectsResultValuesOfTheWrongKindForTheirColumn) {
    Store store = store_with_jobs();
    const nlohmann::json good = nlohmann::json::parse(read_text(run / "result.json"));
    const auto with = [&](const std::string& pointer, const nlohmann::json& value,
                          const std::string& expected) {
        nlohmann::json edited = good;
        edited[nlohmann::json::json_pointer(pointer)] = value;
        write_text(run / "result.json", edited.dump());
        expect_rejected(store, expected);
        expect_untouched(store);
    };
    with("/drag/mach", "fast",
         "result.json: /drag/mach is \"fast\", not a number (results "
         "column mach)");
    with("/drag/h_hot", {{"a", 1}}, "/drag/h_hot is {\"a\":1}, not a number");
    with("/drag/remoras/max", 2.5, "/drag/remoras/max is 2.5, not an integer");
    with("/drag/remoras/max", std::numeric_limits<std::uint64_t>::max(),
         "/drag/remoras/max is 18446744073709551615, not an integer that fits in 64 bits");
    with("/drag/fit/physical", 1, "/drag/fit/physical is 1, not true or false");

    nlohmann::json huge = good;
    huge["drag"]["mach"] = std::numeric_limits<std::uint64_t>::max();
    huge["drag"]["remoras"]["max"] = 7.0;
    write_text(run / "result.json", huge.dump());
    store.ingest("a", run, m1_version);
    const auto row = store.query("SELECT mach, remoras_max FROM results").object(0);
    EXPECT_DOUBLE_EQ(row["mach"].get<double>(), 18446744073709551615.0);
    EXPECT_EQ(row["remoras_max"], 7);
}

TEST_F(StoreTest, RejectsAChecksumMismatch) {
    Store store = store_with_jobs();
    write_text(run / "result.sha256", std::string(64, '0') + "\n");
    expect_rejected(store, "does not match its checksum");
    expect_untouched(store);
}

TEST_F(StoreTest, RejectsAMalformedClumpCsv) {
    Store store = store_with_jobs();
    write_text(run / "clump.csv", read_text(run / "clump.csv") + "0.5,oops\n");
    expect_rejected(store, "clump.csv line");
    expect_untouched(store);
}

TEST_F(StoreTest, AFailureInsideTheTransactionLeavesNoPartialRows) {
    Store store = store_with_jobs();
    for (const char* stage : {"results", "series", "job"}) {
        store.set_ingest_fault_for_testing([stage](std::string_view now) {
            if (now == stage) throw std::runtime_error("simulated crash");
        });
        expect_rejected(store, "simulated crash");
        expect_untouched(store);
    }
}

TEST_F(StoreTest, AManagerKilledMidIngestLeavesNoPartialRows) {
    store_with_jobs();
    const pid_t child = fork();
    if (child == 0) {
        Store store = Store::open(database);
        store.set_ingest_fault_for_testing([](std::string_view stage) {
            if (stage == "series") raise(SIGKILL);
        });
        store.ingest("a", run, m1_version);
        _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    Store store = Store::open(database);
    expect_untouched(store);
    store.ingest("a", run, m1_version);
    EXPECT_EQ(store.count("series"), clump_rows());
}

TEST_F(StoreTest, ManagerLockRefusesASecondManager) {
    Store first = store_with_jobs();
    Store second = Store::open(database);
    {
        const ManagerLock lock(first, "drag");
        const std::string message = message_of([&] { ManagerLock(second, "drag"); });
        EXPECT_NE(message.find("database " + database.string() + " is in use by campaign " +
                               "manager pid " + std::to_string(getpid()) + " on host "),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find(" since 20"), std::string::npos) << message;
    }
    EXPECT_NO_THROW(ManagerLock(second, "drag"));
    EXPECT_EQ(second.count("manager_lock"), 0);
}

// The lock row a manager with this pid and process start time would have left behind.
void leave_lock(const fs::path& database, long long pid, std::optional<long long> start_ticks,
                const std::string& host) {
    remora::campaign::sqlite::Database raw(database, SQLITE_OPEN_READWRITE);
    raw.execute("DELETE FROM manager_lock");
    raw.prepare("INSERT INTO manager_lock (id, pid, pid_start_ticks, host, campaign, since) "
                "VALUES (1, ?1, ?2, ?3, 'drag', '2024-01-01T00:00:00Z')")
        .bind_all(pid, start_ticks, host)
        .run();
}

std::string this_host() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    return host;
}

TEST_F(StoreTest, ManagerLockTakesOverFromADeadManager) {
    const pid_t child = fork();
    if (child == 0) _exit(0);
    waitpid(child, nullptr, 0);
    Store store = store_with_jobs();
    leave_lock(database, child, std::nullopt, this_host());
    {
        const ManagerLock lock(store, "drag");
        EXPECT_EQ(store.query("SELECT pid FROM manager_lock").at(0, "pid"), getpid());
    }
    // A live pid that started at another time is a reused pid, not the manager.
    leave_lock(database, getppid(), -1, this_host());
    EXPECT_NO_THROW(ManagerLock(store, "drag"));
}

TEST_F(StoreTest, ManagerLockRespectsALiveOrUncheckableManager) {
    Store store = store_with_jobs();
    leave_lock(database, getppid(), std::nullopt, this_host());
    const std::string live = message_of([&] { ManagerLock(store, "drag"); });
    EXPECT_NE(live.find("pid " + std::to_string(getppid()) + " on host " + this_host() +
                        " since 2024-01-01T00:00:00Z"),
              std::string::npos)
        << live;
    leave_lock(database, 1, std::nullopt, "elsewhere");
    EXPECT_NE(message_of([&] { ManagerLock(store, "drag"); }).find("cannot be told"),
              std::string::npos);
}

TEST_F(StoreTest, ReadOnlyQueriesWorkAndWritesFail) {
    store_with_jobs().ingest("a", run, m1_version);
    Store reader = Store::open_read_only(database);
    const auto rows = reader.query("SELECT id, status FROM jobs ORDER BY id");
    ASSERT_EQ(rows.rows.size(), 3u);
    EXPECT_EQ(rows.object(0), (nlohmann::json{{"id", "a"}, {"status", "done"}}));
    EXPECT_NE(message_of([&] { reader.query("DELETE FROM jobs"); }).find("readonly"),
              std::string::npos);
    EXPECT_NE(message_of([&] { reader.query("SELECT 1; DELETE FROM jobs"); }).find("one statement"),
              std::string::npos);
    EXPECT_NE(message_of([&] { reader.query("SELEC 1"); }).find("SQL: SELEC 1"), std::string::npos);
    EXPECT_EQ(reader.count("jobs"), 3);
    EXPECT_THROW(Store::open_read_only(root / "missing.sqlite"), std::runtime_error);
}

} // namespace
