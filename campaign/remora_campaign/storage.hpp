#pragma once
// Files the manager writes, and the file systems they go to: each file is written whole or not
// at all, and a file system that cannot take more (full, read-only, no permission) is told
// apart from a job's own failure.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace remora::campaign {

// The job directories cannot be written (a full or read-only file system, no permission). Not
// the job's fault, and every job after it would meet it too: a backend stops starting jobs, and
// the unfinished ones stay pending until the space or the permission is back.
class StorageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Writes the whole file or throws StorageError naming it and the reason. The text goes to
// FILE.partial, reaches the disk, and is renamed into place: no reader sees half of it.
void write_file_whole(const std::filesystem::path& file, std::string_view text);

// Why `directory` cannot take a solver's output now: it cannot be written to (read-only file
// system, permission) or its file system is full. Nothing when it can.
std::optional<std::string> storage_problem(const std::filesystem::path& directory);

} // namespace remora::campaign
