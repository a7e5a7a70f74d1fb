#pragma once
// What the end-to-end campaign tests share: the binaries under test, a shell command's exit
// code and output, and one value read from a campaign database.
#include <filesystem>
#include <string>

namespace remora::campaign_test {

inline const std::string campaign_binary = REMORA_CAMPAIGN_BINARY;
inline const std::string solver_binary = REMORA_SOLVER_BINARY;
inline const std::filesystem::path fixtures =
    std::filesystem::path(REMORA_SOURCE_DIR) / "tests/fixtures/campaigns";

struct Outcome {
    int exit_code;
    std::string output; // stdout and stderr together
    double seconds;
};

Outcome run_shell(const std::string& command);

// One SQL value as text; "" when the query returns no row or NULL.
std::string scalar(const std::filesystem::path& database, const std::string& sql);

} // namespace remora::campaign_test
