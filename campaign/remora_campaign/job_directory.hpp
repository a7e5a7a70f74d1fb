#pragma once
// What every backend does to a job's directory WORK/<id>: the scene the solver reads, the run
// directory the solver creates whole or not at all, the integrity stamp the manager adds
// before ingest, and the log that explains a failure.
#include "remora_campaign/storage.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

namespace remora::campaign {

// The run directory a job's results live in: WORK/<id>/run.
std::filesystem::path run_directory_of(const std::filesystem::path& work_directory,
                                       const std::string& id);

// Writes WORK/<id>/scene.json, creating the directory; returns the file. Throws StorageError.
std::filesystem::path write_scene_file(const std::filesystem::path& work_directory,
                                       const std::string& id, const nlohmann::json& scene);

// Writes result.sha256 beside result.json, so that a result edited after the run no longer
// matches when it is ingested. Throws StorageError.
void stamp_result(const std::filesystem::path& run_directory);

// True when the solver finished in run_directory (result.json is there); stamps it when the
// manager that should have did not (it died, or the run happened on a cluster node).
bool stamp_if_complete(const std::filesystem::path& run_directory);

// The last lines of a log: what the solver said when it failed. Empty when there is no log.
std::string log_tail(const std::filesystem::path& log, std::size_t lines = 8);

} // namespace remora::campaign
