#include "remora_campaign/commands.hpp"

#include "remora/files/output_directory.hpp"
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/job_directory.hpp"
#include "remora_campaign/run_record.hpp"
#include "remora_campaign/store.hpp"
#include "remora_campaign/tables.hpp"
#include "remora_campaign/work_directory_lock.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

std::string cell_text(const nlohmann::json& value) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_null()) return "";
    return value.dump();
}

// RFC 4180: a field holding the separator, a quote or a line break is quoted, its quotes
// doubled. The table format quotes the same way around tabs, so that both read back with
// Python's csv module.
std::string field(const std::string& text, char separator) {
    if (text.find_first_of(std::string{separator, '"', '\r', '\n'}) == std::string::npos)
        return text;
    std::string quoted = "\"";
    for (const char c : text)
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

void print_record(const std::vector<std::string>& fields, char separator,
                  std::string_view line_end) {
    for (std::size_t column = 0; column < fields.size(); ++column)
        std::cout << (column ? std::string(1, separator) : "") << field(fields[column], separator);
    std::cout << line_end;
}

// json: {"columns": [...], "rows": [[...], ...]}, which keeps the column order and names
// that two columns share; csv: RFC 4180, CRLF line ends; table: tab-separated.
void print_rows(const QueryResult& result, const std::string& format) {
    if (format == "json") {
        std::cout << nlohmann::json{{"columns", result.columns}, {"rows", result.rows}}.dump(2)
                  << '\n';
        return;
    }
    const char separator = format == "csv" ? ',' : '\t';
    const std::string_view line_end = format == "csv" ? "\r\n" : "\n";
    print_record(result.columns, separator, line_end);
    for (const auto& row : result.rows) {
        std::vector<std::string> cells;
        for (const nlohmann::json& value : row)
            cells.push_back(cell_text(value));
        print_record(cells, separator, line_end);
    }
}

std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text)
        out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

// The rows --where selects: campaign, job id, the grid coordinates (one column in their place
// for now), the solver version, the result columns, what is known to be damaged, and with
// --result-json the whole result.json.
std::string where_sql(Store& store, const QueryOptions& options) {
    std::string sql = "SELECT c.campaign, j.id AS job_id, c.coordinates_json, r.solver_version";
    for (const ResultColumn& column : result_columns())
        sql += ", r." + std::string(column.name);
    if (store.records_file_checks()) sql += ", r.damage";
    if (options.result_json) sql += ", r.result_json";
    sql += " FROM results r JOIN jobs j ON j.id = r.job_id JOIN campaign_jobs c ON c.job_id = j.id";
    for (std::size_t k = 0; k < options.where.size(); ++k) {
        const auto equals = options.where[k].find('=');
        if (equals == std::string::npos)
            throw SpecError("--where " + options.where[k] + ": expected KEY=VALUE");
        const std::string key = options.where[k].substr(0, equals);
        const std::string value = options.where[k].substr(equals + 1);
        // Coordinates are stored as JSON: compare as text, so that 1 and "1" both match.
        sql += (k ? " AND " : " WHERE ") + std::string("CAST(json_extract(c.coordinates_json, ") +
               quoted("$." + key) + ") AS TEXT) = " + quoted(value);
    }
    return sql + " ORDER BY c.campaign, c.rowid";
}

