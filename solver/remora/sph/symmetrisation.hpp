#pragma once
// The four force symmetrisations W̄_ij of the brief ("The SPH scheme"), as policy types that
// the pair loops take as template parameters: the choice costs nothing inside a loop.
// Each is symmetric in (i, j) bit for bit, which keeps F_ij = -F_ji.
#include "remora/core/kernel.hpp"
#include "remora/spec/scene.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace remora {

// W(r_ij, h_ij) for a mean h_ij of the two smoothing lengths.
template <class Mean> struct MeanSmoothingLength {
    static double smoothing_length(double h_i, double h_j) { return Mean::of(h_i, h_j); }
    static double kernel(double r, double h_i, double h_j) {
        return kernel::value(r, Mean::of(h_i, h_j));
    }
    static double kernel_derivative(double r, double h_i, double h_j) {
        return kernel::derivative_blended(r, Mean::of(h_i, h_j));
    }
};

struct ArithmeticMeanOf {
    static double of(double h_i, double h_j) { return 0.5 * (h_i + h_j); }
};
struct GeometricMeanOf {
    static double of(double h_i, double h_j) { return std::sqrt(h_i * h_j); }
};
struct HarmonicMeanOf {
    static double of(double h_i, double h_j) { return 2.0 * h_i * h_j / (h_i + h_j); }
};

using ArithmeticMean = MeanSmoothingLength<ArithmeticMeanOf>; // the study's default
using GeometricMean = MeanSmoothingLength<GeometricMeanOf>;
using HarmonicMean = MeanSmoothingLength<HarmonicMeanOf>;

// Kernel averaging, Eq. 7 of the brief: [W(r_ij, h_i) + W(r_ij, h_j)] / 2. The viscosity's
// h_ij is then the arithmetic mean.
struct KernelAverage {
    static double smoothing_length(double h_i, double h_j) {
        return ArithmeticMeanOf::of(h_i, h_j);
    }
    static double kernel(double r, double h_i, double h_j) {
        return 0.5 * (kernel::value(r, h_i) + kernel::value(r, h_j));
    }
    static double kernel_derivative(double r, double h_i, double h_j) {
        return 0.5 * (kernel::derivative_blended(r, h_i) + kernel::derivative_blended(r, h_j));
    }
};

// The split force form of GADGET-2 and SWIFT (sph.force_form = split), without grad-h terms:
// each pressure term takes its own particle's kernel, P_i/rho_i^2 grad W(h_i) +
// P_j/rho_j^2 grad W(h_j); the viscosity takes the mean of the two gradients, as kernel
// averaging does, and the arithmetic-mean h. Still antisymmetric in (i, j) bit for bit.
struct SplitKernel : KernelAverage {
    static constexpr bool split_pressure = true;
};

template <class Policy> inline constexpr bool splits_pressure = requires {
    Policy::split_pressure;
};

// Calls visit(Policy{}) with the policy type for the runtime choice: the one switch, outside
// every pair loop.
template <class Visit> decltype(auto) with_symmetrisation(Symmetrisation choice, Visit&& visit) {
    switch (choice) {
    case Symmetrisation::arithmetic:
        return visit(ArithmeticMean{});
    case Symmetrisation::geometric:
        return visit(GeometricMean{});
    case Symmetrisation::harmonic:
        return visit(HarmonicMean{});
    case Symmetrisation::kernel_average:
        return visit(KernelAverage{});
    }
    throw std::invalid_argument("unknown symmetrisation");
}

// The force loop's policy: the symmetrisation, or the split form.
template <class Visit> decltype(auto) with_force_kernel(const SphConfig& sph, Visit&& visit) {
    if (sph.force_form == ForceForm::split) return visit(SplitKernel{});
    return with_symmetrisation(sph.symmetrisation, std::forward<Visit>(visit));
}

} // namespace remora
