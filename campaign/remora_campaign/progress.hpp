#pragma once
// The live progress line of `campaign run`: done, running, cached and failed counts, with an
// ETA from the measured job times (a monotonic clock, so wall-clock changes cannot break it).
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace remora::campaign {

// "42s", "3m05s", "2h07m".
std::string duration_text(double seconds);

class CampaignProgress {
public:
    using Clock = std::function<std::chrono::steady_clock::time_point()>;

    // stale: how many of the cached results came from another solver version. The clock times
    // the campaign for the summary; tests give one that stands still or runs backwards.
    CampaignProgress(std::string name, std::size_t total, std::size_t cached, std::size_t stale,
                     int parallel, bool enabled, Clock clock = std::chrono::steady_clock::now);

    void started();
    // A line of its own above the progress line ("submitted 4 jobs as Slurm array 12").
    void note(const std::string& text);
    // A wall time that is negative or not finite (a clock that jumped) counts as zero.
    void finished(bool ok, double wall_time_s);
    // Points that failed in an earlier run and are not run again (no --retry-failed): failed,
    // not cached.
    void failed_before(std::size_t count);
    std::string line() const;
    std::string summary() const;

private:
    void show();

    std::string name_;
    std::size_t total_, cached_, stale_;
    std::size_t done_ = 0, running_ = 0, failed_ = 0, failed_before_ = 0;
    double job_seconds_ = 0.0; // summed over finished jobs
    int parallel_;
    bool enabled_;
    Clock clock_;
    std::chrono::steady_clock::time_point start_;
};

} // namespace remora::campaign
