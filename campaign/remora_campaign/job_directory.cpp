#include "remora_campaign/job_directory.hpp"

#include "remora_campaign/canonical.hpp"

#include <fstream>
#include <sstream>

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

void stamp_result(const fs::path& run_directory) {
    write_file_whole(run_directory / "result.sha256",
                     sha256_hex(read_file(run_directory / "result.json")) + '\n');
}

bool stamp_if_complete(const fs::path& run_directory) {
    if (!fs::exists(run_directory / "result.json")) return false;
    if (!fs::exists(run_directory / "result.sha256")) stamp_result(run_directory);
    return true;
}

std::string log_tail(const fs::path& log, std::size_t lines) {
    const std::string text = read_file(log);
    std::size_t position = text.size();
    for (std::size_t found = 0; position > 0 && found <= lines;)
        if (text[--position] == '\n') ++found;
    return text.substr(position == 0 ? 0 : position + 1);
}

} // namespace remora::campaign
