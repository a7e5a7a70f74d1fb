#include "remora_campaign/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace remora::campaign {

std::string duration_text(double seconds) {
    char text[32];
    const long whole = static_cast<long>(seconds + 0.5);
    if (whole >= 3600)
        std::snprintf(text, sizeof text, "%ldh%02ldm", whole / 3600, whole % 3600 / 60);
    else if (whole >= 60)
        std::snprintf(text, sizeof text, "%ldm%02lds", whole / 60, whole % 60);
    else
        std::snprintf(text, sizeof text, "%lds", whole);
    return text;
}

CampaignProgress::CampaignProgress(std::string name, std::size_t total, std::size_t cached,
                                   std::size_t stale, int parallel, bool enabled, Clock clock)
    : name_(std::move(name)), total_(total), cached_(cached), stale_(stale),
      parallel_(std::max(parallel, 1)), enabled_(enabled), clock_(std::move(clock)),
      start_(clock_()) {
    show();
}

void CampaignProgress::started() {
    ++running_;
    show();
}

void CampaignProgress::note(const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "%s%s\n", isatty(STDERR_FILENO) ? "\r\033[K" : "", text.c_str());
    show();
}

void CampaignProgress::finished(bool ok, double wall_time_s) {
    running_ = running_ > 0 ? running_ - 1 : 0;
    (ok ? done_ : failed_) += 1;
    if (std::isfinite(wall_time_s) && wall_time_s > 0) job_seconds_ += wall_time_s;
    show();
}

void CampaignProgress::failed_before(std::size_t count) {
    failed_before_ += count;
    show();
}

std::string CampaignProgress::line() const {
    const std::size_t finished = done_ + failed_;
    const std::size_t remaining = total_ - cached_ - failed_before_ - finished;
    std::string eta = "ETA unknown";
    if (finished > 0) {
        const double per_job = job_seconds_ / static_cast<double>(finished);
        eta = "ETA " + duration_text(per_job * static_cast<double>(remaining) / parallel_);
    }
    char text[256];
    std::snprintf(text, sizeof text, "%s: %zu/%zu done, %zu running, %zu cached, %zu failed, %s",
                  name_.c_str(), done_ + cached_, total_, running_, cached_,
                  failed_ + failed_before_, eta.c_str());
    return text;
}

std::string CampaignProgress::summary() const {
    const double elapsed = std::max(std::chrono::duration<double>(clock_() - start_).count(), 0.0);
    char text[256];
    std::snprintf(text, sizeof text, "%s: %zu jobs, %zu run now, %zu cached, %zu failed, in %s",
                  name_.c_str(), total_, done_, cached_, failed_ + failed_before_,
                  duration_text(elapsed).c_str());
    std::string result = text;
    if (failed_before_ > 0)
        result += "; " + std::to_string(failed_before_) +
                  " failed in an earlier run, not run again: --retry-failed reruns them";
    if (stale_ > 0)
        result +=
            "; " + std::to_string(stale_) +
            " cached results are from another solver version (stale): --rerun-stale reruns them";
    return result;
}

void CampaignProgress::show() {
    if (!enabled_) return;
    // On a terminal the line rewrites itself; in a log each change is a line.
    if (isatty(STDERR_FILENO))
        std::fprintf(stderr, "\r\033[K%s", line().c_str());
    else
        std::fprintf(stderr, "%s\n", line().c_str());
    std::fflush(stderr);
}

} // namespace remora::campaign
