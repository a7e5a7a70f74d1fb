#pragma once
// A neighbour list kept over several steps (a Verlet list with a skin). At its build it holds
// every pair within max(R_i, R_j), R_i = 2 h_i + 2 skin max(h_i, mean h) (ListReach), so that
// the smoothing-length solve and the pair sums of later steps need no cell search while
// particles have moved, and smoothing lengths have grown, by less than the skin allows.
// covers() checks that, with the bound proved in verlet_list.cpp.
//
// A few particles move much further than the rest (in a drag scene the gas streaming past the
// clump, and stripped clump particles), and one of them alone used to end a list
// (results/bench.md). So the fastest movers at the build, a wide_fraction of the particles, get
// a wide reach: 2 max(h_i, largest h) and wide_budget_factor times their skin. They then vouch
// for every pair of their own, and the others' bound leaves them out. A particle's speed here
// is the larger of its speed against its group's mean velocity and its group's against the
// mean of all: a clump moving through its medium as a whole is wide, so that its motion no
// longer enters the bound of every particle of the medium.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace remora {

class VerletList {
public:
    // Measured on the drag cells (results/bench.md): with the clump wide, 2% at three times
    // the skin takes the Mach 1 cell from 24 list builds to 14 and the Mach 2 cell from 48 to
    // 26, where 1% at twice the skin gave 20 and 38.
    static constexpr double wide_fraction = 0.02;
    static constexpr double wide_budget_factor = 3.0;

    // Records every pair within max(R_i, R_j) and the positions and reaches they were found
    // at. The grid must have been built from the same particles.
    void build(const Particles& particles, const Box& box, const CellGrid& grid, double skin);

    // True when every pair now closer than 2 max(h_i, h_j) is in the list, for the current
    // positions and smoothing lengths; false before the first build and after invalidate().
    bool covers(const Particles& particles, const Box& box);

    // The pairs closer than 2 max(h_i, h_j) now, in list order: the pairs of every pair sum,
    // for the active particles (the others get none). Valid when covers() holds, with
    // distances() filled for the active particles' current positions.
    void select_interacting(const Particles& particles, const ActiveSet& active,
                            NeighbourList& interacting);

    // Marks the list unusable, after particles were reordered, added or removed.
    void invalidate() { built_ = false; }

    bool built() const { return built_; }
    const NeighbourList& pairs() const { return pairs_; }
    // |r_ij| for each pair, in list order, as the last smoothing-length solve found them.
    double* distances() { return pairs_.distances.data(); }
    // R_i: the list holds every particle that was within R_i of i at the build.
    double reach(std::size_t i) const { return reach_[i]; }
    long builds() const { return builds_; }

private:
    // Displacements since the build are measured against the mean of each group (the phase of
    // a drag scene, else one group): a clump moving through the medium moves its own
    // particles together, and only pairs across the groups see the full relative motion.
    struct Group {
        double mean[3] = {0.0, 0.0, 0.0};
        // max over the members of narrow reach of |displacement - mean|, and their current
        // smallest smoothing length
        double largest_deviation = 0.0;
        double smallest_h = 0.0;
        double largest_deviation_of_all = 0.0; // wide members included
        std::size_t members = 0, narrow_members = 0;
    };
    int group_of(const Particles& particles, std::size_t i) const;
    // Each group's mean displacement, then measure_deviations().
    void measure_groups(const Particles& particles, const Box& box);
    // Each particle's deviation from its group's mean, and each group's extremes.
    void measure_deviations(const Particles& particles);
    void choose_wide(const Particles& particles, double skin);

    NeighbourList pairs_;
    std::vector<double> x0_, y0_, z0_; // positions at the build
    std::vector<double> reach_;        // R_i
    std::vector<char> wide_;           // 1 where R_i is wide
    std::vector<double> group_speeds_; // work space of choose_wide()
    std::vector<std::pair<double, std::uint32_t>> scores_; // work space of choose_wide(),
    std::vector<std::array<double, 4>> mean_velocities_;   // kept so that it allocates nothing
    double largest_h_ = 0.0;                               // at the last covers()
    std::vector<std::size_t> range_start_;  // each thread's first particle in a selection
    std::vector<std::uint64_t> range_kept_; // and how many pairs it kept
    std::vector<double> deviation_;         // |displacement_i - mean of its group|, per covers()
    std::vector<std::array<double, 3>> displacement_; // since the build, per covers()
    std::vector<Group> groups_;
    std::vector<Group> thread_groups_;     // each thread's extremes, in measure_deviations()
    std::vector<double> thread_largest_h_; // likewise
    bool built_ = false;
    long builds_ = 0;
};

} // namespace remora
