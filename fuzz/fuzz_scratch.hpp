#pragma once
// What the fuzz targets that write files share: a scratch directory, and how a finding that is
// not a crash is reported.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace remora::fuzz {

// Reports the finding and aborts, so that libFuzzer reports it and keeps the input.
[[noreturn]] inline void finding(const char* target, const std::string& what) {
    std::fprintf(stderr, "%s finding: %s\n", target, what.c_str());
    std::abort();
}

// A directory removed, with what it holds, when the process exits.
struct ScratchDirectory {
    std::filesystem::path path;
    ~ScratchDirectory() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

// This process's scratch directory, `name` and the pid, created on first use; in /dev/shm where
// it exists, since every input writes there.
inline const std::filesystem::path& scratch_directory(const std::string& name) {
    namespace fs = std::filesystem;
    static const ScratchDirectory scratch{
        (fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path()) /
        (name + "-" + std::to_string(getpid()))};
    fs::create_directories(scratch.path);
    return scratch.path;
}

} // namespace remora::fuzz
