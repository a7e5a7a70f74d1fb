#include "remora/io/series.hpp"

#include <stdexcept>

namespace remora {

SeriesWriter::SeriesWriter(const std::filesystem::path& file, const OutputUnits& units)
    : file_(file), units_(units), stream_(file) {
    if (!stream_) throw std::runtime_error(file.string() + ": cannot open the time series");
    stream_.precision(17);
    stream_ << "step," << units.column("time", Quantity::time) << ','
            << units.column("dt", Quantity::time) << ',' << units.column("mass", Quantity::mass);
    for (const char* axis : {"momentum_x", "momentum_y", "momentum_z"})
        stream_ << ',' << units.column(axis, Quantity::momentum);
    for (const char* energy : {"kinetic_energy", "thermal_energy", "total_energy"})
        stream_ << ',' << units.column(energy, Quantity::energy);
    stream_ << '\n';
}

void SeriesWriter::write(long step, double time, double dt, const ConservedTotals& totals) {
    const double to_time = units_.factor(Quantity::time);
    const double to_momentum = units_.factor(Quantity::momentum);
    const double to_energy = units_.factor(Quantity::energy);
    stream_ << step << ',' << time * to_time << ',' << dt * to_time << ','
            << totals.mass * units_.factor(Quantity::mass) << ','
            << totals.momentum[0] * to_momentum << ',' << totals.momentum[1] * to_momentum << ','
            << totals.momentum[2] * to_momentum << ',' << totals.kinetic_energy * to_energy << ','
            << totals.thermal_energy * to_energy << ',' << totals.total_energy() * to_energy
            << '\n';
}

void SeriesWriter::close() {
    stream_.close();
    if (!stream_) throw std::runtime_error(file_.string() + ": writing the time series failed");
}

} // namespace remora
