#pragma once
// Density by summation, rho_i = sum_j m_j K_ij with self included (brief, "The SPH scheme").
// K_ij is the gather kernel W(r_ij, h_i) or the run's symmetrised W̄_ij, a scene switch
// (sph.density_form). Also counts the neighbours within 2h_i and, when the Balsara switch is
// on, the velocity divergence and curl it needs. Each fills the active particles only.
#include "remora/active_set.hpp"
#include "remora/box.hpp"
#include "remora/kernel.hpp"
#include "remora/neighbours.hpp"
#include "remora/particles.hpp"
#include "remora/spec/scene.hpp"

namespace remora {

// The gather form as a kernel policy, alongside the symmetrisations.
struct GatherKernel {
    static double kernel(double r, double h_i, double) { return kernel::value(r, h_i); }
};

void compute_density(Particles& particles, const NeighbourList& neighbours, const SphConfig& sph,
                     const ActiveSet& active);

// Fills velocity_divergence, velocity_curl and balsara_factor (Balsara 1995):
//   f_i = |div v| / (|div v| + |curl v| + 1e-4 c_i / h_i).
// Needs density and sound_speed.
void compute_balsara_factor(Particles& particles, const Box& box, const NeighbourList& neighbours,
                            const ActiveSet& active);

} // namespace remora
