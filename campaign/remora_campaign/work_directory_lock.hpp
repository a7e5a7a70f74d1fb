#pragma once
// At most one manager writes to a work directory (WORK = <database directory>/runs). The
// database's own lock (ManagerLock) cannot see a second database in the same folder, whose
// manager would share WORK and so run the same job into the same job directory at the same
// time. This lock is an flock on WORK/.manager.lock: the kernel drops it when its manager dies,
// kill -9 included, so that there is never a stale lock to clear by hand.
#include <filesystem>
#include <string>

namespace remora::campaign {

class WorkDirectoryLock {
public:
    // Creates WORK when needed. Throws std::runtime_error "work directory WORK is in use by
    // campaign manager pid N on host H (database D)" when another manager holds it, and
    // StorageError when WORK cannot be created. A WORK that takes no new file (read-only, full)
    // is left unlocked: no job can be written there either, and the first one says why.
    WorkDirectoryLock(const std::filesystem::path& work_directory,
                      const std::filesystem::path& database);
    WorkDirectoryLock(const WorkDirectoryLock&) = delete;
    WorkDirectoryLock& operator=(const WorkDirectoryLock&) = delete;
    ~WorkDirectoryLock();

private:
    int descriptor_ = -1;
};

// Where a database's jobs run: <database directory>/runs.
std::filesystem::path work_directory_of(const std::filesystem::path& database);

} // namespace remora::campaign
