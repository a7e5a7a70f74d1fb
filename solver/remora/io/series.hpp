#pragma once
// The time series: one CSV row of conserved totals per step, in the output units, each
// column named with its unit (time_gyr, total_energy_erg).
#include "remora/measure/diagnostics.hpp"
#include "remora/spec/output_units.hpp"

#include <filesystem>
#include <fstream>

namespace remora {

class SeriesWriter {
public:
    SeriesWriter(const std::filesystem::path& file, const OutputUnits& units);
    void write(long step, double time, double dt, const ConservedTotals& totals);
    void close();

private:
    std::filesystem::path file_;
    OutputUnits units_;
    std::ofstream stream_;
};

} // namespace remora
