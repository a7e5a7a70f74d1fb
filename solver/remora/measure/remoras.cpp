#include "remora/measure/remoras.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace remora::measure {

namespace {

constexpr std::array<Field, 3> position_fields{Field::position_x, Field::position_y,
                                               Field::position_z};

// x_i - centre, minimum image.
Vector3 offset_from(const Particles& particles, const Box& box, std::size_t i,
                    const Vector3& centre) {
    Vector3 offset;
    for (int a = 0; a < 3; ++a)
        offset[a] = box.separation(particles[position_fields[a]][i], centre[a], a);
    return offset;
}

double squared_norm(const Vector3& v) {
    return v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
}

constexpr std::array<Field, 3> velocity_fields{Field::velocity_x, Field::velocity_y,
                                               Field::velocity_z};

} // namespace

std::vector<RemoraRule> remora_rules(const RemoraRule& main) {
    return {main,
            {0.75 * main.radius_h_hot, main.speed_fraction},
            {1.5 * main.radius_h_hot, main.speed_fraction},
            {main.radius_h_hot, 2.0 * main.speed_fraction},
            {main.radius_h_hot, 0.5 * main.speed_fraction}};
}

RemoraTracker::RemoraTracker(std::uint64_t max_id, std::vector<RemoraRule> rules, double transient,
                             const OutputUnits& units)
    : longest_trap_(max_id + 1, 0.0), last_seen_(max_id + 1, 0), transient_(transient),
      units_(units) {
    for (const RemoraRule& rule : rules)
        counts_.push_back({rule, std::vector<double>(max_id + 1, 0.0)});
}

long RemoraTracker::update(const Particles& particles, const Box& box, const ClumpSample& clump,
                           double dt) {
    const auto& phase = particles[Field::phase];
    const auto& ids = particles.ids();
    std::vector<double> radius, dwell;
    double watch_radius = 0.0;
    for (const RuleCount& count : counts_) {
        radius.push_back(count.rule.radius_h_hot * clump.mean_h_hot);
        // Without relative motion nothing flows past, and no particle can be told trapped.
        dwell.push_back(clump.speed > 0.0
                            ? 2.0 * radius.back() / (count.rule.speed_fraction * clump.speed)
                            : std::numeric_limits<double>::infinity());
        watch_radius = std::max(watch_radius, radius.back());
    }
    std::vector<long> remoras(counts_.size(), 0);
    // Only a particle within the watch radius, which no rule's radius exceeds, can be trapped
    // under any rule. The rest are skipped on their squared distance (with a margin far
    // beyond hypot's rounding), and of them only those timed at the last update have a time
    // to clear: a pass over a few particles, not over five trap times of every one.
    ++updates_;
    newly_timed_.clear();
    const double skip_squared = watch_radius * watch_radius * (1.0 + 1e-9);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (phase[i] == 1.0) continue;
        const Vector3 offset = offset_from(particles, box, i, clump.position);
        if (squared_norm(offset) > skip_squared) continue;
        const double distance = std::hypot(offset[0], offset[1], offset[2]);
        const std::uint64_t id = ids[i];
        bool timed = false;
        for (std::size_t k = 0; k < counts_.size(); ++k) {
            double& time = counts_[k].trapped_time[id];
            time = distance < radius[k] ? time + dt : 0.0;
            remoras[k] += time > dwell[k];
            timed = timed || time != 0.0;
        }
        last_seen_[id] = updates_;
        if (timed) newly_timed_.push_back(id);
        longest_trap_[id] = std::max(longest_trap_[id], counts_.front().trapped_time[id]);
        if (distance < watch_radius) {
            Vector3 relative_velocity;
            for (int a = 0; a < 3; ++a)
                relative_velocity[a] = particles[velocity_fields[a]][i] - clump.velocity[a];
            paths_[id].push_back({clump.time, offset, relative_velocity,
                                  counts_.front().trapped_time[id] > dwell.front()});
        }
    }
    for (const std::uint64_t id : timed_)
        if (last_seen_[id] != updates_)
            for (RuleCount& count : counts_)
                count.trapped_time[id] = 0.0;
    timed_.swap(newly_timed_);
    const bool measured = clump.time >= transient_;
    if (measured) measured_time_ += dt;
    for (std::size_t k = 0; k < counts_.size(); ++k) {
        RuleCount& count = counts_[k];
        if (measured) count.weighted_count += static_cast<double>(remoras[k]) * dt;
        count.max = std::max(count.max, remoras[k]);
        count.final = remoras[k];
    }
    return remoras.front();
}

