#include "remora/io/progress.hpp"

#include <algorithm>

namespace remora {

ProgressReporter::ProgressReporter(ProgressSettings settings) : settings_(std::move(settings)) {}

double ProgressReporter::fraction_done(long step, double time) const {
    double fraction = 0.0;
    if (settings_.t_end) fraction = std::max(fraction, time / *settings_.t_end);
    if (settings_.max_steps)
        fraction = std::max(fraction, static_cast<double>(step) / *settings_.max_steps);
    return std::clamp(fraction, 0.0, 1.0);
}

double ProgressReporter::elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

bool ProgressReporter::due() {
    if (!settings_.enabled) return false;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - start_).count() < settings_.quiet_start_s ||
        (printed_ &&
         std::chrono::duration<double>(now - last_print_).count() < settings_.interval_s))
        return false;
    last_print_ = now;
    printed_ = true;
    return true;
}

std::string ProgressReporter::step_text(long step) const {
    std::string text = settings_.label.empty() ? "step " : settings_.label + " step ";
    text += std::to_string(step);
    if (settings_.max_steps && !settings_.t_end) text += "/" + std::to_string(*settings_.max_steps);
    return text;
}

void ProgressReporter::update(long step, double time, double dt) {
    if (!due()) return;
    const double seconds = elapsed();
    const double fraction = fraction_done(step, time);
    const double eta = fraction > 0.0 ? seconds * (1.0 - fraction) / fraction : 0.0;
    const char* unit = settings_.time_unit.c_str();
    std::fprintf(settings_.stream,
                 "%s  t = %.6g%s  dt = %.3g%s  %.0f%%  elapsed %.0f s  ETA %.0f s\n",
                 step_text(step).c_str(), time * settings_.time_scale, unit,
                 dt * settings_.time_scale, unit, 100.0 * fraction, seconds, eta);
}

void ProgressReporter::update(long step, const std::string& state) {
    if (!due()) return;
    const double seconds = elapsed();
    // The bound on the steps is an upper bound on the time: the work may end on its tolerance
    // at any step before it.
    const double fraction = fraction_done(step, 0.0);
    std::fprintf(settings_.stream, "%s  %s  elapsed %.0f s", step_text(step).c_str(), state.c_str(),
                 seconds);
    if (fraction > 0.0)
        std::fprintf(settings_.stream, ", at most %.0f s more",
                     seconds * (1.0 - fraction) / fraction);
    std::fputc('\n', settings_.stream);
}

void ProgressReporter::finish(long step, double time) {
    if (!settings_.enabled || !printed_) return;
    std::fprintf(settings_.stream, "%sdone: %ld steps to t = %.6g%s in %.1f s\n",
                 settings_.label.empty() ? "" : (settings_.label + " ").c_str(), step,
                 time * settings_.time_scale, settings_.time_unit.c_str(), elapsed());
}

void ProgressReporter::finish(long step) {
    if (!settings_.enabled || !printed_) return;
    std::fprintf(settings_.stream, "%sdone: %ld steps in %.1f s\n",
                 settings_.label.empty() ? "" : (settings_.label + " ").c_str(), step, elapsed());
}

} // namespace remora
