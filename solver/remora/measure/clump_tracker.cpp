#include "remora/measure/clump_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace remora::measure {
namespace {

// The clump's half-mass and outermost radii about its centre of mass, by minimum image.
void measure_clump_size(const Particles& particles, const Box& box, ClumpSample& sample) {
    const auto& phase = particles[Field::phase];
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    std::vector<double> radii;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (phase[i] != 1.0) continue;
        double squared = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double d = box.separation(particles[coordinates[a]][i], sample.position[a], a);
            squared += d * d;
        }
        radii.push_back(std::sqrt(squared));
    }
    const ClumpSize size = clump_size(std::move(radii));
    sample.half_mass_radius = size.half_mass_radius;
    sample.outer_radius = size.outer_radius;
}

} // namespace

ClumpSize clump_size(std::vector<double> distances) {
    if (distances.empty()) throw std::invalid_argument("a clump without particles has no size");
    const auto middle = distances.begin() + static_cast<std::ptrdiff_t>(distances.size() / 2);
    std::nth_element(distances.begin(), middle, distances.end());
    return {*middle, *std::max_element(middle, distances.end())};
}

ClumpSample sample_clump(const Particles& particles, const Box& box, double time,
                         const Vector3& forcing_force) {
    const auto& phase = particles[Field::phase];
    const auto& mass = particles[Field::mass];
    const auto& h = particles[Field::smoothing_length];
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    const Field velocities[] = {Field::velocity_x, Field::velocity_y, Field::velocity_z};
    ClumpSample sample;
    sample.time = time;
    sample.forcing_force = forcing_force;
    double hot_mass = 0.0;
    long clump_count = 0, hot_count = 0;
    Vector3 anchor{}, offset{}, clump_momentum{}, hot_momentum{};
    bool anchored = false;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const bool in_clump = phase[i] == 1.0;
        if (in_clump && !anchored) {
            for (int a = 0; a < 3; ++a)
                anchor[a] = particles[coordinates[a]][i];
            anchored = true;
        }
        for (int a = 0; a < 3; ++a) {
            const double momentum = mass[i] * particles[velocities[a]][i];
            (in_clump ? clump_momentum : hot_momentum)[a] += momentum;
            if (in_clump)
                offset[a] += mass[i] * box.separation(particles[coordinates[a]][i], anchor[a], a);
        }
        if (in_clump) {
            sample.clump_mass += mass[i];
            sample.mean_h_clump += h[i];
            ++clump_count;
        } else {
            hot_mass += mass[i];
            sample.mean_h_hot += h[i];
            ++hot_count;
        }
    }
    if (clump_count == 0) throw std::invalid_argument("the scene has no clump particles");
    sample.mean_h_clump /= static_cast<double>(clump_count);
    if (hot_count) sample.mean_h_hot /= static_cast<double>(hot_count);
    double speed_squared = 0.0;
    for (int a = 0; a < 3; ++a) {
        sample.position[a] = box.wrap(anchor[a] + offset[a] / sample.clump_mass, a);
        const double hot_velocity = hot_mass > 0.0 ? hot_momentum[a] / hot_mass : 0.0;
        sample.velocity[a] = clump_momentum[a] / sample.clump_mass;
        sample.relative_velocity[a] = sample.velocity[a] - hot_velocity;
        speed_squared += sample.relative_velocity[a] * sample.relative_velocity[a];
    }
    sample.speed = std::sqrt(speed_squared);
    measure_clump_size(particles, box, sample);
    return sample;
}

ClumpSeriesWriter::ClumpSeriesWriter(const std::filesystem::path& file, const OutputUnits& units)
    : file_(file), units_(units), stream_(file) {
    if (!stream_) throw std::runtime_error(file.string() + ": cannot open the clump series");
    stream_.precision(12);
    stream_ << units.column("time", Quantity::time);
    for (const char* axis : {"x", "y", "z"})
        stream_ << ',' << units.column(axis, Quantity::length);
    for (const char* axis : {"relative_vx", "relative_vy", "relative_vz", "speed"})
        stream_ << ',' << units.column(axis, Quantity::velocity);
    for (const char* axis : {"forcing_fx", "forcing_fy", "forcing_fz"})
        stream_ << ',' << units.column(axis, Quantity::force);
    stream_ << ',' << units.column("mean_h_clump", Quantity::length) << ','
            << units.column("mean_h_hot", Quantity::length) << ','
            << units.column("half_mass_radius", Quantity::length) << ','
            << units.column("outer_radius", Quantity::length) << ",remoras\n";
}

void ClumpSeriesWriter::write(const ClumpSample& s) {
    const double to_length = units_.factor(Quantity::length);
    const double to_velocity = units_.factor(Quantity::velocity);
    const double to_force = units_.factor(Quantity::force);
    stream_ << s.time * units_.factor(Quantity::time);
    for (const double x : s.position)
        stream_ << ',' << x * to_length;
    for (const double v : s.relative_velocity)
        stream_ << ',' << v * to_velocity;
    stream_ << ',' << s.speed * to_velocity;
    for (const double f : s.forcing_force)
        stream_ << ',' << f * to_force;
    stream_ << ',' << s.mean_h_clump * to_length << ',' << s.mean_h_hot * to_length << ','
            << s.half_mass_radius * to_length << ',' << s.outer_radius * to_length << ','
            << s.remoras << '\n';
}

void ClumpSeriesWriter::close() {
    stream_.close();
    if (!stream_) throw std::runtime_error(file_.string() + ": writing the clump series failed");
}

} // namespace remora::measure
