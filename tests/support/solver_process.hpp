#pragma once
// The solver binary as a user runs it, for the tests of its exit codes, messages and outputs.
#include <filesystem>
#include <string>
#include <vector>

namespace remora::testing {

struct SolverOutcome {
    int exit_code = -1; // -1 when the solver did not exit normally (a signal)
    std::string error_output;
    double peak_resident_bytes = 0.0; // the kernel's account of the child (ru_maxrss)
};

// Runs the solver binary of this build with the given arguments; stdout is discarded, stderr
// captured.
SolverOutcome run_solver(const std::vector<std::string>& arguments);

// The phrases that text does not contain, in their order: empty when every one is there.
std::vector<std::string> missing_phrases(const std::string& text,
                                         const std::vector<std::string>& phrases);

// The names of the entries of a directory, sorted.
std::vector<std::string> entry_names(const std::filesystem::path& directory);

// Names of the staging directories the solver would leave beside `out` if it failed uncleanly.
std::vector<std::string> partial_siblings(const std::filesystem::path& out);

} // namespace remora::testing
