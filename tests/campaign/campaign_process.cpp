#include "campaign_process.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

namespace remora::campaign_test {

namespace fs = std::filesystem;

Outcome run_shell(const std::string& command) {
    const auto start = std::chrono::steady_clock::now();
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    std::string output;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe))
        output += buffer;
    const int status = pclose(pipe);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output, seconds};
}

std::string scalar(const fs::path& database, const std::string& sql) {
    sqlite3* handle = nullptr;
    sqlite3_open_v2(database.c_str(), &handle, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* statement = nullptr;
    sqlite3_prepare_v2(handle, sql.c_str(), -1, &statement, nullptr);
    std::string value;
    if (sqlite3_step(statement) == SQLITE_ROW && sqlite3_column_text(statement, 0))
        value = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
    sqlite3_finalize(statement);
    sqlite3_close(handle);
    return value;
}

void CampaignDirectory::SetUp() {
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    directory = fs::temp_directory_path() / ("remora-campaign-" + std::to_string(getpid()) + "-" +
                                             test->test_suite_name() + "-" + test->name());
    fs::remove_all(directory);
    fs::create_directories(directory);
    database = directory / "remora.sqlite";
    wrapper = directory / "solver";
    write_wrapper();
}

void CampaignDirectory::TearDown() {
    fs::remove_all(directory);
}

void CampaignDirectory::write_wrapper(const std::string& before_solver) const {
    std::ofstream(wrapper) << "#!/bin/sh\n"
                           << "[ \"$1\" = --version ] && [ -n \"$REMORA_TEST_SOLVER_VERSION\" ] "
                           << "&& echo \"$REMORA_TEST_SOLVER_VERSION\" && exit 0\n"
                           << "[ \"$1\" = run ] && echo x >> '" << (directory / "calls").string()
                           << "'\n"
                           << "[ \"$1\" = run ] && sleep ${REMORA_TEST_SOLVER_DELAY:-0}\n"
                           << before_solver << "exec '" << solver_binary << "' \"$@\"\n";
    fs::permissions(wrapper, fs::perms::owner_all);
}

Outcome CampaignDirectory::run(const std::string& arguments) const {
    return run_shell(campaign_binary + " " + arguments);
}

std::string CampaignDirectory::options() const {
    return "--db '" + database.string() + "' --solver '" + wrapper.string() + "'";
}

long CampaignDirectory::solver_calls() const {
    std::ifstream calls(directory / "calls");
    long count = 0;
    for (std::string line; std::getline(calls, line);)
        ++count;
    return count;
}

void CampaignDirectory::expect_sound(long jobs, long results) const {
    EXPECT_EQ(scalar(database, "PRAGMA integrity_check"), "ok");
    EXPECT_EQ(scalar(database, "SELECT COUNT(*) FROM jobs"), std::to_string(jobs));
    EXPECT_EQ(scalar(database, "SELECT COUNT(*) FROM results"), std::to_string(results));
}

} // namespace remora::campaign_test
