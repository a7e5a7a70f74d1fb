#include "remora_campaign/run_record.hpp"

#include "remora/files/output_directory.hpp"
#include "remora/spec/output_units.hpp"
#include "remora/spec/schema.hpp"
#include "remora_campaign/canonical.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    if (!stream) throw std::runtime_error("cannot read " + file.string());
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

// result.sha256 holds the digest, optionally followed by a file name as sha256sum writes it.
void require_checksum(const std::string& result_text, const fs::path& result_file,
                      const fs::path& checksum_file) {
    std::istringstream checksum(read_text(checksum_file));
    std::string recorded;
    checksum >> recorded;
    const std::string computed = sha256_hex(result_text);
    if (recorded != computed)
        throw std::runtime_error(result_file.string() + " does not match its checksum in " +
                                 checksum_file.string() + " (recorded " + recorded + ", computed " +
                                 computed + "): it changed after the run");
}

// PATH -> DIGEST.
std::map<std::string, std::string> manifest_entries(const std::string& manifest) {
    std::map<std::string, std::string> entries;
    std::istringstream lines(manifest);
    for (std::string line; std::getline(lines, line);) {
        const auto separator = line.find("  ");
        if (separator == std::string::npos) continue;
        entries[line.substr(separator + 2)] = line.substr(0, separator);
    }
    return entries;
}

std::string joined(const std::vector<std::string>& parts) {
    std::string text;
    for (const std::string& part : parts)
        text += (text.empty() ? "" : ", ") + part;
    return text;
}

// The solver's manifest, checked against the files as they are now. A file edited between the
// solver's exit and the ingest (while no manager ran, say) no longer matches.
std::string require_manifest_matches(const fs::path& run_directory) {
    const fs::path manifest_file = run_directory / manifest_file_name;
    const std::string recorded = read_text(manifest_file);
    const std::vector<std::string> differences =
        manifest_differences(recorded, directory_manifest(run_directory));
    if (!differences.empty())
        throw std::runtime_error("the files of " + run_directory.string() +
                                 " do not match the manifest its solver wrote (" +
                                 manifest_file.string() + "): " + joined(differences) +
                                 "; they changed after the run");
    return recorded;
}

nlohmann::json parse_result(const std::string& text, const fs::path& file) {
    try {
        // The parser refuses numbers that overflow a double, so every number is finite.
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
        throw std::runtime_error(file.string() + " is not a readable result (truncated or " +
                                 "corrupt): " + error.what());
    }
}

// Checked before the schema so that a failed run says so, not "status: not in enum".
void require_completed(const nlohmann::json& result, const fs::path& file) {
    if (!result.is_object()) throw std::runtime_error(file.string() + " is not a JSON object");
    const auto status = result.find("status");
    const std::string text = status == result.end() ? "none"
                             : status->is_string()  ? status->get<std::string>()
                                                    : status->dump();
    if (text != "completed")
        throw std::runtime_error(file.string() + " records status '" + text + "', not 'completed'");
}

void require_solver_version(const nlohmann::json& result, const fs::path& file,
                            const std::string& expected) {
    const auto version = result.at("solver_version").get<std::string>();
    if (!expected.empty() && version != expected)
        throw std::runtime_error(file.string() + " was written by solver " + version +
                                 ", not the expected " + expected);
}

std::vector<std::string> split_fields(std::string_view line) {
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos;
         start = comma + 1)
        fields.emplace_back(line.substr(start, comma - start));
    fields.emplace_back(line.substr(start));
    return fields;
}

double parse_number(const std::string& field, const std::string& where) {
    double value = 0.0;
    const char* end = field.data() + field.size();
    const auto [stop, error] = std::from_chars(field.data(), end, value);
    if (error != std::errc() || stop != end || !std::isfinite(value))
        throw std::runtime_error(where + ": '" + field + "' is not a finite number");
    return value;
}

