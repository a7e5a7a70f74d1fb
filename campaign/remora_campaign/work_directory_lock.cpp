#include "remora_campaign/work_directory_lock.hpp"

#include "remora_campaign/process_identity.hpp"
#include "remora_campaign/storage.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>

namespace remora::campaign {

namespace fs = std::filesystem;

namespace {

// What the holder wrote into the lock file: who it is, for the refusal message.
std::string holder_of(int descriptor) {
    std::string text(512, '\0');
    const ssize_t count = pread(descriptor, text.data(), text.size(), 0);
    text.resize(count > 0 ? static_cast<std::size_t>(count) : 0);
    while (!text.empty() && text.back() == '\n')
        text.pop_back();
    return text.empty() ? "another campaign manager" : text;
}

// Who holds the lock, for a refused manager's message only: a disk too full to take these few
// bytes is met by the first job directory, with the message that says so.
void describe_holder(int descriptor, const fs::path& database) {
    const std::string text = "campaign manager pid " + std::to_string(getpid()) + " on host " +
                             host_name() + " (database " + fs::absolute(database).string() + ")\n";
    if (ftruncate(descriptor, 0) == 0) (void)!pwrite(descriptor, text.data(), text.size(), 0);
}

// A work directory that takes no new file (read-only, full, no permission) takes no job either.
bool takes_no_file(int error) {
    return error == EROFS || error == ENOSPC || error == EDQUOT || error == EACCES;
}

} // namespace

fs::path work_directory_of(const fs::path& database) {
    return fs::absolute(database).parent_path() / "runs";
}

WorkDirectoryLock::WorkDirectoryLock(const fs::path& work_directory, const fs::path& database) {
    std::error_code error;
    fs::create_directories(work_directory, error);
    if (error)
        throw StorageError("cannot create the work directory " + work_directory.string() + ": " +
                           error.message());
    const fs::path file = work_directory / ".manager.lock";
    // Close-on-exec: a solver that inherited the descriptor would hold the lock after the
    // manager died.
    descriptor_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (descriptor_ < 0) {
        // Unlocked, since nothing can write there: the campaign stops at its first job
        // directory, its jobs pending, with the error that names the file system's state.
        if (takes_no_file(errno)) return;
        throw StorageError("cannot open " + file.string() + ": " + std::strerror(errno));
    }
    if (flock(descriptor_, LOCK_EX | LOCK_NB) != 0) {
        const int reason = errno;
        const std::string holder = holder_of(descriptor_);
        close(descriptor_);
        if (reason != EWOULDBLOCK)
            throw StorageError("cannot lock " + file.string() + ": " + std::strerror(reason));
        throw std::runtime_error(
            "work directory " + work_directory.string() + " is in use by " + holder +
            ": two databases in one folder share its runs/ directory, and two managers there "
            "would write the same job directories; wait for that manager, or give this "
            "database a folder of its own");
    }
    describe_holder(descriptor_, database);
}

WorkDirectoryLock::~WorkDirectoryLock() {
    if (descriptor_ >= 0) close(descriptor_); // releases the flock
}

} // namespace remora::campaign
