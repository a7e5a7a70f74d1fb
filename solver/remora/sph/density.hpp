#pragma once
// Density by summation, rho_i = sum_j m_j K_ij with self included (brief, "The SPH scheme").
// K_ij is the gather kernel W(r_ij, h_i) or the run's symmetrised W̄_ij, a scene switch
// (sph.density_form). Also counts the neighbours within 2h_i and, when the Balsara switch is
// on, the velocity divergence and curl it needs. Each fills the active particles only.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/kernel.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <optional>

namespace remora {

// The gather form as a kernel policy, alongside the symmetrisations.
struct GatherKernel {
    static double kernel(double r, double h_i, double) { return kernel::value(r, h_i); }
};

void compute_density(Particles& particles, const NeighbourList& neighbours, const SphConfig& sph,
                     const ActiveSet& active);

// Pearce et al. (1999) in internal energies: a particle with u above hot_energy leaves
// neighbours with u below cold_energy out of its density, and out of the count that sets its h
// (smoothing_length.hpp), so that its h is the hot phase's.
struct PhaseDecoupling {
    double hot_energy, cold_energy;
};

// The density with the decoupling applied when one is given.
void compute_density(Particles& particles, const NeighbourList& neighbours, const SphConfig& sph,
                     const ActiveSet& active, const std::optional<PhaseDecoupling>& decoupling);

// Pressure-energy SPH's q_i = sum_j m_j u_j K_ij, with the density's kernel K_ij.
void compute_energy_density(Particles& particles, const NeighbourList& neighbours,
                            const SphConfig& sph, const ActiveSet& active);

// The grad-h factors f_i = [1 + h_i/(3 sigma_i) d sigma_i/dh_i]^-1 of Springel & Hernquist
// (2002), sigma_i the quantity the h rule holds at N_SPH / ((4 pi/3) (2h)^3): the mass density
// under the mass rule, the number density under the count rule. 1 at the h floor.
void compute_grad_h_factors(Particles& particles, const NeighbourList& neighbours,
                            const SphConfig& sph, const ActiveSet& active);

// Fills velocity_divergence and velocity_curl (gather form). Needs density.
void compute_velocity_derivatives(Particles& particles, const Box& box,
                                  const NeighbourList& neighbours, const ActiveSet& active);

// balsara_factor (Balsara 1995), f_i = |div v| / (|div v| + |curl v| + 1e-4 c_i / h_i), from
// the velocity derivatives and the sound speed.
void compute_balsara_factor(Particles& particles, const ActiveSet& active);

// The time-dependent alpha of viscosity.alpha_evolution (scene.hpp) for the active particles
// at time: needs the velocity divergence and the sound speed.
void update_viscosity_alpha(Particles& particles, const ViscosityConfig& viscosity, double time,
                            const ActiveSet& active);

} // namespace remora
