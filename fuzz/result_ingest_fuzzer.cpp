// libFuzzer target: a finished run's directory through the manager's ingest (Store::ingest:
// run_record's checks, then one transaction) into a fresh SQLite database holding one running
// job. The input is the run directory's files, split at lines "%%": result.json, then clump.csv,
// then result.sha256. Without a result.sha256 part the harness writes the manifest as the solver
// does, so that the checks behind it are reached; any solver version is accepted.
// Allowed outcomes: accepted, with the database holding exactly what the files say (each result
// column its value in result.json and of its column's type, one series row per clump.csv row),
// or rejected with the store's error and nothing of the run in the database. PRAGMA
// integrity_check must say "ok" after every input. Anything else aborts, so libFuzzer reports it.
#include "fuzz_scratch.hpp"
#include "remora/files/output_directory.hpp"
#include "remora_campaign/run_record.hpp"
#include "remora_campaign/store.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;
using remora::campaign::Store;

const std::string job_id = "a";

[[noreturn]] void finding(const std::string& what) {
    remora::fuzz::finding("result_ingest_fuzzer", what);
}

std::vector<std::string_view> split_parts(std::string_view input) {
    constexpr std::string_view separator = "\n%%\n";
    std::vector<std::string_view> parts;
    for (std::size_t at; parts.size() < 2 && (at = input.find(separator)) != input.npos;) {
        parts.push_back(input.substr(0, at));
        input.remove_prefix(at + separator.size());
    }
    parts.push_back(input);
    return parts;
}

void write_file(const fs::path& file, std::string_view text) {
    std::ofstream(file, std::ios::binary)
        .write(text.data(), static_cast<std::streamsize>(text.size()));
}

Store fresh_store(const fs::path& database) {
    for (const char* suffix : {"", "-wal", "-shm"})
        fs::remove(database.string() + suffix);
    Store store = Store::open(database);
    store.add_campaign("fuzz", "{}");
    remora::campaign::JobRow job;
    job.id = job_id;
    job.scene_json = "{}";
    store.add_jobs("fuzz", {job});
    store.mark_running(job_id, "fuzz-host", 1.7e9);
    return store;
}

// SQLite's declared type of each results column: INTEGER, REAL or TEXT.
std::map<std::string, std::string> declared_types(Store& store) {
    std::map<std::string, std::string> types;
    const remora::campaign::QueryResult columns = store.query("PRAGMA table_info(results)");
    for (std::size_t row = 0; row < columns.rows.size(); ++row)
        types[columns.at(row, "name").get<std::string>()] =
            columns.at(row, "type").get<std::string>();
    return types;
}

bool same_value(const nlohmann::json& stored, const nlohmann::json& given) {
    if (given.is_boolean()) return stored == nlohmann::json(given.get<bool>() ? 1 : 0);
    if (!given.is_number()) return stored == given;
    if (!stored.is_number()) return false;
    if (!given.is_number_integer() || !stored.is_number_integer())
        return stored.get<double>() == given.get<double>();
    if (given.is_number_unsigned())
        return stored.get<long long>() >= 0 &&
               stored.get<std::uint64_t>() == given.get<std::uint64_t>();
    return stored.get<long long>() == given.get<long long>();
}

// The value SQLite holds must be the value result.json gives, of the column's declared type.
void require_stored_as_given(const nlohmann::json& stored, const std::string& type,
                             const nlohmann::json& given, std::string_view column) {
    const std::string where = "column " + std::string(column) + " holds " + stored.dump() +
                              " for " + given.dump() + " in result.json";
    if (given.is_null()) {
        if (!stored.is_null()) finding(where);
        return;
    }
    const bool typed = type == "TEXT"      ? stored.is_string()
                       : type == "INTEGER" ? stored.is_number_integer()
                                           : stored.is_number();
    if (!typed) finding(where + ", not of the column's type " + type);
    if (!same_value(stored, given)) finding(where);
}

void require_accepted_exactly(Store& store, const nlohmann::json& result,
                              const std::vector<std::string_view>& parts) {
    const remora::campaign::QueryResult rows = store.query("SELECT * FROM results");
    if (rows.rows.size() != 1)
        finding("accepted, with " + std::to_string(rows.rows.size()) + " results");
    const std::map<std::string, std::string> types = declared_types(store);
    for (const remora::campaign::ResultColumn& column : remora::campaign::result_columns()) {
        const nlohmann::json::json_pointer pointer{std::string(column.pointer)};
        const nlohmann::json given = result.contains(pointer) ? result.at(pointer) : nullptr;
        const std::string name(column.name);
        require_stored_as_given(rows.at(0, name), types.at(name), given, name);
    }
    const std::size_t samples =
        parts.size() > 1
            ? remora::campaign::parse_clump_csv(std::string(parts[1]), "clump.csv").size()
            : 0;
    if (store.count("series") != static_cast<long long>(samples))
        finding("accepted, with " + std::to_string(store.count("series")) + " series rows for " +
                std::to_string(samples) + " clump.csv rows");
    if (store.state(job_id).status != remora::campaign::JobStatus::done)
        finding("accepted, but the job is not done");
}

void require_nothing_kept(Store& store, const std::string& message) {
    if (message.rfind("cannot ingest job " + job_id + " from ", 0) != 0)
        finding("rejected with an error that does not name the job: " + message);
    // nlohmann's bare "[json.exception.type_error.302] type must be string" says nothing
    // about which field of which file; only the parser's own message comes with the file named.
    if (message.find("[json.exception.") != std::string::npos &&
        message.find("is not a readable result") == std::string::npos)
        finding("rejected with the JSON library's bare message: " + message);
    if (store.count("results") != 0 || store.count("series") != 0)
        finding("rejected, but rows were kept: " + message);
    if (store.state(job_id).status != remora::campaign::JobStatus::running)
        finding("rejected, but the job's state changed: " + message);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string_view> parts =
        split_parts(std::string_view(reinterpret_cast<const char*>(data), size));
    static const fs::path& directory = remora::fuzz::scratch_directory("remora-ingest-fuzz");
    const fs::path run = directory / "run";
    fs::remove_all(run);
    fs::create_directories(run);
    write_file(run / "result.json", parts[0]);
    if (parts.size() > 1) write_file(run / "clump.csv", parts[1]);
    if (parts.size() > 2)
        write_file(run / "result.sha256", parts[2]);
    else
        write_file(run / remora::manifest_file_name, remora::directory_manifest(run));

    Store store = fresh_store(directory / "fuzz.sqlite");
    std::optional<std::string> rejection;
    try {
        store.ingest(job_id, run, "", 1.0);
    } catch (const std::runtime_error& error) {
        rejection = error.what();
    }
    if (rejection)
        require_nothing_kept(store, *rejection);
    else
        require_accepted_exactly(store, nlohmann::json::parse(parts[0]), parts);
    if (const std::string report = store.integrity_check(); report != "ok")
        finding("integrity_check says " + report);
    return 0;
}
