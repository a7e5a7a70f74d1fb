#pragma once
// Progress on stderr for work longer than a few seconds: the step loop (step, t, dt and an
// ETA), and the preparations before it (the glass, the clump), each line led by its label.
#include "remora/spec/output_units.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

namespace remora {

struct ProgressSettings {
    bool enabled = true; // false under --quiet
    // Leads every line ("glass: relaxation" gives "glass: relaxation step 12/2000 ..."); the
    // step loop's lines have none.
    std::string label;
    // The bounds the fraction done and the ETA are measured against, whichever is nearer.
    std::optional<double> t_end;
    std::optional<long> max_steps;
    // Converts internal times into the scene's units, named by time_unit.
    double time_scale = 1.0;
    std::string time_unit;
    // Times as the run's outputs give them (spec/output_units.hpp): " Gyr", or " code".
    void show_times_as(const OutputUnits& units) {
        time_scale = units.factor(Quantity::time);
        time_unit = " " + std::string(units.name(Quantity::time));
    }
    // Work shorter than quiet_start_s prints nothing; then a line every interval_s at most.
    double quiet_start_s = 3.0;
    double interval_s = 2.0;
    std::FILE* stream = stderr;
};

class ProgressReporter {
public:
    explicit ProgressReporter(ProgressSettings settings);
    // A line with the simulated time: step, t, dt, the fraction done and an ETA.
    void update(long step, double time, double dt);
    // A line for work bounded by its steps that may end earlier, on a tolerance (the glass):
    // the step of at most max_steps, what converges (state), and the longest it may still take.
    void update(long step, const std::string& state);
    // The closing line, when any line was printed: the steps taken to time, and the wall time.
    void finish(long step, double time);
    // The closing line of work without a simulated time.
    void finish(long step);

private:
    using Clock = std::chrono::steady_clock;
    double fraction_done(long step, double time) const;
    // True when a line is due now; then it is counted as printed.
    bool due();
    double elapsed() const;
    // "LABEL step N" or "step N/MAX", as the line starts.
    std::string step_text(long step) const;

    ProgressSettings settings_;
    Clock::time_point start_ = Clock::now();
    Clock::time_point last_print_ = start_;
    bool printed_ = false;
};

} // namespace remora
