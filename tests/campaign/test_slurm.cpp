// The Slurm backend. Its pieces (the job script, the resources, the parsers of squeue and
// scontrol) and, with stand-ins for sbatch, squeue and scontrol on PATH, what the manager
// records when the queue cannot be read or has forgotten an array. Then, on a real cluster
// (tests/slurm/local-cluster.sh start), the smoke campaign through Slurm against the local
// backend, a failing and a cancelled task, and a manager killed mid-array. Without a cluster
// those skip, saying why; with REMORA_REQUIRE_SLURM=1 (CI) they fail instead.
#include "campaign_process.hpp"
#include "remora_campaign/slurm_commands.hpp"
#include "remora_campaign/slurm_resources.hpp"
#include "remora_campaign/slurm_script.hpp"

#include "remora/spec/schema.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sqlite3.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace remora::campaign;

namespace {

using namespace remora::campaign_test;

Outcome run(const std::string& command) {
    return run_shell(command);
}

void write_script(const fs::path& file, const std::string& text) {
    std::ofstream(file) << "#!/bin/sh\n" << text;
    fs::permissions(file, fs::perms::owner_all);
}

long lines_in(const fs::path& file) {
    std::ifstream stream(file);
    long count = 0;
    for (std::string line; std::getline(stream, line);)
        ++count;
    return count;
}

std::string read_text(const fs::path& file) {
    std::ifstream stream(file);
    return {std::istreambuf_iterator<char>(stream), {}};
}

ArrayScript example_script() {
    ArrayScript script;
    script.job_name = "remora-smoke-remora";
    script.tasks = 3;
    script.resources = {"short", "00:05:00", "2G"};
    script.tasks_file = "/shared/runs/slurm/smoke-1.tasks";
    script.solver = "/opt/remora's/solver";
    script.work_directory = "/shared/runs";
    script.log = "/shared/runs/slurm/%A_%a.out";
    return script;
}

TEST(SlurmScript, FillsThePlaceholdersAndLeavesOtherAtSigns) {
    EXPECT_EQ(fill_template("a @X@ b @Y_2@ user@host @@ @", {{"X", "1"}, {"Y_2", "two"}}, "t"),
              "a 1 b two user@host @@ @");
    try {
        fill_template("#SBATCH --qos=@QOS@\n", {}, "array.sbatch.in");
        FAIL() << "an unknown placeholder was accepted";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("array.sbatch.in: placeholder @QOS@"),
                  std::string::npos)
            << error.what();
    }
}

TEST(SlurmScript, TheShippedTemplateAsksForTheResourcesAndQuotesPaths) {
    const std::string text = array_script(example_script(), default_array_template());
    for (const std::string line :
         {"#SBATCH --job-name=remora-smoke-remora\n", "#SBATCH --array=1-3\n",
          "#SBATCH --time=00:05:00\n", "#SBATCH --mem-per-cpu=2G\n", "#SBATCH --partition=short\n",
          "#SBATCH --output=\"/shared/runs/slurm/%A_%a.out\"\n", "'/opt/remora'\\''s/solver' run",
          "job='/shared/runs'/$id\n"})
        EXPECT_NE(text.find(line), std::string::npos) << line << " missing from\n" << text;
    EXPECT_EQ(text.find('@'), std::string::npos) << text;
    // sbatch reads #SBATCH lines only before the first command.
    EXPECT_LT(text.rfind("#SBATCH"), text.find("set -eu"));

    ArrayScript cluster_default = example_script();
    cluster_default.resources.partition.clear();
    EXPECT_EQ(array_script(cluster_default, default_array_template()).find("--partition="),
              std::string::npos);
    ArrayScript quoted_log = example_script();
    quoted_log.log = "/shared/a\"b/%A_%a.out";
    EXPECT_THROW(array_script(quoted_log, default_array_template()), std::runtime_error);
}

TEST(SlurmScript, JobNameSaysCampaignAndDatabase) {
    EXPECT_EQ(slurm_job_name("table2", "results/remora.sqlite"), "remora-table2-remora");
    EXPECT_EQ(slurm_job_name("smoke", "/data/my db's.sqlite"), "remora-smoke-my_db_s");
}