// The coordinates column becomes one column per parameter, in the order they first appear.
QueryResult with_parameters(const QueryResult& result) {
    const auto at = std::find(result.columns.begin(), result.columns.end(), "coordinates_json");
    const auto position = static_cast<std::size_t>(at - result.columns.begin());
    std::vector<nlohmann::json> coordinates;
    std::vector<std::string> parameters;
    for (const auto& row : result.rows) {
        coordinates.push_back(nlohmann::json::parse(row[position].get<std::string>()));
        for (const auto& [name, value] : coordinates.back().items())
            if (std::find(parameters.begin(), parameters.end(), name) == parameters.end())
                parameters.push_back(name);
    }
    QueryResult expanded;
    expanded.columns = result.columns;
    expanded.columns.erase(expanded.columns.begin() + static_cast<std::ptrdiff_t>(position));
    expanded.columns.insert(expanded.columns.begin() + static_cast<std::ptrdiff_t>(position),
                            parameters.begin(), parameters.end());
    for (std::size_t row = 0; row < result.rows.size(); ++row) {
        std::vector<nlohmann::json> values = result.rows[row];
        values.erase(values.begin() + static_cast<std::ptrdiff_t>(position));
        std::vector<nlohmann::json> parameter_values;
        for (const std::string& name : parameters)
            parameter_values.push_back(coordinates[row].value(name, nlohmann::json()));
        values.insert(values.begin() + static_cast<std::ptrdiff_t>(position),
                      parameter_values.begin(), parameter_values.end());
        expanded.rows.push_back(std::move(values));
    }
    return expanded;
}

// A query never serves a damaged result without saying so.
void warn_of_damage(Store& store) {
    if (const long long damaged = store.damaged_results(); damaged > 0)
        std::cerr << "warning: " << damaged << " results in " << store.file().string()
                  << " have damaged files (their results.damage says what; `campaign verify` "
                     "checks again, `campaign run` reruns them)\n";
}

std::string read_file(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

std::string joined(const std::vector<std::string>& parts) {
    std::string text;
    for (const std::string& part : parts)
        text += (text.empty() ? "" : ", ") + part;
    return text;
}

// What is wrong with an ingested run's files now, against what the database recorded at
// ingest: its manifest, or for a result ingested before manifests, result.json itself.
std::optional<std::string> damage_of(const fs::path& run_directory, const IngestedRun& run) {
    if (!fs::is_directory(run_directory))
        return "run directory " + run_directory.string() + " missing";
    std::vector<std::string> differences;
    try {
        if (run.manifest) {
            differences = manifest_differences(*run.manifest, directory_manifest(run_directory));
            const fs::path manifest_file = run_directory / manifest_file_name;
            if (!fs::exists(manifest_file))
                differences.push_back(std::string(manifest_file_name) + " missing");
            else if (read_file(manifest_file) != *run.manifest)
                differences.push_back(std::string(manifest_file_name) + " changed");
        } else if (!fs::exists(run_directory / "result.json")) {
            differences.push_back("result.json missing");
        } else if (read_file(run_directory / "result.json") != run.result_json) {
            differences.push_back("result.json changed");
        }
    } catch (const std::exception& error) {
        differences.push_back(error.what());
    }
    if (differences.empty()) return std::nullopt;
    return joined(differences) + " (in " + run_directory.string() + ")";
}

} // namespace

// Jobs by state, in the order a job goes through them; a pending job that Slurm holds is
// queued, and each state lists the Slurm tasks of its jobs (none for local runs).
int show_status(const CommonOptions& common, const std::string& campaign) {
    Store store = Store::open_read_only(common.database);
    std::string jobs =
        "SELECT c.campaign, CASE WHEN j.status = 'pending' AND j.slurm_job_id IS NOT NULL THEN "
        "'queued' ELSE j.status END AS status, j.slurm_job_id AS task FROM campaign_jobs c "
        "JOIN jobs j ON j.id = c.job_id";
    if (!campaign.empty()) jobs += " WHERE c.campaign = " + quoted(campaign);
    const std::string sql =
        "SELECT campaign, status, COUNT(*) AS jobs, COALESCE(group_concat(task, ' "
        "'), '') AS slurm_job_ids FROM (" +
        jobs +
        ") GROUP BY campaign, status ORDER BY campaign, "
        "instr('pending queued running done failed timed_out', status)";
    print_rows(store.query(sql), "table");
    return 0;
}

int run_query(const CommonOptions& common, const QueryOptions& options) {
    if (!options.sql.empty() && !options.where.empty())
        throw SpecError("query: give an SQL statement or --where, not both");
    if (options.result_json && !options.sql.empty())
        throw SpecError("query: --result-json goes with --where, not with an SQL statement");
    Store store = Store::open_read_only(common.database);
    warn_of_damage(store);
    if (!options.sql.empty()) {
        print_rows(store.query(options.sql), options.format);
        return 0;
    }
    print_rows(with_parameters(store.query(where_sql(store, options))), options.format);
    return 0;
}

