// Faults a campaign must survive (issue 8), each ending with a sound database holding exactly
// the jobs and results expected: a solver that hangs (killed at the spec's timeout_s), a job
// that runs out of memory (memory_limit_mb, or SIGKILL as the kernel's OOM killer sends it),
// job directories on a read-only or full file system (before and during a run) and a database
// on one, and clocks that stand still or run backwards (ETA, stored wall times, job order).
// The jobs are the tiny test scene, milliseconds each, through the stand-in solver of
// campaign_process.hpp; the storage tests mount a tmpfs, which needs root.
#include "campaign_process.hpp"
#include "remora_campaign/progress.hpp"
#include "remora_campaign/store.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <sys/mount.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

using namespace remora::campaign_test;
using remora::campaign::CampaignProgress;
using remora::campaign::JobStatus;
using remora::campaign::Store;

const fs::path tiny_scene = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/tiny_scene.json";

// A tmpfs on `where`, unmounted when the guard goes out of scope, however the test ends.
class TmpfsMount {
public:
    // Empty when mounted; otherwise why not, for the test's skip message.
    std::optional<std::string> mount_on(const fs::path& where, const std::string& size) {
        fs::create_directories(where);
        if (::mount("tmpfs", where.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0)
            return std::string(std::strerror(errno));
        where_ = where;
        return std::nullopt;
    }
    // Empty when done; otherwise why not.
    std::string remount(bool read_only) const {
        const unsigned long flags = MS_REMOUNT | (read_only ? MS_RDONLY : 0);
        return ::mount(nullptr, where_.c_str(), nullptr, flags, nullptr) == 0
                   ? ""
                   : std::strerror(errno);
    }
    ~TmpfsMount() {
        if (!where_.empty()) ::umount2(where_.c_str(), MNT_DETACH);
    }

private:
    fs::path where_;
};

#define MOUNT_TMPFS_OR_SKIP(guard, where, size)                                                    \
    if (const auto why = (guard).mount_on(where, size))                                            \
    GTEST_SKIP() << "cannot mount a tmpfs on " << (where) << " (" << *why                          \
                 << "): the storage faults need root"

// Writes until the file system says it is full.
void fill_up(const fs::path& file) {
    std::ofstream filler(file, std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size()))
        filler.flush();
}

class CampaignFaults : public CampaignDirectory {
protected:
    // The tiny scene over three seeds, two jobs at a time, with the given fields added.
    fs::path write_spec(const nlohmann::json& fields = nlohmann::json::object(),
                        int seeds = 3) const {
        nlohmann::json spec = {{"name", "faults"},
                               {"base_scene", tiny_scene.string()},
                               {"axes", {{{"name", "seed"}, {"path", "/seed"}, {"values", {}}}}},
                               {"jobs", 2}};
        for (int seed = 1; seed <= seeds; ++seed)
            spec["axes"][0]["values"].push_back(seed);
        spec.merge_patch(fields);
        const fs::path file = directory / "faults.json";
        std::ofstream(file) << spec.dump(2);
        return file;
    }
    Outcome run_campaign(const fs::path& spec, const std::string& flags = "") const {
        return run(options() + " run '" + spec.string() + "' --quiet " + flags);
    }
    std::string jobs_with_status(const std::string& status) const {
        return scalar(database, "SELECT COUNT(*) FROM jobs WHERE status = '" + status + "'");
    }
    std::string error_of(const std::string& status) const {
        return scalar(database, "SELECT error_text FROM jobs WHERE status = '" + status + "'");
    }
    // A storage fault stopped the campaign: exit 1, a message with every phrase, and all its
    // jobs pending with nothing stored.
    void expect_stopped(const Outcome& outcome, const std::vector<std::string>& phrases,
                        long jobs) const {
        EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
        EXPECT_EQ(remora::testing::missing_phrases(outcome.output, phrases),
                  std::vector<std::string>{})
            << "in: " << outcome.output;
        expect_sound(jobs, 0);
        EXPECT_EQ(jobs_with_status("pending"), std::to_string(jobs));
    }
    // Once the fault is gone, the same command runs every job.
    void expect_completes(const fs::path& spec, long jobs) const {
        const Outcome later = run_campaign(spec);
        EXPECT_EQ(later.exit_code, 0) << later.output;
        expect_sound(jobs, jobs);
    }
};