// The header's name for a quantity: with the unit of an astro or a code-unit scene (time_gyr,
// time_code), or bare as solvers before issue 18 wrote it (internal units; the record then
// has no "units", which is how the database's astro views tell them apart).
std::optional<std::string> column_named(const std::map<std::string, std::size_t>& columns,
                                        const std::string& base, std::optional<Quantity> quantity) {
    std::vector<std::string> names;
    if (quantity)
        for (const UnitSystemName system : {UnitSystemName::astro, UnitSystemName::code})
            names.push_back(OutputUnits(system).column(base, *quantity));
    names.push_back(base);
    for (const std::string& name : names)
        if (columns.contains(name)) return name;
    return std::nullopt;
}

std::optional<double> field_of(const std::vector<std::string>& fields,
                               const std::map<std::string, std::size_t>& columns,
                               const std::optional<std::string>& name, const std::string& where) {
    if (!name) return std::nullopt;
    return parse_number(fields[columns.at(*name)], where + ", column " + *name);
}

std::string strip_carriage_return(std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
}

} // namespace

std::vector<std::string> manifest_differences(const std::string& recorded,
                                              const std::string& found) {
    const auto expected = manifest_entries(recorded), actual = manifest_entries(found);
    std::vector<std::string> differences;
    for (const auto& [path, digest] : expected) {
        const auto now = actual.find(path);
        if (now == actual.end())
            differences.push_back(path + " missing");
        else if (now->second != digest)
            differences.push_back(path + " changed");
    }
    for (const auto& [path, digest] : actual)
        if (!expected.contains(path)) differences.push_back(path + " not in the manifest");
    return differences;
}

std::vector<SeriesSample> parse_clump_csv(const std::string& text, const std::string& source) {
    std::istringstream stream(text);
    std::string line;
    std::getline(stream, line);
    std::map<std::string, std::size_t> columns;
    const auto header = split_fields(strip_carriage_return(line));
    for (std::size_t index = 0; index < header.size(); ++index)
        columns[header[index]] = index;
    const auto time = column_named(columns, "time", Quantity::time);
    if (!time)
        throw std::runtime_error(source + " has no time column (time_gyr, time_code or time) in " +
                                 "its header");
    const auto speed = column_named(columns, "speed", Quantity::velocity);
    const auto x = column_named(columns, "x", Quantity::length);
    const auto relative_vx = column_named(columns, "relative_vx", Quantity::velocity);
    const auto forcing_fx = column_named(columns, "forcing_fx", Quantity::force);
    const auto remoras = column_named(columns, "remoras", std::nullopt);

    std::vector<SeriesSample> samples;
    for (int number = 2; std::getline(stream, line); ++number) {
        line = strip_carriage_return(line);
        if (line.empty()) continue;
        const std::string where = source + " line " + std::to_string(number);
        const auto fields = split_fields(line);
        if (fields.size() != header.size())
            throw std::runtime_error(where + " has " + std::to_string(fields.size()) +
                                     " fields, the header " + std::to_string(header.size()));
        samples.push_back(
            {*field_of(fields, columns, time, where), field_of(fields, columns, speed, where),
             field_of(fields, columns, x, where), field_of(fields, columns, relative_vx, where),
             field_of(fields, columns, forcing_fx, where),
             field_of(fields, columns, remoras, where)});
    }
    return samples;
}

RunRecord read_run_record(const fs::path& run_directory,
                          const std::string& expected_solver_version) {
    const fs::path result_file = run_directory / "result.json";
    if (!fs::exists(result_file))
        throw std::runtime_error("no " + result_file.string() + ": the run did not finish");
    RunRecord record;
    if (fs::exists(run_directory / manifest_file_name))
        record.manifest = require_manifest_matches(run_directory);
    record.result_text = read_text(result_file);
    const fs::path checksum_file = run_directory / "result.sha256";
    if (!record.manifest && fs::exists(checksum_file))
        require_checksum(record.result_text, result_file, checksum_file);
    record.result = parse_result(record.result_text, result_file);
    require_completed(record.result, result_file);
    require_valid(record.result, "result", result_file.string());
    require_solver_version(record.result, result_file, expected_solver_version);

    const fs::path clump_file = run_directory / "clump.csv";
    if (fs::exists(clump_file))
        record.series = parse_clump_csv(read_text(clump_file), clump_file.string());
    return record;
}

} // namespace remora::campaign
