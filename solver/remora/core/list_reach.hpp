#pragma once
#include <algorithm>

namespace remora {

// A particle's reach R_i: 2 h_i plus a skin of skin max(h_i, typical_h) on each side. A skin in
// units of the typical h rather than of the particle's own keeps a list as long for the
// compressed gas beside a clump, whose h is the smallest, as for the rest: those few particles
// had ended most of a drag run's lists (results/bench.md). skin 0: the interacting pairs.
struct ListReach {
    double skin = 0.0;
    double typical_h = 0.0;
    double of(double h) const { return 2.0 * h + 2.0 * skin * std::max(h, typical_h); }
};

} // namespace remora
