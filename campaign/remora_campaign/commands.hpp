#pragma once
// The campaign subcommands, one function each, called by campaign/main.cpp.
#include "remora_campaign/slurm_resources.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace remora::campaign {

struct CommonOptions {
    std::filesystem::path database = "results/remora.sqlite";
    std::filesystem::path solver;  // empty: the solver beside this program
    std::filesystem::path program; // argv[0]
};

struct RunOptions {
    std::string spec;
    int jobs = 0; // 0: the spec's
    bool rerun_stale = false;
    bool retry_failed = false;
    bool quiet = false;
    // AXIS=VALUES (a JSON value or array): run only the points whose AXIS takes one of them.
    std::vector<std::string> only;
    std::string backend = "local";    // or "slurm"
    SlurmResources slurm{"", "", ""}; // --partition, --time, --mem-per-cpu; empty: not given
    double poll_seconds = 5.0;        // between two looks at the Slurm queue
    bool dry_run = false;             // `campaign plan`: show what would run, run nothing
};

struct QueryOptions {
    std::string sql;
    std::vector<std::string> where;
    std::string format = "table";
    bool result_json = false; // --where: also each row's whole result.json
};

struct TableOptions {
    std::string spec;
    std::filesystem::path csv;
    bool allow_missing = false; // exit 0 even when cells have no result
};

// Exit 1 when any of the campaign's points is failed or timed out, from this run or an earlier
// one; with dry_run, prints the plan and runs nothing.
int run_campaign(const CommonOptions& common, const RunOptions& options);
int show_status(const CommonOptions& common, const std::string& campaign);
int run_query(const CommonOptions& common, const QueryOptions& options);
// Exit 1 when a row of the table has no result, unless allow_missing.
int write_table(const CommonOptions& common, const TableOptions& options);
// Checks every ingested result's files (a campaign's, with spec) against the manifest the
// database keeps, records what is damaged and lists it; exit 1 when anything is.
int verify_runs(const CommonOptions& common, const std::string& spec);
int export_job(const CommonOptions& common, const std::string& job_id);

} // namespace remora::campaign
