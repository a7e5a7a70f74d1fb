#pragma once
// What every backend does to a job's directory WORK/<id>: the scene the solver reads, the run
// directory the solver creates whole or not at all (its manifest.sha256 written last), what an
// interrupted run left behind, and the log that explains a failure.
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

// True when the solver finished in run_directory: it writes the manifest of the run's files
// last, just before the directory appears. A run directory without one is no finished run of
// this solver, and its files could not be checked: it is run again, never ingested.
bool run_is_complete(const std::filesystem::path& run_directory);

// Removes what an interrupted run left in WORK/<id>: the solver's hidden staging directories
// (.run.partial-*) and half-written files (*.partial). Only while no solver writes there.
// Throws StorageError.
void remove_leftovers(const std::filesystem::path& work_directory, const std::string& id);

// The last lines of a log: what the solver said when it failed. Empty when there is no log.
std::string log_tail(const std::filesystem::path& log, std::size_t lines = 8);

} // namespace remora::campaign