// Ties go to the lowest id, so that the choice does not depend on the hash order.
std::uint64_t RemoraTracker::longest_trapped_id() const {
    const auto shorter = [&](const auto& a, const auto& b) {
        const double trap_a = longest_trap_[a.first], trap_b = longest_trap_[b.first];
        return trap_a < trap_b || (trap_a == trap_b && a.first > b.first);
    };
    return std::max_element(paths_.begin(), paths_.end(), shorter)->first;
}

nlohmann::json RemoraTracker::summary() const {
    auto count_json = [&](const RuleCount& count) {
        return nlohmann::json{
            {"radius_h_hot", count.rule.radius_h_hot},
            {"speed_fraction", count.rule.speed_fraction},
            {"mean", measured_time_ > 0.0 ? count.weighted_count / measured_time_ : 0.0},
            {"max", count.max},
            {"final", count.final}};
    };
    nlohmann::json record = count_json(counts_.front());
    record["variants"] = nlohmann::json::array();
    for (std::size_t k = 1; k < counts_.size(); ++k)
        record["variants"].push_back(count_json(counts_[k]));
    if (!paths_.empty()) {
        const std::uint64_t id = longest_trapped_id();
        const auto& path = paths_.at(id);
        record["path"] = {{"particle_id", id},
                          {"longest_trap", longest_trap_[id]},
                          {"remora", std::any_of(path.begin(), path.end(),
                                                 [](const PathPoint& p) { return p.remora; })}};
    }
    return record;
}

void RemoraTracker::write_path_csv(const std::filesystem::path& file) const {
    std::ofstream stream(file);
    stream.precision(10);
    stream << units_.column("time", Quantity::time);
    for (const char* axis : {"dx", "dy", "dz"})
        stream << ',' << units_.column(axis, Quantity::length);
    for (const char* axis : {"dvx", "dvy", "dvz"})
        stream << ',' << units_.column(axis, Quantity::velocity);
    stream << ",remora\n";
    const double to_length = units_.factor(Quantity::length);
    const double to_velocity = units_.factor(Quantity::velocity);
    if (!paths_.empty())
        for (const PathPoint& p : paths_.at(longest_trapped_id())) {
            stream << p.time * units_.factor(Quantity::time);
            for (const double x : p.offset)
                stream << ',' << x * to_length;
            for (const double v : p.relative_velocity)
                stream << ',' << v * to_velocity;
            stream << ',' << p.remora << '\n';
        }
    stream.close();
    if (!stream) throw std::runtime_error(file.string() + ": writing the remora path failed");
}

RadialDistribution::RadialDistribution(double shell_width, double max_radius)
    : shell_width_(shell_width),
      counts_(static_cast<std::size_t>(std::ceil(max_radius / shell_width)), 0.0) {}

void RadialDistribution::accumulate(const Particles& particles, const Box& box,
                                    const ClumpSample& clump) {
    const auto& phase = particles[Field::phase];
    long hot = 0;
    // Beyond the last shell on the squared distance, with a margin far beyond hypot's rounding:
    // most of the box, and no hypot for it.
    const double outermost = static_cast<double>(counts_.size()) * shell_width_;
    const double skip_squared = outermost * outermost * (1.0 + 1e-9);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (phase[i] == 1.0) continue;
        ++hot;
        const Vector3 offset = offset_from(particles, box, i, clump.position);
        if (squared_norm(offset) > skip_squared) continue;
        const auto shell =
            static_cast<std::size_t>(std::hypot(offset[0], offset[1], offset[2]) / shell_width_);
        if (shell < counts_.size()) counts_[shell] += 1.0;
    }
    expected_per_volume_ += static_cast<double>(hot) / box.volume();
}

void RadialDistribution::write_csv(const std::filesystem::path& file,
                                   const OutputUnits& units) const {
    std::ofstream stream(file);
    stream.precision(10);
    stream << units.column("radius", Quantity::length) << ",correlation\n";
    for (std::size_t k = 0; k < counts_.size(); ++k) {
        const double inner = k * shell_width_, outer = (k + 1) * shell_width_;
        const double volume =
            4.0 / 3.0 * std::numbers::pi * (outer * outer * outer - inner * inner * inner);
        const double expected = expected_per_volume_ * volume;
        stream << 0.5 * (inner + outer) * units.factor(Quantity::length) << ','
               << (expected > 0.0 ? counts_[k] / expected : 0.0) << '\n';
    }
    stream.close();
    if (!stream)
        throw std::runtime_error(file.string() + ": writing the radial distribution failed");
}

} // namespace remora::measure
