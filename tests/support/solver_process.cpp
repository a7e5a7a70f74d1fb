#include "support/solver_process.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <iterator>

namespace remora::testing {

namespace fs = std::filesystem;

SolverOutcome run_solver(const std::vector<std::string>& arguments) {
    std::vector<std::string> words = {REMORA_SOLVER_BINARY};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& word : words)
        argv.push_back(word.data());
    argv.push_back(nullptr);

    std::array<int, 2> pipe_ends{};
    if (pipe(pipe_ends.data()) != 0) return {};
    const pid_t child = fork();
    if (child == 0) {
        const int null_device = open("/dev/null", O_WRONLY);
        dup2(null_device, STDOUT_FILENO);
        dup2(pipe_ends[1], STDERR_FILENO);
        close(pipe_ends[0]);
        close(pipe_ends[1]);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(pipe_ends[1]);
    SolverOutcome outcome;
    std::array<char, 4096> buffer{};
    ssize_t count = 0;
    while ((count = read(pipe_ends[0], buffer.data(), buffer.size())) > 0)
        outcome.error_output.append(buffer.data(), static_cast<std::size_t>(count));
    close(pipe_ends[0]);
    int status = 0;
    rusage usage{};
    if (child > 0 && wait4(child, &status, 0, &usage) == child && WIFEXITED(status)) {
        outcome.exit_code = WEXITSTATUS(status);
        outcome.peak_resident_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss); // KiB
    }
    return outcome;
}

std::vector<std::string> missing_phrases(const std::string& text,
                                         const std::vector<std::string>& phrases) {
    std::vector<std::string> missing;
    std::copy_if(phrases.begin(), phrases.end(), std::back_inserter(missing),
                 [&](const std::string& phrase) { return text.find(phrase) == std::string::npos; });
    return missing;
}

std::vector<std::string> entry_names(const fs::path& directory) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(directory))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<std::string> partial_siblings(const fs::path& out) {
    const std::string prefix = "." + out.filename().string() + ".partial-";
    std::vector<std::string> found;
    std::error_code ignored;
    for (const auto& entry : fs::directory_iterator(out.parent_path(), ignored)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) == 0) found.push_back(name);
    }
    return found;
}

} // namespace remora::testing
