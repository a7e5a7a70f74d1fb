#include "remora/core/verlet_list.hpp"

#include "remora/core/list_reach.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <omp.h>

namespace remora {

// Why covers() is enough. Let D_k be particle k's displacement since the build, g(k) its
// group, W_g the mean displacement of group g and e_k = |D_k - W_g(k)|. Take a pair (i, j)
// missing from the list, so r0 >= max(R_i, R_j) at the build. The separation now is the build
// separation shifted by D_i - D_j (images included), so
//   r >= r0 - |D_i - D_j| >= max(R_i, R_j) - (e_i + |W_g(i) - W_g(j)| + e_j).
// - One of them wide, say i: e_j + |W_g(i) - W_g(j)| is at most the largest of
//   (E_g + |W_g(i) - W_g|) over every group, E_g its largest e of any member, and covers()
//   requires 2 max(h_i, largest h) + e_i + that largest <= R_i. Then r >= 2 max(h_i, h_j).
// - Both narrow, and i the one with the larger smoothing length now (h_i >= h_j): group g(j)
//   has a narrow member with h <= h_i, so covers() bounds the bracket by the largest of
//   E_g + |W_g(i) - W_g| over groups whose smallest narrow h is at most h_i, E_g now the
//   largest e of their narrow members, and requires 2 h_i + e_i + that largest <= R_i. Then
//   r >= 2 h_i = 2 max(h_i, h_j).
// So no missing pair interacts, and none lies within the gather radius of either particle: the
// list serves the smoothing-length solve and every pair sum exactly as a fresh cell search
// would, whichever particles are wide.

void VerletList::build(const Particles& particles, const Box& box, const CellGrid& grid,
                       double skin) {
    const std::size_t count = particles.size();
    const double* h = particles.data(Field::smoothing_length);
    double total_h = 0.0, largest_h = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
        total_h += h[i];
        largest_h = std::max(largest_h, h[i]);
    }
    const ListReach reach{skin, count > 0 ? total_h / static_cast<double>(count) : 0.0};
    reach_.resize(count);
    for (std::size_t i = 0; i < count; ++i)
        reach_[i] = reach.of(h[i]);
    choose_wide(particles, skin);
    for (std::size_t i = 0; i < count; ++i)
        if (wide_[i])
            reach_[i] =
                2.0 * std::max(h[i], largest_h) + wide_budget_factor * (reach_[i] - 2.0 * h[i]);
    build_neighbour_list(particles, box, grid, pairs_, reach_);
    x0_.assign(particles[Field::position_x].begin(), particles[Field::position_x].end());
    y0_.assign(particles[Field::position_y].begin(), particles[Field::position_y].end());
    z0_.assign(particles[Field::position_z].begin(), particles[Field::position_z].end());
    deviation_.resize(count);
    displacement_.resize(count);
    built_ = true;
    ++builds_;
}

int VerletList::group_of(const Particles& particles, std::size_t i) const {
    return particles.has(Field::phase) ? static_cast<int>(particles[Field::phase][i]) : 0;
}

