#pragma once
// A process named so that it cannot be mistaken for another: its pid, the host it runs on and
// when it started (a pid is reused once its process has gone). How the manager lock tells a
// live manager from a dead one, and how a starting manager finds a solver an earlier one left
// running.
#include <optional>
#include <string>

namespace remora::campaign {

// When the process started, in clock ticks since boot (field 22 of /proc/PID/stat). Absent
// when it does not run, or where /proc is not mounted.
std::optional<long long> process_start_ticks(long long pid);

// True while pid runs (a zombie has ended) and, when recorded_start is known, started then.
bool process_alive(long long pid, std::optional<long long> recorded_start);

std::string host_name();

} // namespace remora::campaign