TEST(SlurmResources, FlagsOverrideTheSpecWhichOverridesTheDefaults) {
    const SlurmResources defaults;
    EXPECT_EQ(defaults.partition, "");
    EXPECT_EQ(defaults.mem_per_cpu, "1G");
    const SlurmResources spec =
        slurm_resources_from(nlohmann::json{{"slurm", {{"partition", "long"}, {"time", "90"}}}});
    EXPECT_EQ(spec.partition, "long");
    EXPECT_EQ(spec.time, "90");
    EXPECT_EQ(spec.mem_per_cpu, "1G");
    const SlurmResources merged = merge(spec, {"", "", "4G"});
    EXPECT_EQ(merged.partition, "long");
    EXPECT_EQ(merged.time, "90");
    EXPECT_EQ(merged.mem_per_cpu, "4G");
}

TEST(SlurmResources, TimeLimitIsTheTimeoutRoundedUpToAMinute) {
    EXPECT_EQ(slurm_time_limit(300), "00:05:00");
    EXPECT_EQ(slurm_time_limit(301), "00:06:00");
    EXPECT_EQ(slurm_time_limit(7200), "02:00:00");
    EXPECT_EQ(slurm_time_limit(1), "00:01:00");
    EXPECT_EQ(slurm_time_limit(90000), "1-01:00:00");
}

TEST(SlurmResources, FlagsSbatchWouldNotTakeAreRefused) {
    EXPECT_NO_THROW(validate_flags({"debug,long", "1-12:00:00", "500M"}));
    EXPECT_NO_THROW(validate_flags({"", "45", ""}));
    EXPECT_THROW(validate_flags({"debug\n#SBATCH --x", "", ""}), remora::SpecError);
    EXPECT_THROW(validate_flags({"", "1:2:3:4", ""}), remora::SpecError);
    EXPECT_THROW(validate_flags({"", "", "2 GB"}), remora::SpecError);
}

TEST(SlurmCommands, ReadsSqueueAndScontrol) {
    const auto queue = parse_squeue("12_1 RUNNING node7\n12_2 PENDING \n\n");
    ASSERT_EQ(queue.size(), 2u);
    EXPECT_EQ(queue.at("12_1").state, "RUNNING");
    EXPECT_EQ(queue.at("12_1").node, "node7");
    EXPECT_EQ(queue.at("12_2").node, "");
    const auto record = parse_scontrol_job(
        "JobId=14 ArrayJobId=12 ArrayTaskId=2 JobName=remora-smoke-remora JobState=FAILED "
        "Reason=NonZeroExitCode Dependency=(null) ExitCode=3:0 RunTime=1-00:01:02 "
        "BatchHost=node7 Command=/a path/with spaces.sbatch\n");
    ASSERT_TRUE(record);
    EXPECT_EQ(record->state, "FAILED");
    EXPECT_EQ(record->reason, "NonZeroExitCode");
    EXPECT_EQ(record->exit_code, "3:0");
    EXPECT_EQ(record->node, "node7");
    EXPECT_DOUBLE_EQ(record->run_time_s, 86462.0);
    EXPECT_FALSE(parse_scontrol_job("slurm_load_jobs error: Invalid job id specified\n"));
}

