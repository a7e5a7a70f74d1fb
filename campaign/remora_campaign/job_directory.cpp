#include "remora_campaign/job_directory.hpp"

#include "remora/files/output_directory.hpp"

#include <fstream>
#include <sstream>
#include <vector>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

} // namespace

fs::path run_directory_of(const fs::path& work_directory, const std::string& id) {
    return work_directory / id / "run";
}

fs::path write_scene_file(const fs::path& work_directory, const std::string& id,
                          const nlohmann::json& scene) {
    const fs::path job_directory = work_directory / id;
    std::error_code error;
    fs::create_directories(job_directory, error);
    if (error)
        throw StorageError("cannot create the job directory " + job_directory.string() + ": " +
                           error.message());
    const fs::path scene_file = job_directory / "scene.json";
    write_file_whole(scene_file, scene.dump(2) + '\n');
    return scene_file;
}

bool run_is_complete(const fs::path& run_directory) {
    return fs::exists(run_directory / manifest_file_name);
}

void remove_leftovers(const fs::path& work_directory, const std::string& id) {
    const fs::path job_directory = work_directory / id;
    if (!fs::exists(job_directory)) return;
    std::vector<fs::path> leftovers;
    std::error_code error;
    for (fs::directory_iterator entry(job_directory, error), end; !error && entry != end;
         entry.increment(error))
        if (entry->path().filename().string().find(".partial") != std::string::npos)
            leftovers.push_back(entry->path());
    for (const fs::path& leftover : leftovers)
        if (!error) fs::remove_all(leftover, error);
    if (error)
        throw StorageError("cannot clear what an interrupted run left in " +
                           job_directory.string() + ": " + error.message());
}

std::string log_tail(const fs::path& log, std::size_t lines) {
    const std::string text = read_file(log);
    std::size_t position = text.size();
    for (std::size_t found = 0; position > 0 && found <= lines;)
        if (text[--position] == '\n') ++found;
    return text.substr(position == 0 ? 0 : position + 1);
}

} // namespace remora::campaign
