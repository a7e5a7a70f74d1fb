// campaign: grids of solver runs, cached in SQLite, and the paper's tables from them.
//   campaign run SPEC [--db FILE] [--jobs N] [--only AXIS=VALUES] [--rerun-stale]
//                [--retry-failed] [--quiet] [--backend local|slurm] [--partition P]
//                [--time T] [--mem-per-cpu M] [--poll-seconds S]
//   campaign status [CAMPAIGN] [--db FILE]
//   campaign query "SQL" | --where KEY=VALUE [--format csv|json|table] [--db FILE]
//   campaign table SPEC [--csv FILE] [--db FILE]
//   campaign export JOB_ID [--db FILE]
// Exit codes: 0 done, 1 some jobs failed or another error, 2 bad input.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/commands.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
    using namespace remora::campaign;
    CLI::App app{
        "remora campaign manager: grids of solver runs, a SQLite cache, the paper's tables"};
    app.require_subcommand(1);
    CommonOptions common;
    app.add_option("--db", common.database, "Results database")->capture_default_str();
    app.add_option("--solver", common.solver, "The solver binary (default: beside this one)");

    RunOptions run_options;
    CLI::App* run = app.add_subcommand("run", "Run a campaign's missing jobs and cache them");
    run->add_option("spec", run_options.spec,
                    "Campaign JSON (a bare name looks in campaign/specs/)")
        ->required();
    run->add_option("--jobs", run_options.jobs, "Solver processes at once (default: the spec's)");
    run->add_flag("--rerun-stale", run_options.rerun_stale,
                  "Rerun results of another solver version");
    run->add_flag("--retry-failed", run_options.retry_failed, "Rerun failed and timed-out jobs");
    run->add_flag("--quiet", run_options.quiet, "No progress line");
    run->add_option("--only", run_options.only,
                    "AXIS=VALUES: only the points whose axis takes one of these values (a JSON "
                    "value or array; repeatable)");
    run->add_option("--backend", run_options.backend,
                    "local: solver processes here; slurm: one Slurm job array")
        ->check(CLI::IsMember({"local", "slurm"}))
        ->capture_default_str();
    run->add_option("--partition", run_options.slurm.partition,
                    "Slurm partition (default: the spec's, else the cluster's)");
    run->add_option("--time", run_options.slurm.time,
                    "Slurm time limit per job (default: the spec's, else its timeout_s)");
    run->add_option("--mem-per-cpu", run_options.slurm.mem_per_cpu,
                    "Slurm memory per CPU, e.g. 2G (default: the spec's, else 1G)");
    run->add_option("--poll-seconds", run_options.poll_seconds,
                    "Seconds between two looks at the Slurm queue")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();

    std::string status_campaign;
    CLI::App* status = app.add_subcommand("status", "Jobs by state, per campaign");
    status->add_option("campaign", status_campaign, "Only this campaign");

    QueryOptions query_options;
    CLI::App* query = app.add_subcommand("query", "Query the database (read-only)");
    query->add_option("sql", query_options.sql, "An SQL statement");
    query->add_option("--where", query_options.where, "KEY=VALUE on a job's grid coordinates");
    query->add_option("--format", query_options.format, "csv, json or table")
        ->check(CLI::IsMember({"csv", "json", "table"}));

    TableOptions table_options;
    CLI::App* table = app.add_subcommand("table", "The paper's table from the database");
    table->add_option("spec", table_options.spec, "Campaign JSON with a table section")->required();
    table->add_option("--csv", table_options.csv, "Write the comparison here");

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
    try {
        if (*run) return run_campaign(common, run_options);
        if (*status) return show_status(common, status_campaign);
        if (*query) return run_query(common, query_options);
        if (*table) return write_table(common, table_options);
        return export_job(common, job_id);
    } catch (const remora::SpecError& error) {
        std::cerr << "error: " << error.what() << '\n';
        return 2;
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << '\n';
        return 1;
    }
}
