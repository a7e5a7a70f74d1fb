// What the campaign manager tells its user is true and follows the conventions (issue 18): the
// exit code and the summary name failures from an earlier run until --retry-failed clears
// them; every query format reads back with Python's csv (or json) module, columns in SELECT
// order, duplicates kept; --where lists parameters and result columns; --db and --solver go
// after the subcommand too; a table marks its missing rows and exits 1; `campaign plan` shows
// every point, its state and what the missing ones will cost.
#include "campaign_process.hpp"
#include "remora_campaign/plan.hpp"
#include "remora_campaign/run_record.hpp"
#include "remora_campaign/tables.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using namespace remora::campaign_test;
using remora::testing::missing_phrases;

const fs::path tiny_scene = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/tiny_scene.json";

class CampaignReporting : public CampaignDirectory {
protected:
    void SetUp() override {
        CampaignDirectory::SetUp();
        nlohmann::json spec = {
            {"name", "reporting"},
            {"base_scene", tiny_scene.string()},
            {"axes", {{{"name", "seed"}, {"path", "/seed"}, {"values", {1, 2, 3}}}}},
            {"jobs", 2}};
        spec_file = directory / "reporting.json";
        std::ofstream(spec_file) << spec.dump(2);
    }
    Outcome run_campaign(const std::string& flags = "") const {
        return run(options() + " run '" + spec_file.string() + "' --quiet " + flags);
    }
    // The first `solver run` fails (exit 1), the others run.
    void fail_first_job() const {
        write_wrapper("[ \"$1\" = run ] && mkdir '" + (directory / "failed").string() +
                      "' 2>/dev/null && exit 1\n");
    }
    std::string id_of_seed(int seed) const {
        return scalar(database, "SELECT job_id FROM campaign_jobs WHERE coordinates_json = "
                                "'{\"seed\":" +
                                    std::to_string(seed) + "}'");
    }
    // What Python's csv module (delimiter given) or json module reads from a file: as JSON.
    nlohmann::json read_back(const fs::path& file, const std::string& format) const {
        const std::string reader =
            format == "json"
                ? "json.load(open(sys.argv[1]))"
                : "list(csv.reader(open(sys.argv[1], newline=''), delimiter=" +
                      std::string(format == "csv" ? "','" : "'\\t'") + ", strict=True))";
        const Outcome outcome = run_shell("/usr/bin/python3 -c \"import csv, json, sys; "
                                          "print(json.dumps(" +
                                          reader + "))\" '" + file.string() + "'");
        EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
        return nlohmann::json::parse(outcome.output);
    }
    // `campaign query ARGUMENTS --format FORMAT`, written to a file.
    fs::path query_to_file(const std::string& arguments, const std::string& format) const {
        const fs::path file = directory / ("query." + format);
        const Outcome outcome = run("query " + arguments + " --format " + format + " --db '" +
                                    database.string() + "' > '" + file.string() + "'");
        EXPECT_EQ(outcome.exit_code, 0) << outcome.output;
        return file;
    }
    fs::path spec_file;
};

TEST_F(CampaignReporting, FailuresFromAnEarlierRunKeepTheExitCodeNonZeroUntilRetried) {
    fail_first_job();
    EXPECT_EQ(run_campaign().exit_code, 1);
    const std::string failed = scalar(database, "SELECT id FROM jobs WHERE status = 'failed'");
    ASSERT_FALSE(failed.empty());
    const Outcome again = run(options() + " run '" + spec_file.string() + "'");
    EXPECT_EQ(again.exit_code, 1) << again.output;
    EXPECT_EQ(missing_phrases(again.output,
                              {"2/3 done", "2 cached, 1 failed", "1 job failed or timed out",
                               "failed " + failed, "--retry-failed"}),
              std::vector<std::string>{})
        << again.output;
    EXPECT_EQ(run_campaign("--retry-failed").exit_code, 0);
    EXPECT_EQ(run_campaign().exit_code, 0);
    expect_sound(3, 3);
}

