#include "remora/core/health.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace remora {

namespace {

std::string describe(std::uint64_t particle_id, long step, const std::string& quantity,
                     const std::string& problem) {
    std::ostringstream message;
    message << "numerical failure at step " << step << ", particle id " << particle_id << ": "
            << quantity << " " << problem;
    return message.str();
}

std::string value_text(double value) {
    std::ostringstream text;
    text.precision(17);
    text << value;
    return text.str();
}

// Fields that sum over neighbour pairs: a bad value in one particle reaches its neighbours'
// entries in these within the same force evaluation, so they are checked after every field of
// the particles' own state, and the message names the particle where the fault arose.
bool sums_over_pairs(Field field) {
    switch (field) {
    case Field::acceleration_x:
    case Field::acceleration_y:
    case Field::acceleration_z:
    case Field::internal_energy_rate:
    case Field::max_viscous_mu:
    case Field::velocity_divergence:
    case Field::velocity_curl:
    case Field::balsara_factor:
        return true;
    default:
        return false;
    }
}

} // namespace

NumericalError::NumericalError(std::uint64_t particle_id_, long step_, const std::string& quantity_,
                               const std::string& problem)
    : std::runtime_error(describe(particle_id_, step_, quantity_, problem)),
      particle_id(particle_id_), step(step_), quantity(quantity_) {}

namespace {

// Below this many particles a scan stays on one thread: starting the others costs more.
constexpr std::size_t parallel_scan_size = 20000;

// index_of(n) for n < count: the particles to check.
template <class IndexOf>
void check_indices(const Particles& particles, long step, std::size_t count, IndexOf index_of) {
    const auto& ids = particles.ids();
    auto check = [&](Field field) {
        const auto& values = particles[field];
        const std::string_view name = field_name(field);
        const bool must_be_positive = field == Field::density || field == Field::smoothing_length;
        const bool must_not_be_negative = field == Field::internal_energy;
        // A branch-free scan first (v - v is 0 exactly when v is finite), on every thread for
        // a large set (a serial scan was 3% of a two-thread step, the other thread idle); the
        // loop that names the particle runs only when it finds something.
        int any_bad = 0;
#pragma omp parallel for reduction(| : any_bad) if (count > parallel_scan_size)
        for (std::size_t n = 0; n < count; ++n) {
            const double value = values[index_of(n)];
            any_bad |= (value - value != 0.0) | (must_be_positive & (value <= 0.0)) |
                       (must_not_be_negative & (value < 0.0));
        }
        if (!any_bad) return;
        for (std::size_t n = 0; n < count; ++n) {
            const std::size_t i = index_of(n);
            const double value = values[i];
            if (!std::isfinite(value))
                throw NumericalError(ids[i], step, std::string(name), "is " + value_text(value));
            if (must_be_positive && value <= 0.0)
                throw NumericalError(ids[i], step, std::string(name),
                                     "is not positive (" + value_text(value) + ")");
            if (must_not_be_negative && value < 0.0)
                throw NumericalError(ids[i], step, std::string(name),
                                     "is negative (" + value_text(value) + ")");
        }
    };
    // A particle's own fields first, then the sums over its neighbours, so that a fault is
    // named where it arose rather than in a neighbour it spread to. No allocation: this runs
    // twice a step.
    for (const bool pair_sums : {false, true})
        for (std::size_t f = 0; f < field_count; ++f) {
            const auto field = static_cast<Field>(f);
            if (particles.has(field) && sums_over_pairs(field) == pair_sums) check(field);
        }
}

} // namespace

void check_particles(const Particles& particles, long step) {
    check_indices(particles, step, particles.size(), [](std::size_t n) { return n; });
}

void check_particles(const Particles& particles, long step, const ActiveSet& active) {
    // Every particle: a scan of contiguous values, in SIMD lanes, rather than a gather through
    // the index list (3.8% of a 65 000-particle drag run).
    if (active.everyone()) return check_particles(particles, step);
    check_indices(particles, step, active.size(), [&](std::size_t n) { return active[n]; });
}

} // namespace remora
