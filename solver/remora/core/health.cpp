#include "remora/core/health.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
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
constexpr std::size_t parallel_scan_size = 4096;

struct FieldRule {
    Field field;
    bool must_be_positive, must_not_be_negative;
};

// The fields to check, in the order their faults are named: a particle's own fields first,
// then the sums over its neighbours, so that a fault is named where it arose rather than in a
// neighbour it spread to. No allocation: this runs twice a step.
struct CheckedFields {
    std::array<FieldRule, field_count> rules;
    std::size_t count = 0;
    explicit CheckedFields(const Particles& particles) {
        for (const bool pair_sums : {false, true})
            for (std::size_t f = 0; f < field_count; ++f) {
                const auto field = static_cast<Field>(f);
                if (particles.has(field) && sums_over_pairs(field) == pair_sums)
                    rules[count++] = {field,
                                      field == Field::density || field == Field::smoothing_length,
                                      field == Field::internal_energy};
            }
    }
};

// True where the value breaks its field's rule: v - v is 0 exactly when v is finite.
inline bool is_bad(double value, const FieldRule& rule) {
    return (value - value != 0.0) | (rule.must_be_positive & (value <= 0.0)) |
           (rule.must_not_be_negative & (value < 0.0));
}

// Names the first particle, in the fields' order, whose value breaks its field's rule.
template <class IndexOf>
void name_the_fault(const Particles& particles, long step, std::size_t count,
                    const CheckedFields& fields, IndexOf index_of) {
    const auto& ids = particles.ids();
    for (std::size_t f = 0; f < fields.count; ++f) {
        const FieldRule& rule = fields.rules[f];
        const auto& values = particles[rule.field];
        const std::string name(field_name(rule.field));
        for (std::size_t n = 0; n < count; ++n) {
            const std::size_t i = index_of(n);
            const double value = values[i];
            if (!std::isfinite(value))
                throw NumericalError(ids[i], step, name, "is " + value_text(value));
            if (rule.must_be_positive && value <= 0.0)
                throw NumericalError(ids[i], step, name,
                                     "is not positive (" + value_text(value) + ")");
            if (rule.must_not_be_negative && value < 0.0)
                throw NumericalError(ids[i], step, name, "is negative (" + value_text(value) + ")");
        }
    }
}

// index_of(n) for n < count: the particles to check. A branch-free scan of every field first,
// each thread over its range of the particles, in one parallel region rather than one for
// each of the twenty or so fields (a serial scan was 3% of a two-thread step, the other thread
// idle); the loop that names the particle runs only when it finds something.
template <class IndexOf>
void check_indices(const Particles& particles, long step, std::size_t count, IndexOf index_of) {
    const CheckedFields fields(particles);
    int any_bad = 0;
#pragma omp parallel reduction(| : any_bad) if (count > parallel_scan_size)
    {
        const auto thread = static_cast<std::size_t>(omp_get_thread_num());
        const auto team = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t begin = count * thread / team, end = count * (thread + 1) / team;
        for (std::size_t f = 0; f < fields.count; ++f) {
            const FieldRule rule = fields.rules[f];
            const double* values = particles[rule.field].data();
            for (std::size_t n = begin; n < end; ++n)
                any_bad |= is_bad(values[index_of(n)], rule);
        }
    }
    if (any_bad) name_the_fault(particles, step, count, fields, index_of);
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