TEST_F(CampaignFaults, HangingSolverIsKilledAtTheTimeoutAndTheCampaignGoesOn) {
    // The first solver started hangs, as the same process (exec), so its pid can be checked.
    write_wrapper("[ \"$1\" = run ] && mkdir '" + (directory / "hung").string() +
                  "' 2>/dev/null && echo $$ > '" + (directory / "hung.pid").string() +
                  "' && exec sleep 600\n");
    const fs::path spec = write_spec({{"timeout_s", 2}});
    const Outcome outcome = run_campaign(spec);
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    EXPECT_LT(outcome.seconds, 60.0);
    expect_sound(3, 2);
    EXPECT_EQ(jobs_with_status("timed_out"), "1");
    EXPECT_NE(error_of("timed_out").find("killed after the per-job timeout of 2 s (timeout_s)"),
              std::string::npos)
        << error_of("timed_out");
    pid_t hung = 0;
    std::ifstream(directory / "hung.pid") >> hung;
    ASSERT_GT(hung, 0);
    EXPECT_EQ(kill(hung, 0), -1) << "the hung solver " << hung << " still runs";
    EXPECT_EQ(errno, ESRCH);

    const Outcome retried = run_campaign(spec, "--retry-failed");
    EXPECT_EQ(retried.exit_code, 0) << retried.output;
    expect_sound(3, 3);
}

// A job whose finished run could not be ingested (its result from another solver version, as
// when the solver is rebuilt while a campaign runs) is failed; --retry-failed must run it
// afresh rather than offer the same run directory to the ingest again. The stand-in stamps
// each result with $REMORA_TEST_RESULT_VERSION (and writes the manifest again, as a solver of
// that version would have) and answers --version with $REMORA_TEST_SOLVER_VERSION.
TEST_F(CampaignFaults, RetriedJobWhoseResultWasRejectedRunsAfresh) {
    write_wrapper("if [ \"$1\" = run ]; then '" + solver_binary +
                  "' \"$@\" || exit $?; sed -i -E 's/(\"solver_version\": *\")[^\"]*/\\1'"
                  "\"$REMORA_TEST_RESULT_VERSION\"'/' \"$4/result.json\"; cd \"$4\" && "
                  "sha256sum $(ls | grep -v '^manifest.sha256$') > manifest.sha256; exit 0; fi\n");
    const fs::path spec = write_spec();
    setenv("REMORA_TEST_SOLVER_VERSION", "two", 1);
    setenv("REMORA_TEST_RESULT_VERSION", "one", 1);
    const Outcome rejected = run_campaign(spec);
    EXPECT_EQ(rejected.exit_code, 1) << rejected.output;
    expect_sound(3, 0);
    EXPECT_EQ(jobs_with_status("failed"), "3");
    EXPECT_NE(error_of("failed").find("not the expected two"), std::string::npos)
        << error_of("failed");
    setenv("REMORA_TEST_RESULT_VERSION", "two", 1);
    const Outcome retried = run_campaign(spec, "--retry-failed");
    unsetenv("REMORA_TEST_SOLVER_VERSION");
    unsetenv("REMORA_TEST_RESULT_VERSION");
    EXPECT_EQ(retried.exit_code, 0) << retried.output;
    expect_sound(3, 3);
    EXPECT_EQ(solver_calls(), 6);
}

TEST_F(CampaignFaults, JobBeyondTheMemoryLimitIsRecordedAsOutOfMemory) {
    // The stand-in notes the limit it runs under (KiB); the real solver it execs inherits it.
    write_wrapper("[ \"$1\" = run ] && ulimit -v >> '" + (directory / "limits").string() + "'\n");
    // The second particle mass makes a lattice of 5e9 particles, far beyond 256 MiB: the solver
    // refuses it from its memory estimate under the RLIMIT_AS the limit sets (issue 18).
    const fs::path spec = write_spec({{"memory_limit_mb", 256},
                                      {"axes",
                                       {{{"name", "mass"},
                                         {"path", "/initial_conditions/particle_mass"},
                                         {"values", {3.0517578125e-05, 3.0517578125e-12}}}}}});
    const Outcome outcome = run_campaign(spec);
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    expect_sound(2, 1);
    EXPECT_EQ(jobs_with_status("failed"), "1");
    const std::string error = error_of("failed");
    EXPECT_NE(error.find("solver exited with code 2 (memory_limit_mb 256): error: "),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("scene.json needs an estimated "), std::string::npos) << error;
    EXPECT_NE(error.find("is available (RLIMIT_AS of 256 MiB"), std::string::npos) << error;
    std::ifstream limits(directory / "limits");
    for (std::string limit; std::getline(limits, limit);)
        EXPECT_EQ(limit, std::to_string(256 * 1024));
    EXPECT_EQ(solver_calls(), 2);
}

