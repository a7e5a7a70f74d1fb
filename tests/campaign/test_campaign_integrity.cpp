// A campaign's files have one writer and are checked end to end (issue 18): no solver outlives
// its manager, a solver an earlier manager left running is stopped before its job runs again,
// two databases in one folder never write one job directory at once, what an interrupted run
// left (.partial) is cleared, a result edited between the solver's exit and the ingest is
// refused, and damage after the ingest is listed by `campaign verify` and never served
// silently. The jobs are the tiny test scene (or one smoke job), a fraction of a second each.
#include "campaign_process.hpp"
#include "remora/files/sha256.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using namespace remora::campaign_test;

const fs::path tiny_scene = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/tiny_scene.json";

std::string read_text(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(stream), {}};
}

// A process's command line; empty for one that exited after /proc was listed (reading its
// cmdline then fails with ESRCH, which libstdc++ throws as an ios_base::failure).
std::string command_line_of(const fs::path& process) {
    try {
        return read_text(process / "cmdline");
    } catch (const std::ios_base::failure&) {
        return {};
    }
}

// The pids of the processes whose command line names `directory`: this test's solvers.
std::set<pid_t> processes_naming(const fs::path& directory) {
    std::set<pid_t> found;
    for (const auto& entry : fs::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::string command_line = command_line_of(entry.path());
        std::replace(command_line.begin(), command_line.end(), '\0', ' ');
        if (command_line.find(directory.string()) != std::string::npos)
            found.insert(static_cast<pid_t>(std::stol(name)));
    }
    return found;
}

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!condition()) {
        if (std::chrono::steady_clock::now() > end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

// Every .partial file or directory under `directory`.
std::vector<std::string> partial_leftovers(const fs::path& directory) {
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(directory))
        if (entry.path().filename().string().find(".partial") != std::string::npos)
            found.push_back(entry.path().string());
    return found;
}

// A snapshot is hashed in pieces, not read whole: any split gives the digest of the whole.
TEST(Sha256, PiecesOfAnySizeGiveTheDigestOfTheWhole) {
    std::string data;
    for (int index = 0; index < 1000; ++index)
        data += static_cast<char>(index * 7 % 251);
    for (const std::size_t piece : {1u, 3u, 63u, 64u, 65u, 200u}) {
        remora::Sha256 hash;
        for (std::size_t offset = 0; offset < data.size(); offset += piece)
            hash.update(std::string_view(data).substr(offset, piece));
        EXPECT_EQ(hash.hex_digest(), remora::sha256_hex(data)) << "pieces of " << piece;
    }
}

class CampaignIntegrity : public CampaignDirectory {
protected:
    // The tiny scene over `seeds` seeds, two jobs at a time.
    fs::path write_spec(int seeds) const {
        nlohmann::json spec = {{"name", "integrity"},
                               {"base_scene", tiny_scene.string()},
                               {"axes", {{{"name", "seed"}, {"path", "/seed"}, {"values", {}}}}},
                               {"jobs", 2}};
        for (int seed = 1; seed <= seeds; ++seed)
            spec["axes"][0]["values"].push_back(seed);
        const fs::path file = directory / "integrity.json";
        std::ofstream(file) << spec.dump(2);
        return file;
    }
    // The tiny scene with steps enough for hours: a solver that is still running when it is
    // looked at.
    fs::path write_slow_scene() const {
        nlohmann::json scene = nlohmann::json::parse(read_text(tiny_scene));
        scene["integrator"]["max_steps"] = 100000000;
        scene["integrator"]["t_end"] = 1e9;
        const fs::path file = directory / "slow_scene.json";
        std::ofstream(file) << scene.dump(2);
        return file;
    }
    // While the file `hang` exists, each `solver run` runs the slow scene into the job's own
    // run directory instead, as the same process.
    void write_hanging_wrapper() const {
        write_wrapper("[ \"$1\" = run ] && [ -e '" + (directory / "hang").string() +
                      "' ] && exec '" + solver_binary + "' run '" + write_slow_scene().string() +
                      "' --out \"$4\" --quiet --overwrite --threads 1\n");
        std::ofstream(directory / "hang");
    }
    // `campaign run SPEC --quiet` in the background, on `db`.
    pid_t start_manager(const fs::path& spec, const fs::path& db) const {
        const pid_t manager = fork();
        if (manager == 0) {
            const std::string db_text = db.string(), solver = wrapper.string(),
                              spec_text = spec.string();
            execl(campaign_binary.c_str(), campaign_binary.c_str(), "--db", db_text.c_str(),
                  "--solver", solver.c_str(), "run", spec_text.c_str(), "--quiet",
                  static_cast<char*>(nullptr));
            _exit(127);
        }
        return manager;
    }
    // What the runs measured, time aside: equal for equal runs.
    static std::string measured(const fs::path& db) {
        return scalar(db, "SELECT group_concat(line, ';') FROM (SELECT job_id || ':' || particles "
                          "|| ':' || steps || ':' || energy_drift || ':' || momentum_change AS "
                          "line FROM results ORDER BY job_id)");
    }
    // The same campaign run without interruption, in a folder of its own.
    std::string uninterrupted(const fs::path& spec) const {
        const fs::path reference = directory / "reference" / "remora.sqlite";
        const Outcome outcome = run("--db '" + reference.string() + "' --solver '" + solver_binary +
                                    "' run '" + spec.string() + "' --quiet");
        EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
        return measured(reference);
    }
    void kill_all(const std::set<pid_t>& pids) const {
        for (const pid_t pid : pids)
            kill(pid, SIGKILL);
    }
};

// The solver's last act before its run directory appears: a manifest of every other file that
// sha256sum checks as it is.
TEST_F(CampaignIntegrity, SolverWritesAManifestThatSha256sumAccepts) {
    const fs::path out = directory / "run";
    ASSERT_EQ(
        remora::testing::run_solver({"run", tiny_scene.string(), "--out", out.string(), "--quiet"})
            .exit_code,
        0);
    const std::string manifest = read_text(out / "manifest.sha256");
    for (const char* file : {"result.json", "resolved.json", "series.csv", "snapshot_0000.hdf5"})
        EXPECT_NE(manifest.find(std::string("  ") + file + "\n"), std::string::npos) << manifest;
    const Outcome check = run_shell("cd '" + out.string() + "' && sha256sum -c manifest.sha256");
    EXPECT_EQ(check.exit_code, 0) << check.output;
}

TEST_F(CampaignIntegrity, NoSolverOutlivesAManagerKilledWithSigkill) {
    const fs::path spec = write_spec(3);
    const std::string expected = uninterrupted(spec);
    write_hanging_wrapper();
    const pid_t manager = start_manager(spec, database);
    ASSERT_TRUE(
        wait_until([&] { return processes_naming(directory / "slow_scene.json").size() == 2; },
                   std::chrono::seconds(20)))
        << "two solvers never ran at once";
    kill(manager, SIGKILL);
    waitpid(manager, nullptr, 0);
    const bool gone =
        wait_until([&] { return processes_naming(directory).empty(); }, std::chrono::seconds(1));
    const std::set<pid_t> survivors = processes_naming(directory);
    kill_all(survivors); // the old code's orphans would run for hours
    ASSERT_TRUE(gone) << survivors.size() << " solvers outlived their manager by a second";

    fs::remove(directory / "hang");
    const Outcome rerun = run(options() + " run '" + spec.string() + "' --quiet");
    EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
    EXPECT_EQ(solver_calls(), 2 + 3) << "the rerun runs each of the 3 jobs once";
    expect_sound(3, 3);
    EXPECT_EQ(measured(database), expected);
    // The killed solvers' hidden staging directories (issue 18, defect 11) are gone.
    EXPECT_EQ(partial_leftovers(directory / "runs"), std::vector<std::string>{});
}

// A solver that an earlier manager left running (one without the parent-death signal) is
// stopped before its job runs again, never joined by a second writer.
TEST_F(CampaignIntegrity, SolverLeftRunningByAnEarlierManagerIsStoppedFirst) {
    const fs::path spec = write_spec(1);
    uninterrupted(spec);
    const std::string id = scalar(directory / "reference" / "remora.sqlite", "SELECT id FROM jobs");
    const fs::path job_directory = directory / "runs" / id;
    fs::create_directories(job_directory);
    const pid_t leftover = fork();
    if (leftover == 0) {
        execl(solver_binary.c_str(), solver_binary.c_str(), "run", write_slow_scene().c_str(),
              "--out", (job_directory / "run").c_str(), "--quiet", "--threads", "1",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    std::string start;
    ASSERT_TRUE(wait_until(
        [&] {
            std::ifstream stat("/proc/" + std::to_string(leftover) + "/stat");
            std::string field;
            for (int number = 1; number <= 22 && stat >> field; ++number)
                start = field;
            return !start.empty();
        },
        std::chrono::seconds(5)));
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::ofstream(job_directory / "solver.pid") << leftover << ' ' << start << ' ' << host << '\n';

    const Outcome outcome = run(options() + " run '" + spec.string() + "' --quiet");
    int status = 0;
    const bool stopped = waitpid(leftover, &status, WNOHANG) == leftover;
    if (!stopped) kill(leftover, SIGKILL);
    EXPECT_TRUE(stopped) << "the leftover solver still runs";
    EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
    EXPECT_NE(outcome.output.find("stopping solver pid " + std::to_string(leftover)),
              std::string::npos)
        << outcome.output;
    EXPECT_EQ(solver_calls(), 1);
    expect_sound(1, 1);
}

// Two databases in one folder share its runs/ directory: the second manager is refused while
// the first runs, so that no job directory has two writers.
TEST_F(CampaignIntegrity, TwoDatabasesInOneFolderNeverRunAtOnce) {
    const fs::path spec = write_spec(2);
    write_hanging_wrapper();
    const pid_t first = start_manager(spec, database);
    ASSERT_TRUE(wait_until([&] { return solver_calls() == 2; }, std::chrono::seconds(20)));
    // timeout: a second manager that is not refused would wait for the slow solvers for hours.
    const Outcome second = run_shell("timeout 20 " + campaign_binary + " --db '" +
                                     (directory / "other.sqlite").string() + "' --solver '" +
                                     wrapper.string() + "' run '" + spec.string() + "' --quiet");
    kill(first, SIGKILL);
    waitpid(first, nullptr, 0);
    EXPECT_EQ(second.exit_code, 1) << second.output;
    EXPECT_EQ(remora::testing::missing_phrases(
                  second.output, {"work directory " + (directory / "runs").string(),
                                  "is in use by campaign manager pid " + std::to_string(first),
                                  database.string()}),
              std::vector<std::string>{})
        << second.output;
    EXPECT_EQ(solver_calls(), 2) << "the second manager started no solver";
    EXPECT_TRUE(
        wait_until([&] { return processes_naming(directory).empty(); }, std::chrono::seconds(1)));
}

// The trial's edit: the run finished while no manager ran (the stand-in kills its manager
// after the solver), its result.json was edited (r_eff = 999), and the next `campaign run`
// ingested it as done. It is refused now, recorded as failed with the reason.
TEST_F(CampaignIntegrity, ResultEditedBetweenTheSolversExitAndTheIngestIsRefused) {
    write_wrapper("if [ \"$1\" = run ]; then '" + solver_binary +
                  "' \"$@\" || exit $?; sed -i -E 's/(\"r_eff\": *)[^,]*/\\1999/' "
                  "\"$4/result.json\"; kill -9 $PPID; exit 0; fi\n");
    const std::string smoke_job = " run smoke.json --only 'seed=[1]' --only 'mach=[\"mach_1\"]' "
                                  "--quiet";
    const Outcome killed = run(options() + smoke_job);
    EXPECT_NE(killed.exit_code, 0);
    write_wrapper();
    const Outcome next = run(options() + smoke_job);
    EXPECT_EQ(next.exit_code, 1) << next.output;
    expect_sound(1, 0);
    const std::string error =
        scalar(database, "SELECT error_text FROM jobs WHERE status = 'failed'");
    EXPECT_EQ(remora::testing::missing_phrases(
                  error, {"do not match the manifest its solver wrote", "result.json changed"}),
              std::vector<std::string>{})
        << error;
    EXPECT_EQ(solver_calls(), 1);
}

// A run whose manifest is gone cannot be checked: never ingested, the job is failed.
TEST_F(CampaignIntegrity, RunWithoutItsManifestIsNeverIngested) {
    write_wrapper("if [ \"$1\" = run ]; then '" + solver_binary +
                  "' \"$@\" || exit $?; rm \"$4/manifest.sha256\"; exit 0; fi\n");
    const Outcome outcome = run(options() + " run '" + write_spec(1).string() + "' --quiet");
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    expect_sound(1, 0);
    EXPECT_NE(scalar(database, "SELECT error_text FROM jobs")
                  .find("left no finished run (no "
                        "manifest.sha256"),
              std::string::npos)
        << scalar(database, "SELECT error_text FROM jobs");
}

// Damage after the ingest: `campaign verify` lists it and records it, queries say so, and
// `campaign run` runs the damaged jobs again.
TEST_F(CampaignIntegrity, DamageAfterTheIngestIsListedByVerifyAndNeverServedSilently) {
    const fs::path spec = write_spec(3);
    ASSERT_EQ(run(options() + " run '" + spec.string() + "' --quiet").exit_code, 0);
    const std::string edited = scalar(database, "SELECT id FROM jobs ORDER BY id LIMIT 1");
    const std::string removed =
        scalar(database, "SELECT id FROM jobs ORDER BY id LIMIT 1 OFFSET 1");
    std::ofstream(directory / "runs" / edited / "run" / "result.json", std::ios::app) << " ";
    fs::remove(directory / "runs" / removed / "run" / "snapshot_0000.hdf5");

    const Outcome verify = run("verify '" + spec.string() + "' --db '" + database.string() + "'");
    EXPECT_EQ(verify.exit_code, 1) << verify.output;
    EXPECT_EQ(remora::testing::missing_phrases(
                  verify.output, {"damaged " + edited + ": result.json changed",
                                  "damaged " + removed + ": snapshot_0000.hdf5 missing",
                                  "verified 3 results of campaign integrity", "2 damaged"}),
              std::vector<std::string>{})
        << verify.output;

    const Outcome listed = run("query --format csv --db '" + database.string() + "'");
    EXPECT_EQ(
        remora::testing::missing_phrases(listed.output, {"warning: 2 results", ",damage", removed,
                                                         "snapshot_0000.hdf5 missing"}),
        std::vector<std::string>{})
        << listed.output;
    const Outcome sql =
        run("query 'SELECT COUNT(*) FROM results' --db '" + database.string() + "'");
    EXPECT_NE(sql.output.find("warning: 2 results"), std::string::npos) << sql.output;

    const Outcome rerun = run(options() + " run '" + spec.string() + "' --quiet");
    EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
    EXPECT_EQ(solver_calls(), 3 + 2);
    const Outcome clean = run("verify --db '" + database.string() + "'");
    EXPECT_EQ(clean.exit_code, 0) << clean.output;
    EXPECT_NE(clean.output.find("0 damaged"), std::string::npos) << clean.output;
}

} // namespace
