#pragma once
// The M4 cubic spline with compact support 2h (brief, "The SPH scheme"):
//   W(r, h) = 1/(pi h^3) * { 1 - 1.5 q^2 + 0.75 q^3  (q < 1); 0.25 (2 - q)^3  (1 <= q < 2); 0 },
//   q = r/h.
#include <numbers>

namespace remora::kernel {

inline constexpr double support = 2.0; // in units of h

inline constexpr double normalisation = 1.0 / std::numbers::pi;

// Dimensionless shape w(q), with W = normalisation * w(q) / h^3.
constexpr double shape(double q) {
    if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    if (q < 2.0) {
        const double t = 2.0 - q;
        return 0.25 * t * t * t;
    }
    return 0.0;
}

// dw/dq.
constexpr double shape_derivative(double q) {
    if (q < 1.0) return -3.0 * q + 2.25 * q * q;
    if (q < 2.0) {
        const double t = 2.0 - q;
        return -0.75 * t * t;
    }
    return 0.0;
}

// w(q) and dw/dq again, as blends of the two pieces with no branch, for the loops that must
// vectorise (the smoothing-length Newton steps). test_kernel checks they match the above.
inline double shape_blended(double q) {
    const double inner = q < 1.0;
    const double t = q < 2.0 ? 2.0 - q : 0.0;
    return inner * (1.0 - 1.5 * q * q + 0.75 * q * q * q) + (1.0 - inner) * 0.25 * t * t * t;
}

inline double shape_derivative_blended(double q) {
    const double inner = q < 1.0;
    const double t = q < 2.0 ? 2.0 - q : 0.0;
    return inner * (-3.0 * q + 2.25 * q * q) - (1.0 - inner) * 0.75 * t * t;
}

constexpr double value(double r, double h) {
    const double inverse_h = 1.0 / h;
    return normalisation * inverse_h * inverse_h * inverse_h * shape(r * inverse_h);
}

// dW/dr; the gradient with respect to x_i is derivative(r, h) * (x_i - x_j) / r.
constexpr double derivative(double r, double h) {
    const double inverse_h = 1.0 / h;
    const double inverse_h4 = inverse_h * inverse_h * inverse_h * inverse_h;
    return normalisation * inverse_h4 * shape_derivative(r * inverse_h);
}

// derivative() with the blended dw/dq, the same bits without a branch: the form the force
// loop uses, so that it vectorises.
inline double derivative_blended(double r, double h) {
    const double inverse_h = 1.0 / h;
    const double inverse_h4 = inverse_h * inverse_h * inverse_h * inverse_h;
    return normalisation * inverse_h4 * shape_derivative_blended(r * inverse_h);
}

} // namespace remora::kernel
