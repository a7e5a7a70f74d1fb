#include "remora/integrate/step_assignment.hpp"

#include "remora/core/health.hpp"
#include "remora/integrate/timestep.hpp"

#include <algorithm>
#include <sstream>

namespace remora {

namespace {

[[noreturn]] void report_too_short(const Particles& particles, std::size_t i, long step,
                                   const TimestepCriteria::Limit& limit, const char* reason,
                                   double bound) {
    std::ostringstream problem;
    problem << "fell to " << limit.dt << ", " << reason << " " << bound << " ("
            << TimestepCriteria::name(limit.criterion) << " limit)";
    throw NumericalError(particles.ids()[i], step, "time_step", problem.str());
}

} // namespace

// Serial: the loops are short beside a step's pair sums, and a serial order makes the wakes,
// and so the run, the same whatever the thread count.
const std::vector<StepAssignment::Shortened>&
StepAssignment::assign(TimeBins& bins, const ActiveSet& starting, const NeighbourList& neighbours,
                       const Particles& particles, const Scene& scene, long step) {
    const TimestepCriteria criteria(particles, scene.integrator, scene.viscosity);
    const std::size_t count = particles.size();
    // Every particle's bin as the limiter sees it: the new one of a starting particle, the
    // current one of the rest. One array, so that the pair loops read it without a branch.
    bin_now_.resize(count);
    for (std::size_t j = 0; j < count; ++j)
        bin_now_[j] = bins.bin(j);
    wake_.assign(count, 0);
    shortened_.clear();
    const int spread = bins.neighbour_bins();
    for (std::size_t n = 0; n < starting.size(); ++n) {
        const std::uint32_t i = starting[n];
        const TimestepCriteria::Limit limit = criteria.of(i);
        if (limit.dt < scene.integrator.dt_min)
            report_too_short(particles, i, step, limit, "below dt_min =", scene.integrator.dt_min);
        bin_now_[i] = bins.bin_for(limit.dt);
        if (bin_now_[i] > bins.max_bin())
            report_too_short(particles, i, step, limit, "below the block's shortest step,",
                             bins.ticks_to_time(1));
    }
    // The limiter among the starting particles, to its fixed point: a raised bin may raise a
    // neighbour's in turn. Each update only raises a bin, and not past max_bin, so any order
    // that updates again every starting neighbour of a raised particle ends at the same fixed
    // point: one pass over all, then over the neighbours of those raised (interacting pairs
    // are listed from both sides). The wakes ride along: a particle's last update is at its
    // final bin, and bins only rise, so the largest wake it asks for is the final bin's.
    const int* bin_now = bin_now_.data(); // not restrict: update() writes through bin_now_
    const std::uint32_t* __restrict index = neighbours.indices.data();
    auto update = [&](std::uint32_t i) {
        int bin = bin_now[i];
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k)
            bin = std::max(bin, bin_now[index[k]] - spread);
        bin = bins.aligned(std::min(bin, bins.max_bin()));
        const bool raised = bin != bin_now_[i];
        bin_now_[i] = bin;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const std::uint32_t j = index[k];
            if (!starting.contains(j)) wake_[j] = std::max(wake_[j], bin - spread);
        }
        if (raised) raised_.push_back(i);
    };
    raised_.clear();
    for (std::size_t n = 0; n < starting.size(); ++n)
        update(starting[n]);
    queued_.resize(count); // all 0 between calls: each entry is cleared as it is taken
    while (!raised_.empty()) {
        again_.clear();
        for (const std::uint32_t i : raised_)
            for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
                const std::uint32_t j = index[k];
                if (starting.contains(j) && !queued_[j]) {
                    queued_[j] = 1;
                    again_.push_back(j);
                }
            }
        raised_.clear();
        for (const std::uint32_t j : again_) {
            queued_[j] = 0;
            update(j);
        }
    }
    for (std::size_t n = 0; n < starting.size(); ++n)
        bins.start_step(starting[n], bin_now_[starting[n]]);
    for (std::size_t j = 0; j < count; ++j) {
        if (wake_[j] <= bins.bin(j)) continue;
        const double former_length = bins.step_length(j);
        if (bins.shorten(j, wake_[j]))
            shortened_.push_back({static_cast<std::uint32_t>(j), former_length});
    }
    return shortened_;
}

} // namespace remora
