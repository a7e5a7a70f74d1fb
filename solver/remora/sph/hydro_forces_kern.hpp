#pragma once
// The hydro pair interaction, Eq. 6 of the brief, with Monaghan viscosity:
//   dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W̄_ij
//   du_i/dt =  sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W̄_ij
// or, in the split form (SplitKernel), P_i/rho_i^2 grad_i W(h_i) + P_j/rho_j^2 grad_i W(h_j)
// with Pi_ij on the mean gradient, and P_i/rho_i^2 grad_i W(h_i) in du_i/dt;
//   Pi_ij = (-alpha c̄_ij mu_ij + beta mu_ij^2) / rhō_ij   when v_ij . r_ij < 0, else 0
//   mu_ij = h_ij v_ij . r_ij / (r_ij^2 + eta^2),  eta^2 = eta2 h_ij^2.
// The scheme switches change the pieces, not the shape:
//   - each pressure term P_i/rho_i^2 carries the grad-h factor f_i (Springel & Hernquist 2002),
//     or becomes (gamma - 1) u_i u_j / q_i in pressure-energy SPH (Saitoh & Makino 2013);
//   - Pi_ij may be the signal-velocity form -(alpha/2) v_sig w_ij / rhō_ij (Monaghan 1997);
//   - du_i/dt may gain Price's (2008) conduction, alpha_u v_u (u_i - u_j) / rhō_ij dW̄/dr.
// Switches = false compiles the switches out, for the study's scheme (the default): the same
// bits, without their branches in the pair loop.
// The one-sided form (what i receives from j) sits beside the symmetric form (both at once),
// as in SWIFT; tests check that they agree and that F_ij = -F_ji.
#include "remora/core/kernel.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <cmath>

