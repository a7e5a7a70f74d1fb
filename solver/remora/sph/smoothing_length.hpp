#pragma once
// Smoothing lengths under sph.smoothing_length_rule, each floored at h_min:
// - neighbour_count, the study's rule (brief, "The SPH scheme"): exactly N_SPH other particles
//   within 2h_i, h_i being half the distance to the N_SPH-th nearest, found by selection;
// - weighted_count: the root of the kernel-weighted count, its smooth form, self included,
//   N_i(h) = (4 pi / 3) (2h)^3 sum_j W(r_ij, h) = N_SPH;
// - mass: the root of its mass-weighted form (4 pi / 3) (2h)^3 sum_j (m_j / m_i) W(r_ij, h) =
//   N_SPH, i.e. (4 pi/3)(2h)^3 rho_i = N_SPH m_i.
// Roots are found by Newton steps safeguarded by bisection. Under phase decoupling a hot
// particle's count leaves out its cold neighbours, as its density does (density.hpp). On a
// Verlet list the result is exact under either kind of rule once covers() holds for the new h:
// every particle within 2h_i is then in i's list (verlet_list.cpp), and both rules depend only
// on the particles within 2h_i.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/core/verlet_list.hpp"
#include "remora/spec/scene.hpp"
#include "remora/sph/density.hpp"

#include <optional>

namespace remora {

struct SmoothingLengthStats {
    int max_iterations = 0; // the most any particle needed
};

// Solves h_i in place for the active particles, starting from the current values (or from the
// mean density where a value is zero), then rebuilds grid for the new h. Throws NumericalError
// naming the particle when an iteration does not converge or needs a support wider than the box
// allows.
SmoothingLengthStats
solve_smoothing_lengths(Particles& particles, const Box& box, const SphConfig& config,
                        CellGrid& grid, long step, const ActiveSet& active,
                        const std::optional<PhaseDecoupling>& decoupling = std::nullopt);

// The same solve over the pairs of a Verlet list, with no cell search: each root is sought
// within the reach the list was built with. Records the distance of each active particle's
// pairs in the list, unless distances_current says the list's are those of the present
// positions (a list built since the particles last moved). Returns
// false, with h left at usable starting values, when a root lies beyond that reach or an iteration
// does not converge; the caller then rebuilds with solve_smoothing_lengths, which reports a real
// failure.
bool solve_smoothing_lengths_in_list(
    Particles& particles, const Box& box, const SphConfig& config, VerletList& list,
    const ActiveSet& active, const std::optional<PhaseDecoupling>& decoupling = std::nullopt,
    bool distances_current = false);

} // namespace remora
