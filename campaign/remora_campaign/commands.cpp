#include "remora_campaign/commands.hpp"

#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/store.hpp"
#include "remora_campaign/tables.hpp"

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

void print_rows(const nlohmann::json& rows, const std::string& format) {
    if (format == "json") {
        std::cout << rows.dump(2) << '\n';
        return;
    }
    if (rows.empty()) return;
    std::vector<std::string> columns;
    for (const auto& [name, value] : rows.front().items())
        columns.push_back(name);
    const char separator = format == "csv" ? ',' : '\t';
    for (std::size_t c = 0; c < columns.size(); ++c)
        std::cout << (c ? std::string(1, separator) : "") << columns[c];
    std::cout << '\n';
    for (const auto& row : rows) {
        for (std::size_t c = 0; c < columns.size(); ++c)
            std::cout << (c ? std::string(1, separator) : "") << cell_text(row.at(columns[c]));
        std::cout << '\n';
    }
}

std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text)
        out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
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
    Store store = Store::open_read_only(common.database);
    std::string sql = options.sql;
    if (sql.empty()) {
        sql = "SELECT c.campaign, j.id, c.coordinates_json AS coordinates, r.* FROM results r "
              "JOIN jobs j ON j.id = r.job_id JOIN campaign_jobs c ON c.job_id = j.id";
        for (std::size_t k = 0; k < options.where.size(); ++k) {
            const auto equals = options.where[k].find('=');
            if (equals == std::string::npos)
                throw SpecError("--where " + options.where[k] + ": expected KEY=VALUE");
            const std::string key = options.where[k].substr(0, equals);
            const std::string value = options.where[k].substr(equals + 1);
            // Coordinates are stored as JSON: compare as text, so that 1 and "1" both match.
            sql += (k ? " AND " : " WHERE ") +
                   std::string("CAST(json_extract(c.coordinates_json, ") + quoted("$." + key) +
                   ") AS TEXT) = " + quoted(value);
        }
    }
    print_rows(store.query(sql), options.format);
    return 0;
}

int write_table(const CommonOptions& common, const TableOptions& options) {
    const CampaignSpec spec = load_campaign(find_campaign_file(options.spec));
    if (!spec.table) throw SpecError(spec.file.string() + ": has no table section");
    Store store = Store::open_read_only(common.database);
    const nlohmann::json rows = store.query(
        "SELECT c.coordinates_json, r.* FROM results r JOIN jobs j ON j.id = r.job_id JOIN "
        "campaign_jobs c ON c.job_id = j.id WHERE c.campaign = " +
        quoted(spec.name));
    std::vector<ResultRow> results;
    for (const auto& row : rows)
        results.push_back(
            {nlohmann::json::parse(row.at("coordinates_json").get<std::string>()), row});
    std::ifstream paper(spec.table->paper);
    if (!paper) throw SpecError(spec.table->paper.string() + ": cannot open the paper's table");
    std::ostringstream paper_text;
    paper_text << paper.rdbuf();
    const std::string csv = comparison_csv(*spec.table, paper_text.str(), results);
    if (options.csv.empty()) {
        std::cout << csv;
        return 0;
    }
    if (options.csv.has_parent_path()) fs::create_directories(options.csv.parent_path());
    const fs::path partial = options.csv.string() + ".partial";
    std::ofstream(partial) << csv;
    fs::rename(partial, options.csv);
    std::cerr << "wrote " << options.csv << '\n';
    return 0;
}

int export_job(const CommonOptions& common, const std::string& job_id) {
    Store store = Store::open_read_only(common.database);
    const nlohmann::json rows =
        store.query("SELECT scene_json FROM jobs WHERE id = " + quoted(job_id));
    if (rows.empty()) throw SpecError(job_id + ": no such job in " + common.database.string());
    std::cout << nlohmann::json::parse(rows.front().at("scene_json").get<std::string>()).dump(2)
              << '\n';
    return 0;
}

} // namespace remora::campaign
