#pragma once
// The hydro pair interaction, Eq. 6 of the brief, with Monaghan viscosity:
//   dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W̄_ij
//   du_i/dt =  sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W̄_ij
// or, in the split form (SplitKernel), P_i/rho_i^2 grad_i W(h_i) + P_j/rho_j^2 grad_i W(h_j)
// with Pi_ij on the mean gradient, and P_i/rho_i^2 grad_i W(h_i) in du_i/dt;
//   Pi_ij = (-alpha c̄_ij mu_ij + beta mu_ij^2) / rhō_ij   when v_ij . r_ij < 0, else 0
//   mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2),  eta^2 = eta2 h_ij^2.
// The one-sided form (what i receives from j) sits beside the symmetric form (both at once),
// as in SWIFT; tests check that they agree and that F_ij = -F_ji.
#include "remora/kernel.hpp"
#include "remora/symmetrisation.hpp"

#include <cmath>

namespace remora {

// What the pair function needs of one particle.
struct HydroSide {
    double mass, smoothing_length, density, pressure, sound_speed;
    double viscosity_factor; // Balsara factor, or 1
};

// x_i - x_j and v_i - v_j, minimum-image, and r = |x_i - x_j| (the neighbour list has it).
struct PairGeometry {
    double dx, dy, dz;
    double dvx, dvy, dvz;
    double r;
};

struct ViscosityParameters {
    double alpha, beta, eta2;
};

struct PairResult {
    double ax, ay, az; // acceleration of the receiving particle
    double du;         // its internal energy rate
    double abs_mu;     // |mu_ij|, for the Courant condition
};

struct SymmetricPairResult {
    PairResult on_i;
    PairResult on_j;
};

// The pieces both forms share.
struct PairTerms {
    double gradient_over_r; // dW̄/dr / r, so grad_i W̄ = gradient_over_r * r_ij
    // The split form's dW(r, h_i)/dr / r and dW(r, h_j)/dr / r; gradient_over_r their mean.
    double own_gradient_over_r, other_gradient_over_r;
    double v_dot_r;
    double viscosity; // Pi_ij
    double mu;
};

template <class Symmetrisation>
inline PairTerms pair_terms(const PairGeometry& pair, const HydroSide& i, const HydroSide& j,
                            const ViscosityParameters& viscosity) {
    const double r = pair.r;
    const double r_squared = r * r;
    PairTerms terms{};
    terms.gradient_over_r =
        r > 0.0 ? Symmetrisation::kernel_derivative(r, i.smoothing_length, j.smoothing_length) / r
                : 0.0;
    if constexpr (splits_pressure<Symmetrisation>) {
        terms.own_gradient_over_r = r > 0.0 ? kernel::derivative(r, i.smoothing_length) / r : 0.0;
        terms.other_gradient_over_r = r > 0.0 ? kernel::derivative(r, j.smoothing_length) / r : 0.0;
    }
    terms.v_dot_r = pair.dvx * pair.dx + pair.dvy * pair.dy + pair.dvz * pair.dz;
    if (terms.v_dot_r < 0.0) {
        const double h_ij =
            Symmetrisation::smoothing_length(i.smoothing_length, j.smoothing_length);
        terms.mu = h_ij * terms.v_dot_r / (r_squared + viscosity.eta2 * h_ij * h_ij);
        const double mean_sound_speed = 0.5 * (i.sound_speed + j.sound_speed);
        const double mean_density = 0.5 * (i.density + j.density);
        const double switch_factor = 0.5 * (i.viscosity_factor + j.viscosity_factor);
        terms.viscosity = switch_factor *
                          (-viscosity.alpha * mean_sound_speed * terms.mu +
                           viscosity.beta * terms.mu * terms.mu) /
                          mean_density;
    }
    return terms;
}

// The factor of m_j r_ij in i's acceleration (before the sign), the same for j with i and j
// exchanged: its sums are commutative, so F_ij = -F_ji bit for bit.
template <class Symmetrisation>
inline double force_factor(const PairTerms& terms, double pressure_i, double pressure_j) {
    if constexpr (splits_pressure<Symmetrisation>)
        return (pressure_i * terms.own_gradient_over_r + pressure_j * terms.other_gradient_over_r) +
               terms.viscosity * terms.gradient_over_r;
    else
        return (pressure_i + pressure_j + terms.viscosity) * terms.gradient_over_r;
}

// du/dt of the particle whose pressure term is own_pressure, per unit mass of the other.
template <class Symmetrisation>
inline double heating(const PairTerms& terms, double own_pressure, double own_gradient_over_r) {
    if constexpr (splits_pressure<Symmetrisation>)
        return (own_pressure * own_gradient_over_r +
                0.5 * terms.viscosity * terms.gradient_over_r) *
               terms.v_dot_r;
    else
        return (own_pressure + 0.5 * terms.viscosity) * (terms.gradient_over_r * terms.v_dot_r);
}

// What i receives from j.
template <class Symmetrisation>
inline PairResult interact_one_sided(const PairGeometry& pair, const HydroSide& i,
                                     const HydroSide& j, const ViscosityParameters& viscosity) {
    const PairTerms terms = pair_terms<Symmetrisation>(pair, i, j, viscosity);
    const double pressure_i = i.pressure / (i.density * i.density);
    const double pressure_j = j.pressure / (j.density * j.density);
    // Same association of products as interact_symmetric, so both agree bit for bit.
    const double momentum = -j.mass * force_factor<Symmetrisation>(terms, pressure_i, pressure_j);
    return {momentum * pair.dx, momentum * pair.dy, momentum * pair.dz,
            j.mass * heating<Symmetrisation>(terms, pressure_i, terms.own_gradient_over_r),
            std::abs(terms.mu)};
}

// Both sides at once; the reverse geometry is the exact negation, so on_j equals
// interact_one_sided(reversed, j, i).
template <class Symmetrisation>
inline SymmetricPairResult interact_symmetric(const PairGeometry& pair, const HydroSide& i,
                                              const HydroSide& j,
                                              const ViscosityParameters& viscosity) {
    const PairTerms terms = pair_terms<Symmetrisation>(pair, i, j, viscosity);
    const double pressure_i = i.pressure / (i.density * i.density);
    const double pressure_j = j.pressure / (j.density * j.density);
    const double common = force_factor<Symmetrisation>(terms, pressure_i, pressure_j);
    const double abs_mu = std::abs(terms.mu);
    // -v_ij . r_ij = v_ji . r_ji: j's heating takes the same product.
    return {
        {-j.mass * common * pair.dx, -j.mass * common * pair.dy, -j.mass * common * pair.dz,
         j.mass * heating<Symmetrisation>(terms, pressure_i, terms.own_gradient_over_r), abs_mu},
        {i.mass * common * pair.dx, i.mass * common * pair.dy, i.mass * common * pair.dz,
         i.mass * heating<Symmetrisation>(terms, pressure_j, terms.other_gradient_over_r), abs_mu}};
}

} // namespace remora
