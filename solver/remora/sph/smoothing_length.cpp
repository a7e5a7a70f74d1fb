#include "remora/sph/smoothing_length.hpp"

#include "remora/core/health.hpp"
#include "remora/core/kernel.hpp"
#include "remora/core/neighbour_simd.hpp"
#include "remora/sph/rank_selection.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <numeric>
#include <span>
#include <sstream>

namespace remora {

namespace {

// (4 pi / 3) (2h)^3 W = (32/3) w(q): the count depends on h only through q = r/h.
constexpr double count_factor = 32.0 / 3.0;

// A first search reaches this far beyond 2h, so that an h that grows a little between steps
// needs no second search.
constexpr double search_margin = 1.25;

struct CountAndSlope {
    double count = 0.0; // N_i(h)
    double slope = 0.0; // dN_i/dh
};

// Over the distances r_ij, self excluded (it adds w(0) = 1 and no slope), each neighbour
// weighted by m_j / m_i under the mass rule (weights empty under the count rule). Branch-free,
// so that the loops vectorise: every Newton step runs one.
CountAndSlope count_and_slope(std::span<const double> distances, std::span<const double> weights,
                              double h) {
    const double inverse_h = 1.0 / h;
    const double* __restrict r = distances.data();
    const double* __restrict weight = weights.data();
    double count = 1.0, slope = 0.0;
    if (weights.empty()) {
#pragma omp simd reduction(+ : count, slope)
        for (std::size_t k = 0; k < distances.size(); ++k) {
            const double q = r[k] * inverse_h;
            count += kernel::shape_blended(q);
            slope += kernel::shape_derivative_blended(q) * q;
        }
    } else {
#pragma omp simd reduction(+ : count, slope)
        for (std::size_t k = 0; k < distances.size(); ++k) {
            const double q = r[k] * inverse_h;
            count += weight[k] * kernel::shape_blended(q);
            slope += weight[k] * kernel::shape_derivative_blended(q) * q;
        }
    }
    return {count_factor * count, -count_factor * slope * inverse_h}; // d w(r/h)/dh
}

// What weights a neighbour in i's count beyond 1: m_j / m_i under the mass rule, and 0 for a
// cold neighbour of a hot particle under phase decoupling, whose h is then set by the phase
// its density sums (density.hpp).
struct NeighbourWeighting {
    const double* mass = nullptr;            // the mass rule's, else null
    const double* internal_energy = nullptr; // phase decoupling's, else null
    PhaseDecoupling decoupling{};

    static NeighbourWeighting of(const Particles& particles, const SphConfig& config,
                                 const std::optional<PhaseDecoupling>& decoupling) {
        NeighbourWeighting weighting;
        if (config.smoothing_length_rule == SmoothingLengthRule::mass)
            weighting.mass = particles.data(Field::mass);
        if (decoupling) {
            weighting.internal_energy = particles.data(Field::internal_energy);
            weighting.decoupling = *decoupling;
        }
        return weighting;
    }