TEST_F(CampaignReporting, EveryQueryFormatReadsBackWithPythonsCsvModule) {
    ASSERT_EQ(run_campaign().exit_code, 0);
    const std::string sql = "\"SELECT 'a,b' AS x, 'say \\\"hi\\\"' AS x, 'two' || char(10) || "
                            "'lines' AS y, 2 AS z\"";
    const nlohmann::json header = {"x", "x", "y", "z"};
    const nlohmann::json values = {"a,b", "say \"hi\"", "two\nlines", "2"};
    for (const std::string format : {"csv", "table"})
        EXPECT_EQ(read_back(query_to_file(sql, format), format), (nlohmann::json{header, values}))
            << format;
    const nlohmann::json json = read_back(query_to_file(sql, "json"), "json");
    EXPECT_EQ(json["columns"], header);
    EXPECT_EQ(json["rows"], (nlohmann::json{{"a,b", "say \"hi\"", "two\nlines", 2}}));

    // --where: the parameters and the result columns; the result's JSON only when asked.
    for (const std::string format : {"csv", "table"}) {
        const nlohmann::json rows = read_back(query_to_file("--where seed=2", format), format);
        ASSERT_EQ(rows.size(), 2u) << rows.dump();
        const std::vector<std::string> columns = rows[0];
        EXPECT_EQ(std::vector<std::string>(columns.begin(), columns.begin() + 3),
                  (std::vector<std::string>{"campaign", "job_id", "seed"}));
        EXPECT_EQ(rows[1][2], "2");
        EXPECT_NE(std::find(columns.begin(), columns.end(), "particles"), columns.end());
        EXPECT_EQ(std::find(columns.begin(), columns.end(), "result_json"), columns.end());
        EXPECT_EQ(std::find(columns.begin(), columns.end(), "coordinates"), columns.end());
    }
    const nlohmann::json with_json =
        read_back(query_to_file("--where seed=2 --result-json", "csv"), "csv");
    ASSERT_EQ(with_json.size(), 2u);
    EXPECT_EQ(with_json[0].back(), "result_json");
    EXPECT_EQ(nlohmann::json::parse(with_json[1].back().get<std::string>())["steps"], 2);
}

TEST_F(CampaignReporting, GlobalOptionsGoBeforeOrAfterTheSubcommand) {
    const Outcome after = run("run '" + spec_file.string() + "' --quiet " + options());
    EXPECT_EQ(after.exit_code, 0) << after.output;
    expect_sound(3, 3);
    const Outcome status = run("status reporting --db '" + database.string() + "'");
    EXPECT_EQ(status.exit_code, 0) << status.output;
    EXPECT_NE(status.output.find("done"), std::string::npos) << status.output;
    const Outcome query =
        run("query 'SELECT COUNT(*) AS n FROM results' --db '" + database.string() + "'");
    EXPECT_EQ(query.output, "n\n3\n");
}

TEST_F(CampaignReporting, TableMarksMissingRowsAndExitsOneUnlessAllowed) {
    ASSERT_EQ(run_campaign().exit_code, 0); // a database without any of table2's jobs
    const Outcome table = run("table table2.json --db '" + database.string() + "'");
    EXPECT_EQ(table.exit_code, 1) << table.output;
    EXPECT_EQ(missing_phrases(table.output, {"1/3,1,0.23,missing,",
                                             "9 rows of the table have no "
                                             "result",
                                             "mach=1/3 n_hot_factor=1"}),
              std::vector<std::string>{})
        << table.output;
    EXPECT_EQ(run("table table2.json --allow-missing --db '" + database.string() + "'").exit_code,
              0);
}

TEST(ComparisonTableMissing, ARowWithoutResultsIsMarkedAndListed) {
    remora::campaign::TableSpec table;
    table.paper = "paper.csv";
    table.rows["mach"] = {"mach", {}};
    const auto comparison = remora::campaign::comparison_table(
        table, "mach,r_eff_mpc\n1,0.1\n2,0.2\n", {{{{"mach", 1}}, {{"r_eff", 0.1}}}});
    EXPECT_EQ(comparison.csv, "mach,r_eff_mpc_paper,r_eff_mpc_remora,r_eff_mpc_scatter,r_eff_mpc_"
                              "relative_difference,seeds\n"
                              "1,0.1,0.1,,0,1\n"
                              "2,0.2,missing,,,0\n");
    EXPECT_EQ(comparison.missing_rows, std::vector<std::string>{"mach=2"});
}

TEST_F(CampaignReporting, PlanShowsEveryPointItsStateAndTheCostOfWhatWouldRun) {
    const Outcome no_database = run("plan '" + spec_file.string() + "' " + options());
    EXPECT_EQ(no_database.exit_code, 0) << no_database.output;
    EXPECT_NE(no_database.output.find("3 jobs: 3 missing"), std::string::npos)
        << no_database.output;
    EXPECT_NE(no_database.output.find("estimated cost: unknown"), std::string::npos);
    EXPECT_FALSE(fs::exists(database)) << "a plan writes nothing";

    ASSERT_EQ(run_campaign("--only 'seed=[1]'").exit_code, 0);
    fail_first_job();
    ASSERT_EQ(run_campaign("--only 'seed=[2]'").exit_code, 1);
    const std::string cached = id_of_seed(1), failed = id_of_seed(2);
    const Outcome plan = run("plan '" + spec_file.string() + "' " + options());
    EXPECT_EQ(plan.exit_code, 0) << plan.output;
    EXPECT_EQ(missing_phrases(plan.output,
                              {"state", "job id", "seed", "cached   -    " + cached,
                               "failed   -    " + failed, "missing  run  ",
                               "like job " + cached.substr(0, 12) + " (1 scene field differs)",
                               "3 jobs: 1 cached, 1 failed, 1 missing",
                               "campaign run would start 1 (1 missing)",
                               "estimated cost: ", "time per particle per step"}),
              std::vector<std::string>{})
        << plan.output;

    const Outcome dry_run =
        run(options() + " run '" + spec_file.string() + "' --dry-run --retry-failed");
    EXPECT_EQ(dry_run.exit_code, 0) << dry_run.output;
    EXPECT_NE(dry_run.output.find("failed   run  " + failed), std::string::npos) << dry_run.output;
    EXPECT_EQ(solver_calls(), 2) << "a dry run runs nothing";
    expect_sound(2, 1);

    setenv("REMORA_TEST_SOLVER_VERSION", "changed-code", 1);
    const Outcome stale = run("plan '" + spec_file.string() + "' " + options());
    unsetenv("REMORA_TEST_SOLVER_VERSION");
    EXPECT_NE(stale.output.find("stale    -    " + cached), std::string::npos) << stale.output;
}

