// The campaign binary end to end on the smoke campaign: runs and caches, a cache hit runs no
// solver, a killed manager resumes without duplicates, a second manager is refused, a failing
// job is recorded and the campaign goes on, an edited result is rejected, bad specs exit 2.
#include "campaign_process.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sqlite3.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using namespace remora::campaign_test;

class CampaignCommand : public CampaignDirectory {
protected:
    // `campaign run smoke.json` in the background.
    pid_t start_manager() const {
        const pid_t manager = fork();
        if (manager == 0) {
            const std::string db = database.string(), solver = wrapper.string();
            execl(campaign_binary.c_str(), campaign_binary.c_str(), "--db", db.c_str(), "--solver",
                  solver.c_str(), "run", "smoke.json", "--quiet", static_cast<char*>(nullptr));
            _exit(127);
        }
        return manager;
    }
};

TEST_F(CampaignCommand, RunsThenCachesWithoutCallingTheSolver) {
    const Outcome first = run(options() + " run smoke.json --quiet");
    ASSERT_EQ(first.exit_code, 0) << first.output;
    expect_sound(4, 4);
    EXPECT_EQ(solver_calls(), 4);
    const auto start = std::chrono::steady_clock::now();
    const Outcome second = run(options() + " run smoke.json --quiet");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(second.exit_code, 0) << second.output;
    EXPECT_EQ(solver_calls(), 4); // every job a cache hit
    EXPECT_LT(seconds, 1.0);
    expect_sound(4, 4);
    const Outcome status = run("--db '" + database.string() + "' status smoke");
    EXPECT_NE(status.output.find("done"), std::string::npos) << status.output;
}

TEST_F(CampaignCommand, NewSolverVersionMakesResultsStaleNotLost) {
    ASSERT_EQ(run(options() + " run smoke.json --quiet").exit_code, 0);
    setenv("REMORA_TEST_SOLVER_VERSION", "changed-code", 1);
    const Outcome stale = run(options() + " run smoke.json");
    EXPECT_EQ(stale.exit_code, 0);
    EXPECT_NE(stale.output.find("4 cached results are from another solver version"),
              std::string::npos)
        << stale.output;
    EXPECT_EQ(solver_calls(), 4); // kept, not rerun
    expect_sound(4, 4);
    const Outcome rerun = run(options() + " run smoke.json --quiet --rerun-stale");
    unsetenv("REMORA_TEST_SOLVER_VERSION");
    EXPECT_NE(rerun.exit_code, 0); // the real solver's results carry the real version: rejected
    EXPECT_EQ(solver_calls(), 8);
    expect_sound(4, 4);
}

TEST_F(CampaignCommand, KilledManagerResumesWithoutDuplicates) {
    setenv("REMORA_TEST_SOLVER_DELAY", "2", 1);
    const pid_t manager = start_manager();
    // Kill the manager while its first two solvers are still sleeping.
    for (int tries = 0; tries < 100 && solver_calls() < 2; ++tries)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(manager, SIGKILL);
    waitpid(manager, nullptr, 0);
    unsetenv("REMORA_TEST_SOLVER_DELAY");
    std::this_thread::sleep_for(std::chrono::seconds(3)); // the orphaned solvers finish
    const Outcome resumed = run(options() + " run smoke.json --quiet");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_sound(4, 4);
    EXPECT_EQ(scalar(database, "SELECT COUNT(*) FROM jobs WHERE status = 'done'"), "4");
}

TEST_F(CampaignCommand, KilledSolverIsRecordedFailedAndRetried) {
    setenv("REMORA_TEST_SOLVER_DELAY", "2", 1);
    const pid_t manager = start_manager();
    for (int tries = 0; tries < 100 && solver_calls() < 1; ++tries)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Kill one of the manager's own solver processes (never anyone else's).
    FILE* children = popen(("pgrep -P " + std::to_string(manager)).c_str(), "r");
    int child = 0;
    ASSERT_EQ(fscanf(children, "%d", &child), 1);
    pclose(children);
    kill(child, SIGKILL);
    int status = 0;
    waitpid(manager, &status, 0);
    unsetenv("REMORA_TEST_SOLVER_DELAY");
    EXPECT_EQ(WEXITSTATUS(status), 1); // one job failed, the others ran
    EXPECT_NE(
        scalar(database, "SELECT error_text FROM jobs WHERE status = 'failed'").find("signal 9"),
        std::string::npos);
    expect_sound(4, 3);
    ASSERT_EQ(run(options() + " run smoke.json --quiet --retry-failed").exit_code, 0);
    expect_sound(4, 4);
}

TEST_F(CampaignCommand, SecondManagerIsRefused) {
    setenv("REMORA_TEST_SOLVER_DELAY", "2", 1);
    const pid_t manager = start_manager();
    for (int tries = 0; tries < 100 && solver_calls() < 1; ++tries)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const Outcome second = run(options() + " run smoke.json --quiet");
    unsetenv("REMORA_TEST_SOLVER_DELAY");
    int status = 0;
    waitpid(manager, &status, 0);
    EXPECT_NE(second.exit_code, 0);
    EXPECT_NE(second.output.find("in use"), std::string::npos) << second.output;
    EXPECT_EQ(WEXITSTATUS(status), 0);
    expect_sound(4, 4);
}

