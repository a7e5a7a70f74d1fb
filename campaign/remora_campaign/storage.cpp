#include "remora_campaign/storage.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

// 0, or the errno of the first step that failed; fsync, because a scene or a solver record that
// exists but was never written out would later read as an empty or garbled file.
int write_durably(const fs::path& file, std::string_view text) {
    const int descriptor = open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (descriptor < 0) return errno;
    int error = 0;
    for (std::size_t done = 0; error == 0 && done < text.size();) {
        const ssize_t count = write(descriptor, text.data() + done, text.size() - done);
        if (count >= 0)
            done += static_cast<std::size_t>(count);
        else if (errno != EINTR)
            error = errno;
    }
    if (error == 0 && fsync(descriptor) != 0) error = errno;
    if (close(descriptor) != 0 && error == 0) error = errno;
    return error;
}

} // namespace

void write_file_whole(const fs::path& file, std::string_view text) {
    const fs::path partial = file.string() + ".partial";
    int error = write_durably(partial, text);
    if (error == 0 && std::rename(partial.c_str(), file.c_str()) != 0) error = errno;
    if (error == 0) return;
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw StorageError("cannot write " + file.string() + ": " + std::strerror(error));
}

std::optional<std::string> storage_problem(const fs::path& directory) {
    if (access(directory.c_str(), W_OK) != 0)
        return directory.string() + " cannot be written: " + std::strerror(errno);
    struct statvfs space {};
    if (statvfs(directory.c_str(), &space) == 0 && space.f_bavail == 0)
        return "the file system holding " + directory.string() + " is full";
    return std::nullopt;
}

} // namespace remora::campaign