// The kernel's OOM killer ends a process with SIGKILL, which the manager did not send.
TEST_F(CampaignFaults, SolverKilledAsByTheOomKillerIsRecordedWithTheReason) {
    write_wrapper("[ \"$1\" = run ] && mkdir '" + (directory / "killed").string() +
                  "' 2>/dev/null && kill -9 $$\n");
    const Outcome outcome = run_campaign(write_spec());
    EXPECT_EQ(outcome.exit_code, 1) << outcome.output;
    expect_sound(3, 2);
    EXPECT_NE(error_of("failed").find("solver killed by signal 9 (SIGKILL; out of memory?)"),
              std::string::npos)
        << error_of("failed");
}

TEST_F(CampaignFaults, ReadOnlyRunsDirectoryStopsTheCampaignUntilItIsWritable) {
    TmpfsMount runs;
    MOUNT_TMPFS_OR_SKIP(runs, directory / "runs", "4m");
    ASSERT_EQ(runs.remount(true), "");
    const fs::path spec = write_spec();
    expect_stopped(run_campaign(spec),
                   {"cannot create the job directory " + (directory / "runs").string(),
                    "Read-only file system", "its unfinished jobs are pending"},
                   3);
    EXPECT_EQ(solver_calls(), 0);
    ASSERT_EQ(runs.remount(false), "");
    expect_completes(spec, 3);
}

TEST_F(CampaignFaults, FullRunsDirectoryStopsTheCampaignUntilThereIsSpace) {
    TmpfsMount runs;
    MOUNT_TMPFS_OR_SKIP(runs, directory / "runs", "4m");
    fill_up(directory / "runs" / "filler");
    const fs::path spec = write_spec();
    expect_stopped(run_campaign(spec),
                   {"cannot write " + (directory / "runs").string(), "No space left on device"}, 3);
    fs::remove(directory / "runs" / "filler");
    expect_completes(spec, 3);
}

// The disk fills while the first solver runs: its failure is the file system's, not the job's,
// so the job is not recorded failed but stays pending, and no further job starts.
TEST_F(CampaignFaults, RunsDirectoryFillingUpMidRunLeavesTheJobsPending) {
    TmpfsMount runs;
    MOUNT_TMPFS_OR_SKIP(runs, directory / "runs", "4m");
    const fs::path filler = directory / "runs" / "filler", filled = directory / "filled";
    write_wrapper("[ \"$1\" = run ] && [ ! -e '" + filled.string() + "' ] && touch '" +
                  filled.string() + "' && dd if=/dev/zero of='" + filler.string() +
                  "' bs=4k 2>/dev/null\n");
    const fs::path spec = write_spec({{"jobs", 1}});
    expect_stopped(run_campaign(spec),
                   {"the file system holding " + (directory / "runs").string(), "is full"}, 3);
    EXPECT_EQ(solver_calls(), 1);
    fs::remove(filler);
    expect_completes(spec, 3);
}

// The whole results directory, database and runs, on a file system that turns read-only and
// then fills up: each time an error naming the database, and nothing lost or half-written.
TEST_F(CampaignFaults, DatabaseOnAReadOnlyOrFullResultsDirectoryStaysIntact) {
    TmpfsMount results;
    MOUNT_TMPFS_OR_SKIP(results, directory / "results", "8m");
    database = directory / "results" / "remora.sqlite";
    expect_completes(write_spec(), 3);
    const fs::path more = write_spec(nlohmann::json::object(), 4);
    const std::string named = "SQLite error in " + database.string();

    ASSERT_EQ(results.remount(true), "");
    const Outcome read_only = run_campaign(more);
    EXPECT_NE(read_only.exit_code, 0);
    EXPECT_EQ(remora::testing::missing_phrases(read_only.output, {named, "Read-only file system"}),
              std::vector<std::string>{})
        << "in: " << read_only.output;
    ASSERT_EQ(results.remount(false), "");
    expect_sound(3, 3);

    fill_up(directory / "results" / "filler");
    const Outcome full = run_campaign(more);
    EXPECT_NE(full.exit_code, 0);
    EXPECT_EQ(remora::testing::missing_phrases(full.output, {named, "is full"}),
              std::vector<std::string>{})
        << "in: " << full.output;
    fs::remove(directory / "results" / "filler");
    expect_sound(3, 3);
    expect_completes(more, 4);
}