// The estimate scales the nearest recorded run by the job's particle counts, t_end and h_min.
TEST(CostEstimate, ScalesTheNearestRunByParticlesAndSteps) {
    const nlohmann::json recorded_scene = {
        {"seed", 1},
        {"integrator", {{"t_end", 1.0}}},
        {"initial_conditions",
         {{"medium", {{"particles", 1000}}}, {"clump", {{"particles", 100}}}}}};
    const std::vector<remora::campaign::RecordedRun> runs = {
        {"far", nlohmann::json{{"other", 1}}.flatten(), 1.0, 10.0, 10.0},
        {"abcdef0123456789", recorded_scene.flatten(), 20.0, 1100.0, 300.0}};
    nlohmann::json scene = recorded_scene;
    scene["initial_conditions"]["medium"]["particles"] = 2100;
    scene["integrator"]["t_end"] = 1.5;
    const auto estimate = remora::campaign::estimate_cost(scene, runs);
    ASSERT_TRUE(estimate.has_value());
    EXPECT_DOUBLE_EQ(estimate->seconds, 20.0 * 2.0 * 1.5);
    EXPECT_EQ(estimate->basis,
              "like job abcdef012345 (2 scene fields differ; particles x2; steps x1.5)");
    // A floor half as long: twice the steps.
    nlohmann::json finer = scene;
    finer["sph"]["h_min"] = 0.01;
    std::vector<remora::campaign::RecordedRun> floored = runs;
    nlohmann::json floored_scene = recorded_scene;
    floored_scene["sph"]["h_min"] = 0.02;
    floored[1].flat_scene = floored_scene.flatten();
    EXPECT_DOUBLE_EQ(remora::campaign::estimate_cost(finer, floored)->seconds,
                     20.0 * 2.0 * 1.5 * 2.0);
    scene["integrator"]["max_steps"] = 150;
    EXPECT_DOUBLE_EQ(remora::campaign::estimate_cost(scene, runs)->seconds, 20.0 * 2.0 * 0.5);
    EXPECT_FALSE(remora::campaign::estimate_cost(scene, {}).has_value());
}

// The order jobs start in: a recorded run's estimate where there is one, else particles^(4/3)
// times t_end, so that a ×5 medium sorts before a ×1 one even in an empty database.
TEST(ExpectedCost, RanksBiggerAndLongerScenesFirstWithOrWithoutRecordedRuns) {
    auto scene_of = [](int medium_particles, double t_end) {
        return nlohmann::json{
            {"integrator", {{"t_end", t_end}}},
            {"initial_conditions",
             {{"medium", {{"particles", medium_particles}}}, {"clump", {{"particles", 100}}}}}};
    };
    using remora::campaign::expected_cost;
    EXPECT_DOUBLE_EQ(expected_cost(scene_of(1000, 2.0), {}), std::pow(1100.0, 4.0 / 3.0) * 2.0);
    EXPECT_GT(expected_cost(scene_of(5000, 1.0), {}), expected_cost(scene_of(1000, 1.0), {}));
    EXPECT_GT(expected_cost(scene_of(1000, 3.0), {}), expected_cost(scene_of(1000, 1.0), {}));
    const std::vector<remora::campaign::RecordedRun> runs = {
        {"abcdef0123456789", scene_of(1000, 1.0).flatten(), 20.0, 1100.0, 300.0}};
    EXPECT_DOUBLE_EQ(expected_cost(scene_of(1000, 1.0), runs), 20.0);
    EXPECT_GT(expected_cost(scene_of(5000, 1.0), runs), expected_cost(scene_of(1000, 1.0), runs));
}

TEST(ManifestDifferences, NameEachChangedMissingAndUnlistedFile) {
    const std::string recorded = "aa  result.json\nbb  snapshot_0000.hdf5\ncc  series.csv\n";
    const std::string found = "ab  result.json\ncc  series.csv\ndd  notes.txt\n";
    EXPECT_EQ(remora::campaign::manifest_differences(recorded, found),
              (std::vector<std::string>{"result.json changed", "snapshot_0000.hdf5 missing",
                                        "notes.txt not in the manifest"}));
    EXPECT_EQ(remora::campaign::manifest_differences(recorded, recorded),
              std::vector<std::string>{});
}

} // namespace
