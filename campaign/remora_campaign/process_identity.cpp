#include "remora_campaign/process_identity.hpp"

#include <cerrno>
#include <climits>
#include <csignal>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace remora::campaign {

namespace {

// The fields of /proc/PID/stat after the command name (field 2), which is in parentheses and
// may itself contain spaces: the first is the state (field 3).
std::optional<std::istringstream> stat_fields(long long pid) {
    std::ifstream stream("/proc/" + std::to_string(pid) + "/stat");
    const std::string stat{std::istreambuf_iterator<char>(stream), {}};
    const auto name_end = stat.rfind(')');
    if (name_end == std::string::npos) return std::nullopt;
    return std::istringstream(stat.substr(name_end + 1));
}

// A zombie (Z) or a dying process (X) has ended: it writes nothing more.
bool ended(long long pid) {
    auto fields = stat_fields(pid);
    std::string state;
    return fields && *fields >> state && (state == "Z" || state == "X");
}

} // namespace

std::optional<long long> process_start_ticks(long long pid) {
    auto fields = stat_fields(pid);
    if (!fields) return std::nullopt;
    std::string field;
    for (int number = 3; number < 22; ++number)
        *fields >> field;
    long long ticks = 0;
    if (!(*fields >> ticks)) return std::nullopt;
    return ticks;
}

// EPERM means the process exists but belongs to someone else: still alive.
bool process_alive(long long pid, std::optional<long long> recorded_start) {
    if (kill(static_cast<pid_t>(pid), 0) != 0 && errno != EPERM) return false;
    if (ended(pid)) return false;
    const auto start = process_start_ticks(pid);
    return !recorded_start || !start || *start == *recorded_start;
}

std::string host_name() {
    char name[HOST_NAME_MAX + 1] = {};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown";
    return name;
}

} // namespace remora::campaign