// A campaign database in a fresh directory, a solver wrapper that counts its runs and can be
// slowed down (REMORA_TEST_SOLVER_DELAY), and DIR/bin first on PATH for Slurm's commands.
class SlurmTest : public ::testing::Test {
protected:
    void SetUp() override {
        directory = fs::temp_directory_path() /
                    ("remora-slurm-" + std::to_string(getpid()) + "-" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(directory);
        fs::create_directories(directory / "bin");
        database = directory / "remora.sqlite";
        wrapper = directory / "solver";
        write_script(wrapper, "[ \"$1\" = run ] && echo x >> '" + (directory / "calls").string() +
                                  "'\n[ \"$1\" = run ] && sleep ${REMORA_TEST_SOLVER_DELAY:-0}\n"
                                  "exec '" +
                                  solver_binary + "' \"$@\"\n");
        path = std::getenv("PATH");
        setenv("PATH", ((directory / "bin").string() + ":" + path).c_str(), 1);
    }
    void TearDown() override {
        setenv("PATH", path.c_str(), 1);
        unsetenv("REMORA_TEST_SOLVER_DELAY");
        fs::remove_all(directory);
    }

    std::string campaign(const fs::path& db) const {
        return campaign_binary + " --db '" + db.string() + "' --solver '" + wrapper.string() + "'";
    }
    std::string campaign() const { return campaign(database); }
    std::string slurm_run(const std::string& spec) const {
        return campaign() + " run " + spec + " --backend slurm --poll-seconds 1 --quiet";
    }
    // `campaign run smoke.json --backend slurm` in the background.
    pid_t start_manager() const {
        const pid_t manager = fork();
        if (manager == 0) {
            const std::string db = database.string(), solver = wrapper.string();
            execl(campaign_binary.c_str(), campaign_binary.c_str(), "--db", db.c_str(), "--solver",
                  solver.c_str(), "run", "smoke.json", "--backend", "slurm", "--poll-seconds", "1",
                  "--quiet", static_cast<char*>(nullptr));
            _exit(127);
        }
        return manager;
    }
    std::string query(const std::string& sql) const { return scalar(database, sql); }
    // Polls the database until the SQL gives `expected`, for at most `seconds`.
    bool wait_for(const std::string& sql, const std::string& expected, double seconds) const {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (std::chrono::steady_clock::now() < end) {
            if (query(sql) == expected) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return false;
    }

    fs::path directory, database, wrapper;
    std::string path;
};

// sbatch accepts as array 77; squeue cannot reach the controller until `queue_file` exists,
// then lists what that file holds; scontrol prints `record_file`, or knows no job (the
// controller forgot them) when there is none.
class SlurmFakeQueue : public SlurmTest {
protected:
    void SetUp() override {
        SlurmTest::SetUp();
        const fs::path bin = directory / "bin";
        queue_file = directory / "queue";
        write_script(bin / "sbatch",
                     "echo x >> '" + (directory / "sbatch_calls").string() + "'\necho 77\n");
        write_script(bin / "squeue",
                     "[ -f '" + queue_file.string() +
                         "' ] || { echo 'squeue: error: Unable to contact slurm controller' >&2; "
                         "exit 1; }\ncat '" +
                         queue_file.string() + "'\n");
        record_file = directory / "record";
        write_script(bin / "scontrol",
                     "[ -f '" + record_file.string() + "' ] && exec cat '" + record_file.string() +
                         "'\necho 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1\n");
    }
    fs::path queue_file, record_file;
};

TEST_F(SlurmFakeQueue, UnreadableQueueStopsTheManagerWithTheJobsQueued) {
    const Outcome outcome = run(slurm_run("smoke.json"));
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    EXPECT_NE(outcome.output.find("Unable to contact slurm controller"), std::string::npos)
        << outcome.output;
    EXPECT_NE(outcome.output.find("run the same command again to reattach"), std::string::npos);
    EXPECT_EQ(query("SELECT group_concat(slurm_job_id, ' ') FROM (SELECT slurm_job_id FROM jobs "
                    "WHERE status = 'pending' ORDER BY slurm_job_id)"),
              "77_1 77_2 77_3 77_4");
    const std::string tasks = read_text(directory / "runs/slurm/smoke-1.tasks");
    EXPECT_EQ(std::count(tasks.begin(), tasks.end(), '\n'), 4);
    EXPECT_TRUE(fs::exists(directory / "runs/slurm/smoke-1.sbatch"));

    const Outcome status = run(campaign_binary + " --db '" + database.string() + "' status");
    EXPECT_NE(status.output.find("queued"), std::string::npos) << status.output;
    EXPECT_NE(status.output.find("77_1"), std::string::npos) << status.output;

    const Outcome local = run(campaign() + " run smoke.json --quiet");
    EXPECT_EQ(local.exit_code, 1) << local.output;
    EXPECT_NE(local.output.find("the local backend would run them twice"), std::string::npos)
        << local.output;
    EXPECT_FALSE(fs::exists(directory / "calls")) << "no solver may run";
}

TEST_F(SlurmFakeQueue, ForgottenTasksWithoutResultsAreRecordedFailed) {
    ASSERT_EQ(run(slurm_run("smoke.json")).exit_code, 1); // recorded, then squeue failed
    std::ofstream(queue_file) << "77_4 RUNNING node3\n";
    std::thread finish_task_4([this] {
        std::this_thread::sleep_for(std::chrono::seconds(2));
        std::ofstream(queue_file) << "";
    });
    const Outcome outcome = run(slurm_run("smoke.json"));
    finish_task_4.join();
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    EXPECT_EQ(lines_in(directory / "sbatch_calls"), 1) << "reattached, not submitted again";
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'failed' AND error_text LIKE "
                    "'Slurm task 77__ finished without a result (Slurm no longer knows the "
                    "task)%'"),
              "4");
    EXPECT_EQ(query("SELECT host || ' ' || attempts FROM jobs WHERE slurm_job_id = '77_4'"),
              "node3 1");
}

