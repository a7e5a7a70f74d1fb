// The M4 cubic spline: normalisation, compact support, continuity and its derivatives
// against finite differences.
#include "remora/core/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace remora {
namespace {

// Integral of W over all space by the midpoint rule in r: 4 pi \int_0^{2h} W r^2 dr.
double kernel_volume_integral(double h, int intervals) {
    const double dr = kernel::support * h / intervals;
    double sum = 0.0;
    for (int k = 0; k < intervals; ++k) {
        const double r = (k + 0.5) * dr;
        sum += kernel::value(r, h) * r * r * dr;
    }
    return 4.0 * std::numbers::pi * sum;
}

// The branch-free forms the vectorised loops use are the same functions: to round-off, on a
// grid that includes both joins and points beyond the support.
TEST(Kernel, BlendedFormsMatchThePiecewiseOnes) {
    for (int k = 0; k <= 2500; ++k) {
        const double q = 0.001 * k;
        EXPECT_NEAR(kernel::shape_blended(q), kernel::shape(q), 1e-15) << "q = " << q;
        EXPECT_NEAR(kernel::shape_derivative_blended(q), kernel::shape_derivative(q), 1e-15)
            << "q = " << q;
    }
}

// The force loop takes the blended derivative so that it vectorises; the results stay those of
// the piecewise form only if it gives the same bits, at the pieces' seams too.
TEST(Kernel, BlendedDerivativeGivesThePiecewiseBits) {
    for (const double h : {0.0375, 0.3, 1.0})
        for (int k = 0; k <= 2500; ++k) {
            const double r = 0.001 * k * h;
            EXPECT_EQ(kernel::derivative_blended(r, h), kernel::derivative(r, h))
                << "r = " << r << ", h = " << h;
        }
    for (const double q : {1.0, 2.0, std::nextafter(1.0, 0.0), std::nextafter(2.0, 0.0)})
        EXPECT_EQ(kernel::derivative_blended(q, 1.0), kernel::derivative(q, 1.0)) << "q = " << q;
}

TEST(Kernel, IntegratesToOne) {
    // Midpoint error is O(dr^2) ~ 1e-8 at 20000 intervals.
    for (const double h : {0.01, 0.3, 1.0, 7.5})
        EXPECT_NEAR(kernel_volume_integral(h, 20000), 1.0, 1e-7);
}

TEST(Kernel, VanishesAtAndBeyondTwoH) {
    const double h = 0.7;
    EXPECT_EQ(kernel::value(2.0 * h, h), 0.0);
    EXPECT_EQ(kernel::value(2.5 * h, h), 0.0);
    EXPECT_EQ(kernel::derivative(2.0 * h, h), 0.0);
    EXPECT_GT(kernel::value(1.999 * h, h), 0.0);
}

TEST(Kernel, CentralValueAndContinuityAtQEqualsOne) {
    EXPECT_DOUBLE_EQ(kernel::value(0.0, 1.0), 1.0 / std::numbers::pi);
    EXPECT_NEAR(kernel::shape(1.0 - 1e-12), kernel::shape(1.0 + 1e-12), 1e-11);
    EXPECT_NEAR(kernel::shape_derivative(1.0 - 1e-12), kernel::shape_derivative(1.0 + 1e-12),
                1e-11);
}

TEST(Kernel, DerivativeMatchesFiniteDifferences) {
    // Central differences with step 1e-6 are accurate to ~1e-9 relative for a cubic.
    const double h = 0.45, step = 1e-6;
    for (double q = 0.05; q < 2.0; q += 0.1) {
        const double r = q * h;
        const double by_r = (kernel::value(r + step, h) - kernel::value(r - step, h)) / (2 * step);
        EXPECT_NEAR(kernel::derivative(r, h), by_r, 1e-6 * std::abs(by_r) + 1e-9) << "q = " << q;
    }
}

} // namespace
} // namespace remora