namespace remora {

// What the pair function needs of one particle.
struct HydroSide {
    double mass, smoothing_length, density, pressure, sound_speed;
    double viscosity_factor;      // Balsara factor times alpha_i / alpha, or 1
    double internal_energy = 0.0; // for conduction and pressure-energy SPH
    double grad_h_factor = 1.0;   // f_i, 1 without grad-h terms
    double energy_density = 0.0;  // q_i, pressure-energy SPH only
};

// x_i - x_j and v_i - v_j, minimum-image, and r = |x_i - x_j| (the neighbour list has it).
struct PairGeometry {
    double dx, dy, dz;
    double dvx, dvy, dvz;
    double r;
};

struct ViscosityParameters {
    double alpha, beta, eta2;
    bool signal_velocity = false;
};

struct PairParameters {
    ViscosityParameters viscosity;
    bool pressure_energy = false;
    double gamma = 5.0 / 3.0;
    double conduction_alpha = 0.0; // 0: no conduction
};

// Compared whole, field by field, so that a field added later is compared too (the symmetry
// tests); a NaN equals nothing, so a NaN result never passes for another.
struct PairResult {
    double ax, ay, az; // acceleration of the receiving particle
    double du;         // its internal energy rate
    double abs_mu;     // |mu_ij|, for the Courant condition
    bool operator==(const PairResult&) const = default;
};

struct SymmetricPairResult {
    PairResult on_i;
    PairResult on_j;
    bool operator==(const SymmetricPairResult&) const = default;
};

// The pieces both forms share.
struct PairTerms {
    double gradient_over_r; // dW̄/dr / r, so grad_i W̄ = gradient_over_r * r_ij
    // The split form's dW(r, h_i)/dr / r and dW(r, h_j)/dr / r; gradient_over_r their mean.
    double own_gradient_over_r, other_gradient_over_r;
    double v_dot_r;
    double viscosity;  // Pi_ij
    double mu;         // mu_ij, or w_ij in the signal-velocity form
    double conduction; // i's conductive heating per unit mass of j; j's is its negation
};

// Pi_ij for an approaching pair (v_ij . r_ij < 0); terms.mu is set for the Courant condition.
template <class Symmetrisation, bool Switches>
inline double viscous_pressure(const PairGeometry& pair, const HydroSide& i, const HydroSide& j,
                               const ViscosityParameters& viscosity, PairTerms& terms) {
    const double mean_density = 0.5 * (i.density + j.density);
    const double switch_factor = 0.5 * (i.viscosity_factor + j.viscosity_factor);
    if (Switches && viscosity.signal_velocity) {
        const double w = terms.v_dot_r / pair.r; // r > 0 when the pair approaches
        terms.mu = w;
        const double signal_velocity = i.sound_speed + j.sound_speed - 3.0 * w;
        return switch_factor * (-0.5 * viscosity.alpha * signal_velocity * w) / mean_density;
    }
    const double h_ij = Symmetrisation::smoothing_length(i.smoothing_length, j.smoothing_length);
    terms.mu = h_ij * terms.v_dot_r / (pair.r * pair.r + viscosity.eta2 * h_ij * h_ij);
    const double mean_sound_speed = 0.5 * (i.sound_speed + j.sound_speed);
    return switch_factor *
           (-viscosity.alpha * mean_sound_speed * terms.mu + viscosity.beta * terms.mu * terms.mu) /
           mean_density;
}

template <class Symmetrisation, bool Switches>
inline PairTerms pair_terms(const PairGeometry& pair, const HydroSide& i, const HydroSide& j,
                            const PairParameters& parameters) {
    const double r = pair.r;
    PairTerms terms{};
    terms.gradient_over_r =
        r > 0.0 ? Symmetrisation::kernel_derivative(r, i.smoothing_length, j.smoothing_length) / r
                : 0.0;
    if constexpr (splits_pressure<Symmetrisation>) {
        terms.own_gradient_over_r =
            r > 0.0 ? kernel::derivative_blended(r, i.smoothing_length) / r : 0.0;
        terms.other_gradient_over_r =
            r > 0.0 ? kernel::derivative_blended(r, j.smoothing_length) / r : 0.0;
    }
    terms.v_dot_r = pair.dvx * pair.dx + pair.dvy * pair.dy + pair.dvz * pair.dz;
    // Computed for every pair and kept for approaching ones, a select rather than a branch, so
    // that the force loop vectorises (-fno-trapping-math: a receding pair's unused value may be
    // anything).
    PairTerms approaching = terms;
    const double viscosity =
        viscous_pressure<Symmetrisation, Switches>(pair, i, j, parameters.viscosity, approaching);
    terms.viscosity = terms.v_dot_r < 0.0 ? viscosity : 0.0;
    terms.mu = terms.v_dot_r < 0.0 ? approaching.mu : 0.0;
    if (Switches && parameters.conduction_alpha > 0.0) {
        // Price (2008): |P_i - P_j| and u_i - u_j change sign exactly with the pair's order.
        const double mean_density = 0.5 * (i.density + j.density);
        const double signal_velocity = std::sqrt(std::abs(i.pressure - j.pressure) / mean_density);
        terms.conduction = parameters.conduction_alpha * signal_velocity *
                           (i.internal_energy - j.internal_energy) / mean_density *
                           (terms.gradient_over_r * r);
    }
    return terms;
}

// P_i/rho_i^2 with its grad-h factor, or (gamma - 1) u_i u_j / q_i in pressure-energy SPH: the
// same function gives j's term with the arguments exchanged, so the pair stays antisymmetric.
template <bool Switches>
inline double pressure_term(const HydroSide& own, const HydroSide& other,
                            const PairParameters& parameters) {
    if constexpr (!Switches) return own.pressure / (own.density * own.density);
    if (parameters.pressure_energy)
        return (parameters.gamma - 1.0) * own.internal_energy * other.internal_energy /
               own.energy_density;
    return own.grad_h_factor * own.pressure / (own.density * own.density);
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
// conduction is the particle's own conductive term (terms.conduction for i, its negation for j).
template <class Symmetrisation>
inline double heating(const PairTerms& terms, double own_pressure, double own_gradient_over_r,
                      double conduction) {
    if constexpr (splits_pressure<Symmetrisation>)
        return (own_pressure * own_gradient_over_r +
                0.5 * terms.viscosity * terms.gradient_over_r) *
                   terms.v_dot_r +
               conduction;
    else
        return (own_pressure + 0.5 * terms.viscosity) * (terms.gradient_over_r * terms.v_dot_r) +
               conduction;
}

// What i receives from j.
template <class Symmetrisation, bool Switches = true>
inline PairResult interact_one_sided(const PairGeometry& pair, const HydroSide& i,
                                     const HydroSide& j, const PairParameters& parameters) {
    const PairTerms terms = pair_terms<Symmetrisation, Switches>(pair, i, j, parameters);
    const double pressure_i = pressure_term<Switches>(i, j, parameters);
    const double pressure_j = pressure_term<Switches>(j, i, parameters);
    // Same association of products as interact_symmetric, so both agree bit for bit.
    const double momentum = -j.mass * force_factor<Symmetrisation>(terms, pressure_i, pressure_j);
    return {momentum * pair.dx, momentum * pair.dy, momentum * pair.dz,
            j.mass * heating<Symmetrisation>(terms, pressure_i, terms.own_gradient_over_r,
                                             terms.conduction),
            std::abs(terms.mu)};
}

// Both sides at once; the reverse geometry is the exact negation, so on_j equals
// interact_one_sided(reversed, j, i).
template <class Symmetrisation, bool Switches = true>
inline SymmetricPairResult interact_symmetric(const PairGeometry& pair, const HydroSide& i,
                                              const HydroSide& j,
                                              const PairParameters& parameters) {
    const PairTerms terms = pair_terms<Symmetrisation, Switches>(pair, i, j, parameters);
    const double pressure_i = pressure_term<Switches>(i, j, parameters);
    const double pressure_j = pressure_term<Switches>(j, i, parameters);
    const double common = force_factor<Symmetrisation>(terms, pressure_i, pressure_j);
    const double abs_mu = std::abs(terms.mu);
    // -v_ij . r_ij = v_ji . r_ji: j's heating takes the same product.
    return {{-j.mass * common * pair.dx, -j.mass * common * pair.dy, -j.mass * common * pair.dz,
             j.mass * heating<Symmetrisation>(terms, pressure_i, terms.own_gradient_over_r,
                                              terms.conduction),
             abs_mu},
            {i.mass * common * pair.dx, i.mass * common * pair.dy, i.mass * common * pair.dz,
             i.mass * heating<Symmetrisation>(terms, pressure_j, terms.other_gradient_over_r,
                                              -terms.conduction),
             abs_mu}};
}

} // namespace remora