// A clock for CampaignProgress that the test sets.
struct SetClock {
    std::chrono::steady_clock::time_point now{};
    CampaignProgress::Clock clock() {
        return [this] { return now; };
    }
};

void expect_plain_durations(const std::string& text) {
    for (const char* wrong : {"nan", "inf", "-"})
        EXPECT_EQ(text.find(wrong), std::string::npos) << "'" << wrong << "' in: " << text;
}

TEST(CampaignProgressClock, IdenticalTimestampsGiveAZeroEtaNotADivisionByZero) {
    SetClock time;
    CampaignProgress progress("faults", 4, 0, 0, 2, false, time.clock());
    EXPECT_NE(progress.line().find("ETA unknown"), std::string::npos) << progress.line();
    progress.started();
    progress.started();
    progress.finished(true, 0.0);
    progress.finished(true, 0.0);
    EXPECT_NE(progress.line().find("2/4 done, 0 running, 0 cached, 0 failed, ETA 0s"),
              std::string::npos)
        << progress.line();
    EXPECT_NE(progress.summary().find("in 0s"), std::string::npos) << progress.summary();
    expect_plain_durations(progress.line() + progress.summary());
}

TEST(CampaignProgressClock, AClockGoingBackwardsGivesNoNegativeTimes) {
    SetClock time;
    time.now += std::chrono::hours(1);
    CampaignProgress progress("faults", 4, 0, 0, 2, false, time.clock());
    progress.finished(true, 10.0);
    progress.finished(false, -5.0); // a duration measured across a clock set back
    progress.finished(true, std::numeric_limits<double>::quiet_NaN());
    time.now -= std::chrono::minutes(30);
    // Only the 10 s job counts: 10 s over 3 jobs, 1 left, 2 at a time.
    EXPECT_NE(progress.line().find("ETA 2s"), std::string::npos) << progress.line();
    EXPECT_NE(progress.summary().find("in 0s"), std::string::npos) << progress.summary();
    expect_plain_durations(progress.line() + progress.summary());
}

class StoreClock : public CampaignDirectory {
protected:
    Store store_with_jobs(const std::vector<std::string>& ids) const {
        Store store = Store::open(database);
        store.add_campaign("faults", "{}");
        std::vector<remora::campaign::JobRow> rows;
        for (const std::string& id : ids) {
            remora::campaign::JobRow row;
            row.id = id;
            row.scene_json = "{}";
            rows.push_back(row);
        }
        store.add_jobs("faults", rows);
        return store;
    }
};

// Jobs come back in the grid's order, whatever their timestamps say: equal to the millisecond,
// or finishing "before" they started.
TEST_F(StoreClock, JobOrderDoesNotDependOnTimestamps) {
    Store store = store_with_jobs({"z", "a", "m"});
    for (const char* id : {"z", "a", "m"}) {
        store.mark_running(id, "host", 1.7e9);
        store.mark_failed(id, JobStatus::failed, "test", 0.0);
    }
    store.query("UPDATE jobs SET finished_at = '2024-01-01T00:00:00.000Z'");
    const auto order = [&] {
        std::string ids;
        for (const auto& row : store.jobs("faults", "v"))
            ids += row.id;
        return ids;
    };
    EXPECT_EQ(order(), "zam");
    store.query("UPDATE jobs SET started_at = '2030-01-01T00:00:00.000Z'");
    EXPECT_EQ(order(), "zam");
    EXPECT_EQ(store.integrity_check(), "ok");
}

// A wall time measured from a start the clock has since gone back past would be negative: the
// solver's own account of its wall time is taken instead.
TEST_F(StoreClock, IngestAfterTheClockWentBackStoresTheSolversWallTime) {
    Store store = store_with_jobs({"a"});
    const double in_an_hour =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() +
        3600.0;
    store.mark_running("a", "host", in_an_hour);
    const fs::path run = directory / "run";
    fs::create_directories(run);
    fs::copy_file(fs::path(REMORA_SOURCE_DIR) / "results/drag/m1/result.json", run / "result.json");
    store.ingest("a", run, "");
    const auto state = store.state("a");
    EXPECT_EQ(state.status, JobStatus::done);
    ASSERT_TRUE(state.wall_time_s.has_value());
    EXPECT_DOUBLE_EQ(*state.wall_time_s, 20.555275579);
    EXPECT_EQ(store.integrity_check(), "ok");
}

} // namespace
