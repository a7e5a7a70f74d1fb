#pragma once
// What a finished solver run left in its directory, read and checked before anything of it
// reaches the database: files that do not match the manifest the solver wrote, a result that
// is truncated, from another solver or not a completed run are refused with a message naming
// the file.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace remora::campaign {

// One row of clump.csv, the clump's track through the run.
struct SeriesSample {
    double time = 0.0;
    std::optional<double> speed;
    std::optional<double> x;
    std::optional<double> relative_vx;
    std::optional<double> forcing_fx;
    std::optional<double> remoras;
};

struct RunRecord {
    nlohmann::json result;
    std::string result_text;             // result.json as written, kept verbatim in the database
    std::vector<SeriesSample> series;    // empty when the run wrote no clump.csv
    std::optional<std::string> manifest; // DIR/manifest.sha256, when the solver wrote one
};

// Checks DIR's files against DIR/manifest.sha256 when that exists (else result.json against
// DIR/result.sha256, as managers before the manifest stamped it, when that exists), reads
// DIR/result.json, checks it against the result schema and for finite numbers, and reads
// DIR/clump.csv when present. An empty expected_solver_version accepts any solver. Throws
// std::runtime_error.
RunRecord read_run_record(const std::filesystem::path& run_directory,
                          const std::string& expected_solver_version);

// How the files a manifest lists differ from those of another manifest ("result.json changed",
// "snapshot_0000.hdf5 missing", "notes.txt not in the manifest"); empty when they agree.
// Manifests are "DIGEST  PATH" lines (remora/files/output_directory.hpp).
std::vector<std::string> manifest_differences(const std::string& recorded,
                                              const std::string& found);

// The rows of a clump.csv text; source names it in messages. Throws std::runtime_error.
std::vector<SeriesSample> parse_clump_csv(const std::string& text, const std::string& source);

} // namespace remora::campaign