    // i's neighbours' weights, left empty where every weight is 1.
    template <class Index>
    void collect(std::size_t i, std::span<const Index> indices,
                 std::vector<double>& weights) const {
        weights.clear();
        const bool hot = internal_energy && internal_energy[i] > decoupling.hot_energy;
        if (!mass && !hot) return;
        for (const Index j : indices) {
            const bool left_out = hot && internal_energy[j] < decoupling.cold_energy;
            weights.push_back(left_out ? 0.0 : mass ? mass[j] / mass[i] : 1.0);
        }
    }
};

// Distances to every particle within radius of i but itself, and those particles.
void collect_distances(const Particles& particles, const Box& box, const CellGrid& grid,
                       std::size_t i, double radius, std::vector<double>& distances,
                       std::vector<std::uint32_t>& indices) {
    // Raw pointers: the push_back below could alias a vector's storage for the compiler.
    const double* __restrict x = particles.data(Field::position_x);
    const double* __restrict y = particles.data(Field::position_y);
    const double* __restrict z = particles.data(Field::position_z);
    const double xi = x[i], yi = y[i], zi = z[i];
    const double radius_squared = radius * radius;
    distances.clear();
    indices.clear();
    grid.for_each_candidate(xi, yi, zi, radius, [&](std::uint32_t j) {
        if (j == i) return;
        const double dx = box.separation(xi, x[j], 0);
        const double dy = box.separation(yi, y[j], 1);
        const double dz = box.separation(zi, z[j], 2);
        const double r_squared = dx * dx + dy * dy + dz * dz;
        if (r_squared < radius_squared) {
            distances.push_back(std::sqrt(r_squared));
            indices.push_back(j);
        }
    });
}

double mean_of(const std::vector<double>& values) {
    return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

enum class Outcome { converged, needs_wider_search, failed };

// The study's rule: h is half the distance to the N_SPH-th nearest counted neighbour, then
// floored. The selection starts from the last h (rank_selection.hpp) and leaves the distances
// in the order of the caller's pair data. The distances hold every particle within 2 h_limit of
// i, so fewer than N_SPH counted among them means the N_SPH-th lies further out.
Outcome select_within(std::span<const double> distances, std::span<const double> weights,
                      double h_limit, const SphConfig& config, double& h) {
    const auto rank = static_cast<std::size_t>(config.neighbours);
    const std::optional<double> nth = nth_smallest(distances, weights, rank, 2.0 * h);
    if (!nth || 0.5 * *nth > h_limit) return Outcome::needs_wider_search;
    h = std::max(0.5 * *nth, config.h_min);
    return Outcome::converged;
}

// Root search on the collected distances. The count rises monotonically with h, so a
// bisection bracket [low, high] safeguards every Newton step.
Outcome solve_within(std::span<const double> distances, std::span<const double> weights,
                     double h_limit, const SphConfig& config, double& h, int& iterations) {
    if (config.smoothing_length_rule == SmoothingLengthRule::neighbour_count) {
        iterations = 1;
        return select_within(distances, weights, h_limit, config, h);
    }
    const double tolerance = config.h_tolerance * config.neighbours;
    double low = 0.0, high = h_limit;
    bool bracketed_above = false; // has a count above the target been seen?
    h = std::clamp(h, config.h_min, h_limit);
    for (; iterations < config.h_max_iterations; ++iterations) {
        const auto [count, slope] = count_and_slope(distances, weights, h);
        const double residual = count - config.neighbours;
        if (std::abs(residual) <= tolerance) return Outcome::converged;
        if (residual > 0.0 && h <= config.h_min) {
            h = config.h_min; // the floor already encloses enough neighbours
            return Outcome::converged;
        }
        if (residual < 0.0 && h >= h_limit) return Outcome::needs_wider_search;
        (residual < 0.0 ? low : high) = h;
        bracketed_above = bracketed_above || residual > 0.0;
        double next = slope > 0.0 ? h - residual / slope : 0.5 * (low + high);
        if (!bracketed_above && !(next < high))
            next = h_limit; // test the edge of the search
        else if (!(next > low && next < high))
            next = 0.5 * (low + high);
        h = std::max(next, config.h_min);
    }
    return Outcome::failed;
}

enum class Failure { none, not_converged, too_wide };

// The slow path, for a particle whose root lies beyond its first search: widen and retry,
// counting on from the iterations already spent.
Failure solve_wider(const Particles& particles, const Box& box, const CellGrid& grid,
                    const SphConfig& config, std::size_t i, double radius, double& h,
                    const NeighbourWeighting& weighting, int& iterations,
                    std::vector<double>& distances, std::vector<double>& weights) {
    thread_local std::vector<std::uint32_t> indices;
    for (;;) {
        if (radius >= grid.max_radius()) return Failure::too_wide;
        radius = std::min(1.5 * radius, grid.max_radius());
        collect_distances(particles, box, grid, i, radius, distances, indices);
        weighting.collect<std::uint32_t>(i, indices, weights);
        const Outcome outcome =
            solve_within(distances, weights, 0.5 * radius, config, h, iterations);
        if (outcome == Outcome::converged) return Failure::none;
        if (outcome == Outcome::failed) return Failure::not_converged;
    }
}

void fill_positions(const Particles& particles, std::vector<PositionRecord>& records) {
    const double* x = particles.data(Field::position_x);
    const double* y = particles.data(Field::position_y);
    const double* z = particles.data(Field::position_z);
    const std::size_t count = particles.size();
    records.resize(count);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < count; ++i)
        records[i] = {x[i], y[i], z[i], 0.0};
}

double mean_density_guess(const Particles& particles, const Box& box, const SphConfig& config) {
    const double number_density = static_cast<double>(particles.size()) / box.volume();
    return 0.5 * std::cbrt(3.0 * config.neighbours / (4.0 * std::numbers::pi * number_density));
}

[[noreturn]] void report_failure(const Particles& particles, const SphConfig& config, std::size_t i,
                                 Failure failure, long step) {
    std::ostringstream problem;
    if (failure == Failure::not_converged)
        problem << "did not converge in " << config.h_max_iterations << " iterations";
    else
        problem << "needs a kernel support wider than half the periodic box";
    problem << " (h = " << particles[Field::smoothing_length][i]
            << ", target N_SPH = " << config.neighbours << ")";
    throw NumericalError(particles.ids()[i], step, "smoothing_length", problem.str());
}

} // namespace

SmoothingLengthStats solve_smoothing_lengths(Particles& particles, const Box& box,
                                             const SphConfig& config, CellGrid& grid, long step,
                                             const ActiveSet& active,
                                             const std::optional<PhaseDecoupling>& decoupling) {
    auto& h = particles[Field::smoothing_length];
    const NeighbourWeighting weighting = NeighbourWeighting::of(particles, config, decoupling);
    const std::size_t count = particles.size();
    const double guess = mean_density_guess(particles, box, config);
    for (auto& value : h)
        value = std::max(value > 0.0 ? value : guess, config.h_min);
    grid.build(particles, box, config.cell_size * mean_of(h));

    // Each cell's candidates are gathered once for all its particles; a particle whose root
    // lies beyond the cell's reach searches again on its own.
    const auto& order = grid.order();
    auto radius_of_cell = [&](std::size_t cell) {
        double largest = 0.0;
        for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k)
            largest = std::max(largest, h[order[k]]);
        return std::min(2.0 * search_margin * largest, grid.max_radius());
    };
    std::atomic<int> max_iterations = 0;
    std::size_t first_failed = count; // the lowest failing index, for a reproducible message
    Failure failure = Failure::none;
    for_each_particle_with_candidates(
        particles, box, grid, nullptr, radius_of_cell,
        [&](std::uint32_t i, const CandidateBlock& block) {
            if (!active.contains(i)) return;
            thread_local std::vector<double> distances, weights; // reused, never shrunk
            thread_local std::vector<std::uint32_t> indices;
            const double radius = std::min(2.0 * search_margin * h[i], grid.max_radius());
            const double radius_squared = radius * radius;
            distances.clear();
            indices.clear();
            for (std::size_t k = 0; k < block.size(); ++k)
                if (block.distance_squared[k] < radius_squared && block.index[k] != i) {
                    distances.push_back(std::sqrt(block.distance_squared[k]));
                    indices.push_back(block.index[k]);
                }
            weighting.collect<std::uint32_t>(i, indices, weights);
            int iterations = 0;
            Failure outcome = Failure::none;
            switch (solve_within(distances, weights, 0.5 * radius, config, h[i], iterations)) {
            case Outcome::converged:
                break;
            case Outcome::failed:
                outcome = Failure::not_converged;
                break;
            case Outcome::needs_wider_search:
                outcome = solve_wider(particles, box, grid, config, i, radius, h[i], weighting,
                                      iterations, distances, weights);
            }
            for (int seen = max_iterations.load(); iterations > seen;)
                max_iterations.compare_exchange_weak(seen, iterations);
            if (outcome == Failure::none) return;
#pragma omp critical(smoothing_length_failure)
            if (i < first_failed) {
                first_failed = i;
                failure = outcome;
            }
        });
    if (first_failed < count) report_failure(particles, config, first_failed, failure, step);
    grid.build(particles, box, config.cell_size * mean_of(h));
    return {max_iterations.load()};
}