TEST_F(CampaignCommand, FailingJobIsRecordedAndTheCampaignGoesOn) {
    const Outcome outcome =
        run(options() + " run '" + (fixtures / "failing.json").string() + "' --quiet");
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    expect_sound(2, 1);
    EXPECT_EQ(scalar(database, "SELECT status FROM jobs WHERE error_text IS NOT NULL"), "failed");
    EXPECT_NE(scalar(database, "SELECT error_text FROM jobs WHERE status = 'failed'")
                  .find("smoothing_length"),
              std::string::npos);
    // --retry-failed runs it again (and it fails again, deterministically).
    EXPECT_EQ(run(options() + " run '" + (fixtures / "failing.json").string() +
                  "' --quiet --retry-failed")
                  .exit_code,
              1);
    EXPECT_EQ(solver_calls(), 3);
}

TEST_F(CampaignCommand, EditedResultIsRejectedOnIngest) {
    ASSERT_EQ(run(options() + " run smoke.json --quiet").exit_code, 0);
    // Edit one finished run's result, and make the job look unfinished.
    const std::string id = scalar(database, "SELECT id FROM jobs ORDER BY id LIMIT 1");
    const fs::path result = directory / "runs" / id / "run" / "result.json";
    std::ofstream(result, std::ios::app) << " ";
    sqlite3* handle = nullptr;
    sqlite3_open(database.c_str(), &handle);
    sqlite3_exec(handle,
                 ("DELETE FROM results WHERE job_id = '" + id +
                  "'; UPDATE jobs SET status = 'pending' WHERE id = '" + id + "'")
                     .c_str(),
                 nullptr, nullptr, nullptr);
    sqlite3_close(handle);
    const Outcome outcome = run(options() + " run smoke.json --quiet");
    EXPECT_EQ(outcome.exit_code, 1);
    EXPECT_NE(
        scalar(database, "SELECT error_text FROM jobs WHERE id = '" + id + "'").find("sha256"),
        std::string::npos)
        << scalar(database, "SELECT error_text FROM jobs WHERE id = '" + id + "'");
    expect_sound(4, 3);
}

TEST_F(CampaignCommand, OnlyRunsTheChosenPointsAndTheRestLater) {
    const Outcome subset = run(options() + " run smoke.json --only 'seed=[2]' --quiet");
    ASSERT_EQ(subset.exit_code, 0) << subset.output;
    expect_sound(2, 2);
    EXPECT_EQ(scalar(database, "SELECT COUNT(*) FROM campaign_jobs WHERE coordinates_json "
                               "LIKE '%\"seed\":2%'"),
              "2");
    const Outcome rest = run(options() + " run smoke.json --quiet");
    ASSERT_EQ(rest.exit_code, 0) << rest.output;
    EXPECT_EQ(solver_calls(), 4) << "the seed-2 points were cached";
    expect_sound(4, 4);
}

TEST_F(CampaignCommand, OnlyWithAnUnknownAxisOrValueExitsTwo) {
    const Outcome axis = run(options() + " run smoke.json --only 'colour=[1]'");
    EXPECT_EQ(axis.exit_code, 2);
    EXPECT_NE(axis.output.find("no axis \"colour\""), std::string::npos) << axis.output;
    const Outcome value = run(options() + " run smoke.json --only 'seed=[7]'");
    EXPECT_EQ(value.exit_code, 2);
    EXPECT_NE(value.output.find("has no value 7"), std::string::npos) << value.output;
    const Outcome json = run(options() + " run smoke.json --only 'seed=[1'");
    EXPECT_EQ(json.exit_code, 2);
    EXPECT_NE(json.output.find("not JSON"), std::string::npos) << json.output;
    EXPECT_EQ(solver_calls(), 0);
}

TEST_F(CampaignCommand, LocalRunsLeaveSlurmOnlyPointsOutAndSaySo) {
    const std::string spec = "'" + (fixtures / "slurm_only.json").string() + "'";
    const Outcome local = run(options() + " run " + spec + " --quiet");
    ASSERT_EQ(local.exit_code, 0) << local.output;
    EXPECT_NE(local.output.find("2 points are marked slurm_only"), std::string::npos)
        << local.output;
    EXPECT_EQ(solver_calls(), 2);
    EXPECT_EQ(scalar(database, "SELECT COUNT(*) FROM campaign_jobs WHERE coordinates_json "
                               "LIKE '%\"seed\":2%'"),
              "0");
    const Outcome bad =
        run(options() + " run '" + (fixtures / "bad_slurm_only.json").string() + "'");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("/slurm_only/seed"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("no value 7"), std::string::npos) << bad.output;
}

TEST_F(CampaignCommand, BadSpecsExitTwoNamingTheField) {
    const Outcome axis = run(options() + " run '" + (fixtures / "bad_axis.json").string() + "'");
    EXPECT_EQ(axis.exit_code, 2);
    EXPECT_NE(axis.output.find("/sph/neighbors"), std::string::npos) << axis.output;
    const Outcome field = run(options() + " run '" + (fixtures / "bad_field.json").string() + "'");
    EXPECT_EQ(field.exit_code, 2);
    EXPECT_NE(field.output.find("/jobs"), std::string::npos) << field.output;
    // Found by fuzz/campaign_spec_fuzzer: an override key that is not a JSON pointer.
    const Outcome pointer =
        run(options() + " run '" + (fixtures / "bad_override.json").string() + "'");
    EXPECT_EQ(pointer.exit_code, 2);
    EXPECT_NE(pointer.output.find("at /overrides: \"integrator/t_end\" is not a JSON pointer"),
              std::string::npos)
        << pointer.output;
    EXPECT_FALSE(fs::exists(database));
}

} // namespace
