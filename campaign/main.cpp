// campaign: grids of solver runs, cached in SQLite, and the paper's tables from them.
//   campaign run SPEC [--jobs N] [--only AXIS=VALUES] [--rerun-stale] [--retry-failed]
//                [--dry-run] [--quiet] [--backend local|slurm] [--partition P] [--time T]
//                [--mem-per-cpu M] [--poll-seconds S]
//   campaign plan SPEC [the options of run]       (= run --dry-run)
//   campaign status [CAMPAIGN]
//   campaign query "SQL" | --where KEY=VALUE [--result-json] [--format csv|json|table]
//   campaign table SPEC [--csv FILE] [--allow-missing]
//   campaign verify [SPEC]
//   campaign export JOB_ID
// --db FILE and --solver FILE go before or after the subcommand.
// Exit codes: 0 done; 1 a job of the campaign is failed or timed out (from this run or an
// earlier one), a table has missing rows, verify found damage, or another error; 2 bad input.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

using namespace remora::campaign;

// run and plan take the same options: a plan shows what the same run would do.
void add_run_options(CLI::App& command, RunOptions& options) {
    command
        .add_option("spec", options.spec, "Campaign JSON (a bare name looks in study/campaigns/)")
        ->required();
    command.add_option("--jobs", options.jobs, "Solver processes at once (default: the spec's)");
    command.add_flag("--rerun-stale", options.rerun_stale,
                     "Rerun results of another solver version");
    command.add_flag("--retry-failed", options.retry_failed, "Rerun failed and timed-out jobs");
    command.add_flag("--quiet", options.quiet, "No progress line");
    command.add_option("--only", options.only,
                       "AXIS=VALUES: only the points whose axis takes one of these values (a "
                       "JSON value or array; repeatable)");
    command
        .add_option("--backend", options.backend,
                    "local: solver processes here; slurm: one Slurm job array")
        ->check(CLI::IsMember({"local", "slurm"}))
        ->capture_default_str();
    command.add_option("--partition", options.slurm.partition,
                       "Slurm partition (default: the spec's, else the cluster's)");
    command.add_option("--time", options.slurm.time,
                       "Slurm time limit per job (default: the spec's, else its timeout_s)");
    command.add_option("--mem-per-cpu", options.slurm.mem_per_cpu,
                       "Slurm memory per CPU, e.g. 2G (default: the spec's, else 1G)");
    command
        .add_option("--poll-seconds", options.poll_seconds,
                    "Seconds between two looks at the Slurm queue")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "remora campaign manager: grids of solver runs, a SQLite cache, the paper's tables"};
    app.require_subcommand(1);
    // Options a subcommand does not know go up to here: --db and --solver are accepted before
    // or after the subcommand, as git and sbatch accept theirs.
    app.fallthrough();
    CommonOptions common;
    app.add_option("--db", common.database, "Results database")->capture_default_str();
    app.add_option("--solver", common.solver, "The solver binary (default: beside this one)");

    RunOptions run_options;
    CLI::App* run = app.add_subcommand("run", "Run a campaign's missing jobs and cache them");
    add_run_options(*run, run_options);
    run->add_flag("--dry-run", run_options.dry_run,
                  "Show what would run and what it would cost (campaign plan); run nothing");

    RunOptions plan_options;
    CLI::App* plan = app.add_subcommand(
        "plan", "Every point with its job id and state, what a run would start and its cost");
    add_run_options(*plan, plan_options);

    std::string status_campaign;
    CLI::App* status = app.add_subcommand("status", "Jobs by state, per campaign");
    status->add_option("campaign", status_campaign, "Only this campaign");

    QueryOptions query_options;
    CLI::App* query = app.add_subcommand("query", "Query the database (read-only)");
    query->add_option("sql", query_options.sql, "An SQL statement");
    query->add_option("--where", query_options.where,
                      "KEY=VALUE on a job's grid coordinates: its parameters and result columns");
    query->add_flag("--result-json", query_options.result_json,
                    "With --where: also each row's whole result.json");
    query->add_option("--format", query_options.format, "csv, json or table")
        ->check(CLI::IsMember({"csv", "json", "table"}));

    TableOptions table_options;
    CLI::App* table = app.add_subcommand("table", "The paper's table from the database");
    table->add_option("spec", table_options.spec, "Campaign JSON with a table section")->required();
    table->add_option("--csv", table_options.csv, "Write the comparison here");
    table->add_flag("--allow-missing", table_options.allow_missing,
                    "Exit 0 even when rows of the table have no result");

    std::string verify_spec;
    CLI::App* verify = app.add_subcommand(
        "verify", "Check every ingested run's files against the database; list any damage");
    verify->add_option("spec", verify_spec, "Only this campaign's runs");

    std::string job_id;
    CLI::App* exported = app.add_subcommand("export", "Print a job's scene, to rerun by hand");
    exported->add_option("job_id", job_id, "The job's id")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        const int code = app.exit(error);
        return code == 0 ? 0 : 2;
    }
    common.program = argv[0];
    plan_options.dry_run = true;
    try {
        if (*run) return run_campaign(common, run_options);
        if (*plan) return run_campaign(common, plan_options);
        if (*status) return show_status(common, status_campaign);
        if (*query) return run_query(common, query_options);
        if (*table) return write_table(common, table_options);
        if (*verify) return verify_runs(common, verify_spec);
        return export_job(common, job_id);
    } catch (const remora::SpecError& error) {
        std::cerr << "error: " << error.what() << '\n';
        return 2;
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << '\n';
        return 1;
    }
}