bool solve_smoothing_lengths_in_list(Particles& particles, const Box& box, const SphConfig& config,
                                     VerletList& list, const ActiveSet& active,
                                     const std::optional<PhaseDecoupling>& decoupling,
                                     bool distances_current) {
    double* h = particles.data(Field::smoothing_length);
    const NeighbourWeighting weighting = NeighbourWeighting::of(particles, config, decoupling);
    const NeighbourList& pairs = list.pairs();
    double* __restrict distance = list.distances();
    const std::size_t count = active.size();
    // This thread's, reused and never shrunk; the OpenMP threads read it through the pointer.
    thread_local std::vector<PositionRecord> storage;
    if (!distances_current) fill_positions(particles, storage);
    const PositionRecord* position = storage.data();
    // The distances of a block of particles, then their solves: a solve that read distances
    // stored just before would wait on the stores (masked stores do not forward to loads on
    // AMD's Zen 4), and the block's few kilobytes stay in the L1 cache meanwhile.
    constexpr std::size_t block = 16;
    const std::size_t blocks = (count + block - 1) / block;
    bool solved = true;
#pragma omp parallel for schedule(static) reduction(&& : solved)
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = b * block, last = std::min(first + block, count);
        if (!distances_current)
            for (std::size_t n = first; n < last; ++n) {
                const std::size_t i = active[n];
                const std::uint64_t begin = pairs.offsets[i], end = pairs.offsets[i + 1];
                distances_from_particle(position, i, pairs.indices.data() + begin, end - begin, box,
                                        distance + begin);
            }
        for (std::size_t n = first; n < last; ++n) {
            const std::size_t i = active[n];
            const std::uint64_t begin = pairs.offsets[i], end = pairs.offsets[i + 1];
            thread_local std::vector<double> weights;
            weighting.collect<std::uint32_t>(i, {pairs.indices.data() + begin, end - begin},
                                             weights);
            int iterations = 0;
            solved = solved &&
                     solve_within({distance + begin, distance + end}, weights, 0.5 * list.reach(i),
                                  config, h[i], iterations) == Outcome::converged;
        }
    }
    return solved;
}

} // namespace remora
