#pragma once
// Direct O(M^2) gravity among a subset of the particles (for example an isolated clump of
// about a hundred), with minimum-image separations when the box is periodic: the subset must
// span less than half the box for each pair to meet its nearest image only.
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/gravity/softening.hpp"

#include <cstdint>
#include <vector>

namespace remora::gravity {

enum class PairLaw {
    spline,        // GADGET-2 spline softening, Newtonian beyond 2.8 softening
    repulsive_core // the brief's Eq. 14, repulsive below about 1.7 softening
};

struct DirectGravityConfig {
    double gravitational_constant = 1.0; // G in code units
    double softening = 0.0;              // Plummer-equivalent eps, > 0
    PairLaw law = PairLaw::spline;
    RepulsiveCoreParameters repulsive_core{}; // a and n of Eq. 14; unused by the spline
};

// Adds, for every target i, -G sum_j m_j g(r_ij) r_ij over the other members j into the
// acceleration fields, which the caller has enabled. The targets are members (all of them, or
// those whose step ends now). Throws std::invalid_argument for a non-positive softening or an
// index out of range.
void add_direct_gravity(Particles& particles, const Box& box,
                        const std::vector<std::uint32_t>& members,
                        const std::vector<std::uint32_t>& targets,
                        const DirectGravityConfig& config);

// Every member a target.
inline void add_direct_gravity(Particles& particles, const Box& box,
                               const std::vector<std::uint32_t>& members,
                               const DirectGravityConfig& config) {
    add_direct_gravity(particles, box, members, members, config);
}

} // namespace remora::gravity
