#pragma once
// A neighbour list kept over several steps (a Verlet list with a skin). At its build it holds
// every pair within max(R_i, R_j), R_i = 2 h_i + 2 skin max(h_i, mean h) (ListReach), so that
// the smoothing-length solve
// and the pair sums of later steps need no cell search while particles have moved, and
// smoothing lengths have grown, by less than the skin allows. covers() checks that, with the
// bound proved in verlet_list.cpp.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"

#include <cstddef>
#include <vector>

namespace remora {

class VerletList {
public:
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
        double largest_deviation = 0.0; // max over members of |displacement - mean|
        double smallest_h = 0.0;        // current smallest smoothing length among members
        std::size_t members = 0;
    };
    int group_of(const Particles& particles, std::size_t i) const;
    void measure_groups(const Particles& particles, const Box& box);

    NeighbourList pairs_;
    std::vector<double> x0_, y0_, z0_; // positions at the build
    std::vector<double> reach_;        // R_i
    std::vector<std::size_t> range_start_;  // each thread's first particle in a selection
    std::vector<std::uint64_t> range_kept_; // and how many pairs it kept
    std::vector<double> deviation_;         // |displacement_i - mean of its group|, per covers()
    std::vector<Group> groups_;
    bool built_ = false;
    long builds_ = 0;
};

} // namespace remora