void VerletList::choose_wide(const Particles& particles, double skin) {
    const std::size_t count = particles.size();
    wide_.assign(count, 0);
    const auto wide_count = static_cast<std::size_t>(wide_fraction * static_cast<double>(count));
    // Without velocities (a bare set of positions) there is no mover to foresee.
    if (wide_count == 0 || !(skin > 0.0) || !particles.has(Field::velocity_x)) return;
    const double* v[3] = {particles.data(Field::velocity_x), particles.data(Field::velocity_y),
                          particles.data(Field::velocity_z)};
    const double* h = particles.data(Field::smoothing_length);
    // Each group's mean velocity: its three sums, then its member count.
    std::vector<std::array<double, 4>>& mean_velocity = mean_velocities_;
    std::fill(mean_velocity.begin(), mean_velocity.end(), std::array<double, 4>{});
    for (std::size_t i = 0; i < count; ++i) {
        const auto g = static_cast<std::size_t>(group_of(particles, i));
        if (g >= mean_velocity.size()) mean_velocity.resize(g + 1, {0.0, 0.0, 0.0, 0.0});
        for (int a = 0; a < 3; ++a)
            mean_velocity[g][a] += v[a][i];
        mean_velocity[g][3] += 1.0;
    }
    // The mean velocity of all, from the groups' sums.
    std::array<double, 3> overall{};
    for (const auto& sums : mean_velocity)
        for (int a = 0; a < 3; ++a)
            overall[a] += sums[a] / static_cast<double>(count);
    for (auto& mean : mean_velocity)
        for (int a = 0; a < 3; ++a)
            mean[a] /= std::max(mean[3], 1.0);
    // Each group's speed against the mean of all: a small group moving through a large one
    // (a clump through its medium) puts that speed into the bound of every narrow particle
    // of the large one, whose partners it may be, unless the small group is wide itself.
    group_speeds_.assign(mean_velocity.size(), 0.0);
    for (std::size_t g = 0; g < mean_velocity.size(); ++g) {
        double squared = 0.0;
        for (int a = 0; a < 3; ++a)
            squared += (mean_velocity[g][a] - overall[a]) * (mean_velocity[g][a] - overall[a]);
        group_speeds_[g] = std::sqrt(squared);
    }
    // The larger of the speed against the group's mean and the group's against all, in units
    // of the particle's own budget (its narrow reach beyond 2 h, reach_ as build() has it so
    // far): who would use it up first.
    scores_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        const auto g = static_cast<std::size_t>(group_of(particles, i));
        const auto& mean = mean_velocity[g];
        double squared = 0.0;
        for (int a = 0; a < 3; ++a)
            squared += (v[a][i] - mean[a]) * (v[a][i] - mean[a]);
        scores_[i] = {std::max(std::sqrt(squared), group_speeds_[g]) / (reach_[i] - 2.0 * h[i]),
                      static_cast<std::uint32_t>(i)};
    }
    // The wide_count largest (score, index): a set that does not depend on the sort's order.
    const auto nth = scores_.begin() + static_cast<std::ptrdiff_t>(wide_count);
    std::nth_element(scores_.begin(), nth, scores_.end(), std::greater<>());
    for (auto score = scores_.begin(); score != nth; ++score)
        wide_[score->second] = 1;
}

void VerletList::measure_groups(const Particles& particles, const Box& box) {
    const double* x = particles.data(Field::position_x);
    const double* y = particles.data(Field::position_y);
    const double* z = particles.data(Field::position_z);
    const std::size_t count = particles.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < count; ++i)
        displacement_[i] = {box.separation(x[i], x0_[i], 0), box.separation(y[i], y0_[i], 1),
                            box.separation(z[i], z0_[i], 2)};
    // The groups' sums in particle order, on one thread, so that their means have the same
    // bits whatever the thread count.
    for (Group& group : groups_)
        group = Group{};
    for (std::size_t i = 0; i < count; ++i) {
        const auto g = static_cast<std::size_t>(group_of(particles, i));
        if (g >= groups_.size()) groups_.resize(g + 1);
        for (int a = 0; a < 3; ++a)
            groups_[g].mean[a] += displacement_[i][a];
        ++groups_[g].members;
    }
    for (Group& group : groups_)
        for (double& component : group.mean)
            component /= static_cast<double>(std::max<std::size_t>(group.members, 1));
    measure_deviations(particles);
}

void VerletList::measure_deviations(const Particles& particles) {
    const double* h = particles.data(Field::smoothing_length);
    const std::size_t count = particles.size();
    const std::size_t group_count = groups_.size();
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    thread_groups_.resize(threads * group_count);
    thread_largest_h_.assign(threads, 0.0);
    // Each thread's extremes over its range, then theirs: extremes and counts are the same
    // taken in any order.
    for (Group& group : thread_groups_)
        group = Group{.smallest_h = std::numeric_limits<double>::infinity()};
#pragma omp parallel
    {
        const auto thread = static_cast<std::size_t>(omp_get_thread_num());
        Group* local = thread_groups_.data() + thread * group_count;
        double largest_h = 0.0;
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) {
            const auto g = static_cast<std::size_t>(group_of(particles, i));
            const Group& group = groups_[g];
            const double ex = displacement_[i][0] - group.mean[0],
                         ey = displacement_[i][1] - group.mean[1],
                         ez = displacement_[i][2] - group.mean[2];
            deviation_[i] = std::sqrt(ex * ex + ey * ey + ez * ez);
            local[g].largest_deviation_of_all =
                std::max(local[g].largest_deviation_of_all, deviation_[i]);
            largest_h = std::max(largest_h, h[i]);
            if (wide_[i]) continue;
            local[g].largest_deviation = std::max(local[g].largest_deviation, deviation_[i]);
            local[g].smallest_h = std::min(local[g].smallest_h, h[i]);
            ++local[g].narrow_members;
        }
        thread_largest_h_[thread] = largest_h;
    }
    largest_h_ = 0.0;
    for (Group& group : groups_)
        group.smallest_h = std::numeric_limits<double>::infinity();
    for (std::size_t thread = 0; thread < threads; ++thread) {
        largest_h_ = std::max(largest_h_, thread_largest_h_[thread]);
        for (std::size_t g = 0; g < group_count; ++g) {
            const Group& local = thread_groups_[thread * group_count + g];
            Group& group = groups_[g];
            group.largest_deviation = std::max(group.largest_deviation, local.largest_deviation);
            group.largest_deviation_of_all =
                std::max(group.largest_deviation_of_all, local.largest_deviation_of_all);
            group.smallest_h = std::min(group.smallest_h, local.smallest_h);
            group.narrow_members += local.narrow_members;
        }
    }
}

