#pragma once
// Individual time steps: the bin of each particle that starts a step (time_bins.hpp). Its own
// limit (timestep.hpp) gives the longest bin it may take; the Saitoh-Makino limiter raises that
// to within neighbour_bins of its neighbours' bins, and wakes each neighbour whose step is
// more than 2^neighbour_bins times longer than the new one, cutting that step short.
#include "remora/core/active_set.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/integrate/time_bins.hpp"
#include "remora/spec/scene.hpp"

#include <cstdint>
#include <vector>

namespace remora {

class StepAssignment {
public:
    struct Shortened {
        std::uint32_t particle;
        double former_length; // the step's length before the cut
    };

    // Starts the steps of the particles in starting, which must have their interacting pairs
    // in neighbours, and returns the neighbours whose steps were cut. Throws NumericalError
    // for a particle whose limit lies below dt_min or needs a bin beyond max_bin.
    const std::vector<Shortened>& assign(TimeBins& bins, const ActiveSet& starting,
                                         const NeighbourList& neighbours,
                                         const Particles& particles, const Scene& scene, long step);

private:
    std::vector<int> bin_now_; // per particle: the new bin if starting, else the current one
    std::vector<int> wake_;    // the lowest bin the limiter allows each neighbour, 0 otherwise
    std::vector<std::uint32_t> raised_, again_; // the limiter's work lists
    std::vector<char> queued_;                  // 1 while a particle is in again_
    std::vector<Shortened> shortened_;
};

} // namespace remora