TEST_F(SlurmFakeQueue, TaskStoppedAtItsTimeLimitIsRecordedTimedOut) {
    ASSERT_EQ(run(slurm_run("smoke.json")).exit_code, 1); // recorded, then squeue failed
    std::ofstream(queue_file) << "";
    std::ofstream(record_file) << "JobId=80 ArrayJobId=77 JobState=TIMEOUT Reason=TimeLimit "
                                  "ExitCode=0:0 RunTime=00:05:01 BatchHost=node1\n";
    const Outcome outcome = run(slurm_run("smoke.json"));
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'timed_out' AND error_text LIKE "
                    "'Slurm task 77__ TIMEOUT (reason TimeLimit, exit code 0:0): no log' AND "
                    "host = 'node1' AND attempts = 1 AND wall_time_s = 301"),
              "4")
        << query("SELECT error_text FROM jobs LIMIT 1");
}

TEST_F(SlurmFakeQueue, SlurmFlagsNeedTheSlurmBackendAndValidValues) {
    const Outcome local = run(campaign() + " run smoke.json --partition debug");
    EXPECT_EQ(local.exit_code, 2) << local.output;
    EXPECT_NE(local.output.find("need --backend slurm"), std::string::npos) << local.output;
    const Outcome time = run(slurm_run("smoke.json") + " --time 1:2:3:4");
    EXPECT_EQ(time.exit_code, 2) << time.output;
    EXPECT_NE(time.output.find("--time 1:2:3:4: not a Slurm time"), std::string::npos);
    const fs::path spec = directory / "bad_slurm.json";
    std::ofstream(spec) << R"({"name": "bad", "base_scene": ")" << REMORA_SOURCE_DIR
                        << R"(/solver/scenes/drag_mach1.json", "axes": [],
                              "slurm": {"time": "two hours"}})";
    const Outcome field = run(slurm_run("'" + spec.string() + "'"));
    EXPECT_EQ(field.exit_code, 2) << field.output;
    EXPECT_NE(field.output.find("/slurm/time"), std::string::npos) << field.output;
    EXPECT_FALSE(fs::exists(directory / "sbatch_calls"));
}

// The SLURM_CONF of the cluster tests/slurm/local-cluster.sh started: $REMORA_SLURM_CONF, or
// the SLURM_CONF line of its env file.
std::string local_cluster_conf() {
    if (const char* given = std::getenv("REMORA_SLURM_CONF")) return given;
    std::ifstream env("/tmp/remora-slurm/env");
    for (std::string line; std::getline(env, line);)
        if (line.rfind("SLURM_CONF=", 0) == 0) return line.substr(11);
    return "";
}

// The real cluster, with a counting wrapper around the real sbatch.
class SlurmCluster : public SlurmTest {
protected:
    void SetUp() override {
        SlurmTest::SetUp();
        const std::string absent = cluster_absent();
        if (absent.empty()) return;
        if (std::getenv("REMORA_REQUIRE_SLURM")) FAIL() << absent;
        GTEST_SKIP() << absent;
    }
    // Why the cluster cannot be used; empty when it can.
    std::string cluster_absent() {
        const std::string conf = local_cluster_conf();
        if (conf.empty())
            return "no Slurm cluster: no REMORA_SLURM_CONF and no /tmp/remora-slurm/env (start "
                   "one with tests/slurm/local-cluster.sh start, as root)";
        if (!fs::exists(conf)) return "no Slurm cluster: " + conf + " does not exist";
        setenv("SLURM_CONF", conf.c_str(), 1);
        const Outcome sbatch = run("command -v sbatch");
        const Outcome sinfo = run("sinfo -h -o %t");
        if (sbatch.exit_code != 0 || sinfo.exit_code != 0)
            return "the Slurm cluster of " + conf + " does not answer: " + sinfo.output;
        const std::string real_sbatch = sbatch.output.substr(0, sbatch.output.find('\n'));
        write_script(directory / "bin/sbatch", "echo x >> '" +
                                                   (directory / "sbatch_calls").string() +
                                                   "'\nexec '" + real_sbatch + "' \"$@\"\n");
        return "";
    }
    // Every job's id with the numbers the paper's tables are made of, at full precision.
    static std::string numbers(const fs::path& db) {
        return scalar(db, "SELECT group_concat(line, char(10)) FROM (SELECT j.id || printf(' "
                          "%.17g %.17g %.17g %d', r.r_eff, r.r_eff_over_h_ij, r.energy_drift, "
                          "r.steps) AS line FROM jobs j JOIN results r ON r.job_id = j.id "
                          "ORDER BY j.id)");
    }
};