int write_table(const CommonOptions& common, const TableOptions& options) {
    const CampaignSpec spec = load_campaign(find_campaign_file(options.spec));
    if (!spec.table) throw SpecError(spec.file.string() + ": has no table section");
    Store store = Store::open_read_only(common.database);
    // A damaged result is left out: the table would otherwise serve it without saying so.
    const std::string sound = store.records_file_checks() ? " AND r.damage IS NULL" : "";
    const QueryResult rows = store.query(
        "SELECT c.coordinates_json, r.* FROM results r JOIN jobs j ON j.id = r.job_id JOIN "
        "campaign_jobs c ON c.job_id = j.id WHERE c.campaign = " +
        quoted(spec.name) + sound);
    std::vector<ResultRow> results;
    for (std::size_t row = 0; row < rows.rows.size(); ++row)
        results.push_back(
            {nlohmann::json::parse(rows.at(row, "coordinates_json").get<std::string>()),
             rows.object(row)});
    std::ifstream paper(spec.table->paper);
    if (!paper) throw SpecError(spec.table->paper.string() + ": cannot open the paper's table");
    std::ostringstream paper_text;
    paper_text << paper.rdbuf();
    const ComparisonTable table = comparison_table(*spec.table, paper_text.str(), results);
    if (options.csv.empty()) {
        std::cout << table.csv;
    } else {
        if (options.csv.has_parent_path()) fs::create_directories(options.csv.parent_path());
        const fs::path partial = options.csv.string() + ".partial";
        std::ofstream(partial) << table.csv;
        fs::rename(partial, options.csv);
        std::cerr << "wrote " << options.csv << '\n';
    }
    warn_of_damage(store);
    if (table.missing_rows.empty()) return 0;
    std::cerr << spec.name << ": " << table.missing_rows.size()
              << " rows of the table have no result in " << common.database.string()
              << " (their cells say missing): " << joined(table.missing_rows) << "; `campaign run "
              << options.spec << "` runs them"
              << (options.allow_missing ? "" : " (--allow-missing: exit 0 all the same)") << '\n';
    return options.allow_missing ? 0 : 1;
}

int verify_runs(const CommonOptions& common, const std::string& spec) {
    const std::string campaign = spec.empty() ? "" : load_campaign(find_campaign_file(spec)).name;
    if (!fs::exists(common.database))
        throw std::runtime_error("database " + common.database.string() + " does not exist");
    Store store = Store::open(common.database);
    const fs::path work_directory = work_directory_of(common.database);
    std::size_t damaged = 0, without_manifest = 0;
    const std::vector<IngestedRun> runs = store.ingested_runs(campaign);
    for (const IngestedRun& run : runs) {
        const auto damage = damage_of(run_directory_of(work_directory, run.job_id), run);
        store.record_damage(run.job_id, damage);
        without_manifest += !run.manifest;
        if (!damage) continue;
        ++damaged;
        std::cout << "damaged " << run.job_id << ": " << *damage << '\n';
    }
    std::cout << "verified " << runs.size() << " results"
              << (campaign.empty() ? "" : " of campaign " + campaign) << " in "
              << common.database.string() << " against their files in " << work_directory.string()
              << ": " << damaged << " damaged";
    if (without_manifest > 0)
        std::cout << "; " << without_manifest
                  << " were ingested before manifests, only their result.json was checked";
    std::cout << '\n';
    return damaged == 0 ? 0 : 1;
}

int export_job(const CommonOptions& common, const std::string& job_id) {
    Store store = Store::open_read_only(common.database);
    const QueryResult rows =
        store.query("SELECT scene_json FROM jobs WHERE id = " + quoted(job_id));
    if (rows.rows.empty()) throw SpecError(job_id + ": no such job in " + common.database.string());
    std::cout << nlohmann::json::parse(rows.at(0, "scene_json").get<std::string>()).dump(2) << '\n';
    return 0;
}

} // namespace remora::campaign