bool VerletList::covers(const Particles& particles, const Box& box) {
    if (!built_ || particles.size() != reach_.size()) return false;
    measure_groups(particles, box);
    const double* h = particles.data(Field::smoothing_length);
    const std::size_t count = particles.size();
    bool covered = true;
#pragma omp parallel for reduction(&& : covered)
    for (std::size_t i = 0; i < count; ++i) {
        const Group& own = groups_[static_cast<std::size_t>(group_of(particles, i))];
        const bool wide = wide_[i] != 0;
        double partner_bound = 0.0;
        for (const Group& other : groups_) {
            if (wide ? other.members == 0 : other.narrow_members == 0 || other.smallest_h > h[i])
                continue;
            const double wx = own.mean[0] - other.mean[0], wy = own.mean[1] - other.mean[1],
                         wz = own.mean[2] - other.mean[2];
            partner_bound = std::max(
                partner_bound, (wide ? other.largest_deviation_of_all : other.largest_deviation) +
                                   std::sqrt(wx * wx + wy * wy + wz * wz));
        }
        const double support = wide ? 2.0 * std::max(h[i], largest_h_) : 2.0 * h[i];
        covered = covered && support + deviation_[i] + partner_bound <= reach_[i];
    }
    return covered;
}

void VerletList::select_interacting(const Particles& particles, const ActiveSet& active,
                                    NeighbourList& interacting) {
    const double* __restrict h = particles.data(Field::smoothing_length);
    const double* __restrict distance = pairs_.distances.data();
    const std::uint32_t* __restrict index = pairs_.indices.data();
    const std::size_t count = particles.size();
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    interacting.offsets.resize(count + 1);
    interacting.offsets[0] = 0;
    // Room for every listed pair (uninitialised: no pass over it); each thread keeps the pairs
    // of a contiguous range of particles, written from where the range's listed pairs start,
    // so that the ranges cannot overlap, then moved down to follow one another in particle
    // order whatever the thread count. One thread moves nothing.
    resize_for_rewrite(interacting.indices, pairs_.indices.size());
    resize_for_rewrite(interacting.distances, pairs_.indices.size());
    std::uint32_t* __restrict out_index = interacting.indices.data();
    double* __restrict out_distance = interacting.distances.data();
    std::vector<std::size_t>& first = range_start_;
    std::vector<std::uint64_t>& kept_count = range_kept_;
    first.assign(threads, count);
    kept_count.assign(threads, 0);
#pragma omp parallel
    {
        const auto thread = static_cast<std::size_t>(omp_get_thread_num());
        const auto team = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t begin = count * thread / team, end = count * (thread + 1) / team;
        first[thread] = begin;
        // Each pair is written and only the kept ones advanced past, without a branch.
        std::uint64_t kept = pairs_.offsets[begin];
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint64_t before = kept;
            if (!active.contains(i)) {
                interacting.offsets[i + 1] = 0;
                continue;
            }
            for (std::uint64_t k = pairs_.offsets[i]; k < pairs_.offsets[i + 1]; ++k) {
                out_index[kept] = index[k];
                out_distance[kept] = distance[k];
                kept += distance[k] < 2.0 * std::max(h[i], h[index[k]]) ? 1 : 0;
            }
            interacting.offsets[i + 1] = kept - before;
        }
        kept_count[thread] = kept - pairs_.offsets[begin];
    }
    for (std::size_t i = 0; i < count; ++i)
        interacting.offsets[i + 1] += interacting.offsets[i];
    for (std::size_t thread = 1; thread < threads; ++thread) {
        if (first[thread] >= count) continue;
        const std::uint64_t from = pairs_.offsets[first[thread]];
        const std::uint64_t to = interacting.offsets[first[thread]];
        move_pairs_down(out_index, from, to, kept_count[thread]);
        move_pairs_down(out_distance, from, to, kept_count[thread]);
    }
    interacting.indices.resize(interacting.offsets[count]);
    interacting.distances.resize(interacting.offsets[count]);
}

} // namespace remora