TEST_F(SlurmCluster, SmokeGivesTheSameJobsAndNumbersAsTheLocalBackend) {
    const fs::path local_database = directory / "local/remora.sqlite";
    const Outcome local = run(campaign(local_database) + " run smoke.json --quiet");
    ASSERT_EQ(local.exit_code, 0) << local.output;
    const Outcome slurm = run(slurm_run("smoke.json"));
    ASSERT_EQ(slurm.exit_code, 0) << slurm.output;
    std::printf("smoke campaign: %.1f s through the local backend, %.1f s through Slurm\n",
                local.seconds, slurm.seconds);
    EXPECT_EQ(lines_in(directory / "sbatch_calls"), 1);
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'done' AND slurm_job_id LIKE "
                    "'%\\_%' ESCAPE '\\' AND attempts = 1"),
              "4");
    const std::string expected = numbers(local_database);
    EXPECT_EQ(std::count(expected.begin(), expected.end(), '\n'), 3) << expected;
    EXPECT_EQ(numbers(database), expected);
    // A cache hit submits nothing.
    ASSERT_EQ(run(slurm_run("smoke.json")).exit_code, 0);
    EXPECT_EQ(lines_in(directory / "sbatch_calls"), 1);
}

TEST_F(SlurmCluster, FailingTaskIsRecordedFailedWithTheReason) {
    const Outcome outcome = run(slurm_run("'" + (fixtures / "failing.json").string() + "'"));
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    EXPECT_EQ(query("SELECT COUNT(*) FROM results"), "1");
    const std::string error = query("SELECT error_text FROM jobs WHERE status = 'failed'");
    EXPECT_NE(error.find("FAILED (reason NonZeroExitCode, exit code 3:0)"), std::string::npos)
        << error;
    EXPECT_NE(error.find("smoothing_length"), std::string::npos) << error; // the solver's words
}

TEST_F(SlurmCluster, CancelledTaskIsRecordedFailedWithTheReason) {
    setenv("REMORA_TEST_SOLVER_DELAY", "4", 1);
    const pid_t manager = start_manager();
    ASSERT_TRUE(wait_for("SELECT COUNT(*) > 0 FROM jobs WHERE status = 'running'", "1", 60));
    const std::string task =
        query("SELECT slurm_job_id FROM jobs WHERE status = 'running' LIMIT 1");
    ASSERT_EQ(run("scancel " + task).exit_code, 0);
    int status = 0;
    waitpid(manager, &status, 0);
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string error =
        query("SELECT error_text FROM jobs WHERE slurm_job_id = '" + task + "'");
    EXPECT_NE(error.find("Slurm task " + task + " CANCELLED"), std::string::npos) << error;
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'done'"), "3");
}

TEST_F(SlurmCluster, KilledManagerReattachesWithoutSubmittingTwice) {
    setenv("REMORA_TEST_SOLVER_DELAY", "3", 1);
    const pid_t manager = start_manager();
    // Killed once the array is recorded and a task runs; the tasks go on without it.
    ASSERT_TRUE(wait_for("SELECT COUNT(*) FROM jobs WHERE slurm_job_id IS NOT NULL", "4", 60));
    ASSERT_TRUE(wait_for("SELECT COUNT(*) > 0 FROM jobs WHERE status = 'running'", "1", 60));
    kill(manager, SIGKILL);
    waitpid(manager, nullptr, 0);
    unsetenv("REMORA_TEST_SOLVER_DELAY");
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'done'"), "0") << "not mid-array";
    const Outcome resumed = run(slurm_run("smoke.json"));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_EQ(lines_in(directory / "sbatch_calls"), 1) << "submitted twice";
    EXPECT_EQ(lines_in(directory / "calls"), 4) << "a job ran twice";
    EXPECT_EQ(query("SELECT COUNT(*) FROM jobs WHERE status = 'done' AND attempts = 1"), "4");
    EXPECT_EQ(query("SELECT COUNT(*) FROM results"), "4");
    EXPECT_EQ(query("PRAGMA integrity_check"), "ok");
}

} // namespace
