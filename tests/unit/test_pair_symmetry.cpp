// The pair interaction (SWIFT testSymmetry style): for each symmetrisation and each scheme
// option, the symmetric form agrees bit for bit with two one-sided calls, F_ij = -F_ji, and
// the pair's energy exchange balances its work: m_i du_i + m_j du_j = -(m_i a_i . v_i +
// m_j a_j . v_j) (conduction moves energy between the two and cancels in the sum).
#include "remora/sph/hydro_forces_kern.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <random>

namespace remora {

// gtest's view of a pair result that differs: every field, at full precision (found by ADL, so
// in the type's namespace).
void PrintTo(const PairResult& result, std::ostream* out) {
    out->precision(17);
    *out << "{a = (" << result.ax << ", " << result.ay << ", " << result.az
         << "), du = " << result.du << ", |mu| = " << result.abs_mu << "}";
}

void PrintTo(const SymmetricPairResult& result, std::ostream* out) {
    *out << "{on_i ";
    PrintTo(result.on_i, out);
    *out << ", on_j ";
    PrintTo(result.on_j, out);
    *out << "}";
}

namespace {

template <class Policy> class PairSymmetry : public ::testing::Test {};
using Policies =
    ::testing::Types<ArithmeticMean, GeometricMean, HarmonicMean, KernelAverage, SplitKernel>;
TYPED_TEST_SUITE(PairSymmetry, Policies);

struct RandomPair {
    PairGeometry forward, reverse;
    HydroSide i, j;
    double vi[3], vj[3];
};

RandomPair random_pair(std::mt19937_64& random) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    RandomPair pair{};
    const double h_i = 0.5 + unit(random), h_j = 0.5 + unit(random);
    double dx[3];
    for (int a = 0; a < 3; ++a) {
        dx[a] = (2.0 * unit(random) - 1.0) * 0.6 * (h_i + h_j);
        pair.vi[a] = 2.0 * unit(random) - 1.0;
        pair.vj[a] = 2.0 * unit(random) - 1.0;
    }
    const double r = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
    pair.forward = {dx[0],
                    dx[1],
                    dx[2],
                    pair.vi[0] - pair.vj[0],
                    pair.vi[1] - pair.vj[1],
                    pair.vi[2] - pair.vj[2],
                    r};
    pair.reverse = {-dx[0],
                    -dx[1],
                    -dx[2],
                    pair.vj[0] - pair.vi[0],
                    pair.vj[1] - pair.vi[1],
                    pair.vj[2] - pair.vi[2],
                    r};
    // Every field random, so that each scheme option below meets a general pair.
    for (HydroSide* side : {&pair.i, &pair.j})
        *side = {.mass = 0.5 + unit(random),
                 .smoothing_length = side == &pair.i ? h_i : h_j,
                 .density = 0.5 + unit(random),
                 .pressure = 0.5 + unit(random),
                 .sound_speed = 0.5 + unit(random),
                 .viscosity_factor = 0.5 + unit(random),
                 .internal_energy = 0.5 + unit(random),
                 .grad_h_factor = 0.5 + unit(random),
                 .energy_density = 0.5 + unit(random)};
    return pair;
}

// The scheme options of the pair function (hydro_forces_kern.hpp), each on its own and all
// together: the study's, grad-h factors (random f in the pairs), signal-velocity viscosity,
// conduction and pressure-energy SPH.
struct PairOption {
    const char* name;
    PairParameters parameters;
    bool grad_h;
};
// The study's parameters with the given changes.
PairParameters study_with(bool signal_velocity, bool pressure_energy, double gamma,
                          double conduction_alpha) {
    return {
        .viscosity = {.alpha = 1.0, .beta = 2.0, .eta2 = 0.01, .signal_velocity = signal_velocity},
        .pressure_energy = pressure_energy,
        .gamma = gamma,
        .conduction_alpha = conduction_alpha};
}
const PairParameters study_parameters = study_with(false, false, 5.0 / 3.0, 0.0);
const PairOption pair_options[] = {
    {"study", study_parameters, false},
    {"grad_h", study_parameters, true},
    {"signal_velocity", study_with(true, false, 5.0 / 3.0, 0.0), false},
    {"conduction", study_with(false, false, 5.0 / 3.0, 1.0), false},
    {"pressure_energy", study_with(false, true, 5.0 / 3.0, 0.0), false},
    {"all", study_with(true, true, 1.4, 0.7), true},
};

TYPED_TEST(PairSymmetry, SymmetricFormMatchesOneSidedTwins) {
    for (const PairOption& option : pair_options) {
        SCOPED_TRACE(option.name);
        std::mt19937_64 random(3);
        const PairParameters& parameters = option.parameters;
        int interacting = 0;
        for (int trial = 0; trial < 2000; ++trial) {
            RandomPair p = random_pair(random);
            if (!option.grad_h) p.i.grad_h_factor = p.j.grad_h_factor = 1.0;
            const PairResult on_i = interact_one_sided<TypeParam>(p.forward, p.i, p.j, parameters);
            const PairResult on_j = interact_one_sided<TypeParam>(p.reverse, p.j, p.i, parameters);
            const SymmetricPairResult both =
                interact_symmetric<TypeParam>(p.forward, p.i, p.j, parameters);
            EXPECT_EQ(both, (SymmetricPairResult{on_i, on_j}));
            EXPECT_EQ(on_i.abs_mu, on_j.abs_mu);
            // Newton's third law: m_i a_i = -m_j a_j, to round-off of the two products.
            EXPECT_NEAR(p.i.mass * on_i.ax, -p.j.mass * on_j.ax,
                        1e-14 * std::abs(p.i.mass * on_i.ax));
            EXPECT_NEAR(p.i.mass * on_i.ay, -p.j.mass * on_j.ay,
                        1e-14 * std::abs(p.i.mass * on_i.ay));
            EXPECT_NEAR(p.i.mass * on_i.az, -p.j.mass * on_j.az,
                        1e-14 * std::abs(p.i.mass * on_i.az));
            // Energy: heating equals the work the pair force does against the relative motion.
            const double heating = p.i.mass * on_i.du + p.j.mass * on_j.du;
            const double work =
                p.i.mass * (on_i.ax * p.vi[0] + on_i.ay * p.vi[1] + on_i.az * p.vi[2]) +
                p.j.mass * (on_j.ax * p.vj[0] + on_j.ay * p.vj[1] + on_j.az * p.vj[2]);
            EXPECT_NEAR(heating, -work, 1e-12 * (std::abs(heating) + std::abs(work)) + 1e-300);
            interacting += on_i.ax != 0.0;
        }
        EXPECT_GT(interacting, 500); // the random pairs mostly lie within the kernel's support
    }
}

// The study's scheme compiled without the switches gives the bits the switches' path gives
// with every switch off.
TYPED_TEST(PairSymmetry, StudyPathMatchesTheSwitchesPath) {
    std::mt19937_64 random(5);
    const PairParameters& study = study_parameters;
    for (int trial = 0; trial < 2000; ++trial) {
        RandomPair p = random_pair(random);
        p.i.grad_h_factor = p.j.grad_h_factor = 1.0;
        const PairResult lean = interact_one_sided<TypeParam, false>(p.forward, p.i, p.j, study);
        const PairResult full = interact_one_sided<TypeParam, true>(p.forward, p.i, p.j, study);
        EXPECT_EQ(lean, full);
    }
}

TEST(Symmetrisation, MeansAreSymmetricAndOrdered) {
    const double h_i = 0.3, h_j = 1.7;
    EXPECT_EQ(ArithmeticMean::smoothing_length(h_i, h_j),
              ArithmeticMean::smoothing_length(h_j, h_i));
    EXPECT_EQ(GeometricMean::smoothing_length(h_i, h_j), GeometricMean::smoothing_length(h_j, h_i));
    EXPECT_EQ(HarmonicMean::smoothing_length(h_i, h_j), HarmonicMean::smoothing_length(h_j, h_i));
    EXPECT_GT(ArithmeticMean::smoothing_length(h_i, h_j),
              GeometricMean::smoothing_length(h_i, h_j));
    EXPECT_GT(GeometricMean::smoothing_length(h_i, h_j), HarmonicMean::smoothing_length(h_i, h_j));
    EXPECT_EQ(KernelAverage::kernel(0.9, h_i, h_j),
              0.5 * (kernel::value(0.9, h_i) + kernel::value(0.9, h_j)));
}

} // namespace
} // namespace remora
