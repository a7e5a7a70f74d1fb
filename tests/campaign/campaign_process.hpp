#pragma once
// What the end-to-end campaign tests share: the binaries under test, a shell command's exit
// code and output, one value read from a campaign database, and a test directory with a
// stand-in solver.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace remora::campaign_test {

inline const std::string campaign_binary = REMORA_CAMPAIGN_BINARY;
inline const std::string solver_binary = REMORA_SOLVER_BINARY;
inline const std::filesystem::path fixtures =
    std::filesystem::path(REMORA_SOURCE_DIR) / "tests/fixtures/campaigns";

struct Outcome {
    int exit_code;
    std::string output; // stdout and stderr together
    double seconds;
};

Outcome run_shell(const std::string& command);

// One SQL value as text; "" when the query returns no row or NULL.
std::string scalar(const std::filesystem::path& database, const std::string& sql);

// A fresh directory per test, holding the database (remora.sqlite, runs/ beside it) and a
// stand-in solver: a shell script that counts its runs, can answer --version with
// $REMORA_TEST_SOLVER_VERSION and sleep $REMORA_TEST_SOLVER_DELAY seconds, and then execs the
// real solver.
class CampaignDirectory : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;

    // Rewrites the stand-in with shell lines run before the real solver on each `solver run`
    // ($1 = run, $2 = the scene, $4 = the run directory): how a test makes a solver hang, die
    // or fill the disk.
    void write_wrapper(const std::string& before_solver = "") const;
    // The campaign binary with these arguments.
    Outcome run(const std::string& arguments) const;
    // --db and --solver for this directory.
    std::string options() const;
    long solver_calls() const;
    // After every fault: the file is sound and holds exactly this many jobs and results.
    void expect_sound(long jobs, long results) const;

    std::filesystem::path directory, database, wrapper;
};

} // namespace remora::campaign_test
