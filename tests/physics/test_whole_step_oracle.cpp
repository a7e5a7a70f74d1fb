// Whole-step oracle: every particle's h, rho, acceleration and du/dt from one force evaluation of
// the solver (the one the Simulation constructor makes) against a brute-force O(N^2) reference
// that shares nothing with the solver but the M4 kernel formula, written out again below. The
// reference has its own minimum image, its own h solve, its own density sums and Eq. 6 pair sums
// over every pair of particles: no cell grid, no Verlet list, no skin. A neighbour missed by any
// of the solver's search structures changes a particle's sums by a whole pair term, of order
// 1e-2 of them; the comparison is to 1e-10.
//
// The scene is drag-like: hot gas at random positions in a periodic box and a cold, dense clump
// straddling two faces of the box, whose particles sit at the h floor while they fall inside the
// hot particles' 2h. That is where the smoothing-length rules and the symmetrisations differ.
#include "remora/integrate/simulation.hpp"
#include "remora/spec/scene_file.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace remora {
namespace {

constexpr std::size_t hot_count = 2000;
constexpr std::size_t clump_count = 100;
constexpr std::size_t particle_count = hot_count + clump_count;
// N_SPH: the solver's default, within the brief's calibration (52-62), and a whole number as the
// neighbour_count rule needs.
constexpr double neighbour_target = 58.0;
// The hot h is about 0.095 in this box; the clump's own h would be about 0.015. The floor lies
// between, as in the study (h_min = 37.5 kpc below h_hot = 100 kpc), so the clump sits at it.
constexpr double smoothing_length_floor = 0.035;
// A few times smaller than the hot h, so that the whole clump falls inside a hot particle's 2h.
constexpr double clump_radius = 0.03;
// Near the x = L and y = 0 faces, so that the clump and its neighbours need the minimum image.
constexpr std::array<double, 3> clump_centre{0.99, 0.015, 0.5};
constexpr std::array<double, 3> clump_bulk_velocity{1.5, -0.5, 0.0};
constexpr double clump_velocity_dispersion = 0.1;
constexpr double hot_to_cold_energy_ratio = 1000.0;
// Not the study's 5/3 and 1, 2, 0.01: values no code could reproduce by ignoring the scene's.
constexpr double gamma_ratio = 1.4;
constexpr double viscosity_alpha = 1.1;
constexpr double viscosity_beta = 2.3;
constexpr double viscosity_eta2 = 0.015;
// The reference keeps, out of all N^2 pairs, those closer than this; every 2h stays below it
// (asserted), so no pair that could interact is left out.
constexpr double candidate_radius = 0.3;
// The bound.
constexpr double tolerance = 1e-10;

// The M4 cubic spline of the brief ("The SPH scheme"), written out here rather than taken from
// the solver: W(r, h) = 1/(pi h^3) {1 - 1.5 q^2 + 0.75 q^3 (q < 1); 0.25 (2 - q)^3 (q < 2); 0}.
double spline(double r, double h) {
    const double q = r / h;
    double shape = 0.0;
    if (q < 1.0)
        shape = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    else if (q < 2.0)
        shape = 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
    return shape / (std::numbers::pi * h * h * h);
}

// dW/dr of the same spline.
double spline_derivative(double r, double h) {
    const double q = r / h;
    double slope = 0.0;
    if (q < 1.0)
        slope = -3.0 * q + 2.25 * q * q;
    else if (q < 2.0)
        slope = -0.75 * (2.0 - q) * (2.0 - q);
    return slope / (std::numbers::pi * h * h * h * h);
}

// The reference's own minimum image, for separations of coordinates in [0, L).
double minimum_image(double separation, double length) {
    return separation - length * std::round(separation / length);
}

enum class ForceKernel { arithmetic, geometric, harmonic, kernel_average, split };

const char* kernel_name(ForceKernel kernel) {
    switch (kernel) {
    case ForceKernel::arithmetic:
        return "arithmetic";
    case ForceKernel::geometric:
        return "geometric";
    case ForceKernel::harmonic:
        return "harmonic";
    case ForceKernel::kernel_average:
        return "kernel_average";
    case ForceKernel::split:
        return "split";
    }
    return "unknown";
}

const char* density_name(DensityForm form) {
    return form == DensityForm::gather ? "gather" : "symmetric";
}

// The scene of one combination, in code units (the internal units).
Scene oracle_scene(SmoothingLengthRule rule, ForceKernel kernel, DensityForm density) {
    Scene scene = testing::periodic_box_scene();
    scene.name = "whole_step_oracle";
    scene.eos.gamma = gamma_ratio;
    scene.sph.neighbours = neighbour_target;
    scene.sph.h_min = smoothing_length_floor;
    // The solver stops at |N(h) - N_SPH| <= h_tolerance N_SPH; at 1e-12 its h lies within a
    // few 1e-13 of the root (d ln N / d ln h is about 3; 5e-13 measured), so the 1e-10
    // comparison measures the sums, not the solve's tolerance.
    scene.sph.h_tolerance = 1e-12;
    scene.sph.smoothing_length_rule = rule;
    scene.sph.density_form = density;
    switch (kernel) {
    case ForceKernel::arithmetic:
        scene.sph.symmetrisation = Symmetrisation::arithmetic;
        break;
    case ForceKernel::geometric:
        scene.sph.symmetrisation = Symmetrisation::geometric;
        break;
    case ForceKernel::harmonic:
        scene.sph.symmetrisation = Symmetrisation::harmonic;
        break;
    case ForceKernel::kernel_average:
        scene.sph.symmetrisation = Symmetrisation::kernel_average;
        break;
    case ForceKernel::split:
        // The symmetrisation stays at its default (arithmetic): under the split form only the
        // symmetric density uses it (density.cpp, with_density_kernel).
        scene.sph.force_form = ForceForm::split;
        break;
    }
    scene.viscosity.alpha = viscosity_alpha;
    scene.viscosity.beta = viscosity_beta;
    scene.viscosity.eta2 = viscosity_eta2;
    scene.viscosity.balsara = false;
    scene.gravity.type = GravityType::none;
    return scene;
}

// Hot gas (ids 1 to hot_count: masses in [0.5, 1.5] of the mean, u in [0.5, 1.5], random
// velocities of rms 1, so that about half the pairs approach and the viscosity acts on them)
// and the clump (the next ids: the same masses, a bulk velocity, u 1000 times lower).
Particles make_particles(const Scene& scene) {
    Particles particles = testing::random_hot_particles(scene, hot_count, 1.0, 20260517);
    std::mt19937_64 random(4242);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> dispersion(0.0, clump_velocity_dispersion);
    const double mean_mass = scene.box.volume() / static_cast<double>(hot_count);
    const Field positions[] = {Field::position_x, Field::position_y, Field::position_z};
    const Field velocities[] = {Field::velocity_x, Field::velocity_y, Field::velocity_z};
    for (std::size_t k = 0; k < clump_count; ++k) {
        const std::size_t i = particles.append(hot_count + k + 1);
        std::array<double, 3> offset{};
        do {
            for (double& component : offset)
                component = 2.0 * unit(random) - 1.0;
        } while (offset[0] * offset[0] + offset[1] * offset[1] + offset[2] * offset[2] > 1.0);
        for (int axis = 0; axis < 3; ++axis) {
            const double length = scene.box.size[axis];
            double x = clump_centre[axis] + clump_radius * offset[axis];
            x -= length * std::floor(x / length);
            particles[positions[axis]][i] = x < length ? x : 0.0;
            particles[velocities[axis]][i] = clump_bulk_velocity[axis] + dispersion(random);
        }
        particles[Field::mass][i] = mean_mass * (0.5 + unit(random));
        particles[Field::internal_energy][i] = (0.5 + unit(random)) / hot_to_cold_energy_ratio;
    }
    return particles;
}

// One other particle within candidate_radius: r_ij = x_i - x_j by the minimum image.
struct Neighbour {
    std::uint32_t index;
    double r, dx, dy, dz;
};

// The reference's copy of the initial state, indexed by id - 1, and for each particle every other
// particle within candidate_radius, nearest first, from a scan over all N^2 pairs.
struct OracleParticles {
    std::vector<double> x, y, z, vx, vy, vz, mass, internal_energy;
    std::vector<std::vector<Neighbour>> neighbours;
    bool in_clump(std::size_t i) const { return i >= hot_count; }
};

OracleParticles copy_for_reference(const Particles& particles, const Box& box) {
    OracleParticles oracle;
    const std::size_t count = particles.size();
    for (auto* field : {&oracle.x, &oracle.y, &oracle.z, &oracle.vx, &oracle.vy, &oracle.vz,
                        &oracle.mass, &oracle.internal_energy})
        field->resize(count);
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = particles.ids()[k] - 1;
        oracle.x[i] = particles[Field::position_x][k];
        oracle.y[i] = particles[Field::position_y][k];
        oracle.z[i] = particles[Field::position_z][k];
        oracle.vx[i] = particles[Field::velocity_x][k];
        oracle.vy[i] = particles[Field::velocity_y][k];
        oracle.vz[i] = particles[Field::velocity_z][k];
        oracle.mass[i] = particles[Field::mass][k];
        oracle.internal_energy[i] = particles[Field::internal_energy][k];
    }
    oracle.neighbours.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t j = 0; j < count; ++j) {
            if (j == i) continue;
            const double dx = minimum_image(oracle.x[i] - oracle.x[j], box.size[0]);
            const double dy = minimum_image(oracle.y[i] - oracle.y[j], box.size[1]);
            const double dz = minimum_image(oracle.z[i] - oracle.z[j], box.size[2]);
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r < candidate_radius)
                oracle.neighbours[i].push_back({static_cast<std::uint32_t>(j), r, dx, dy, dz});
        }
        std::sort(oracle.neighbours[i].begin(), oracle.neighbours[i].end(),
                  [](const Neighbour& a, const Neighbour& b) { return a.r < b.r; });
    }
    return oracle;
}

// (4 pi/3) (2h)^3 sum_j w_j W(r_ij, h), self included (w_i = 1): the weighted_count rule's
// count with w_j = 1, the mass rule's with w_j = m_j / m_i.
double weighted_count(const OracleParticles& oracle, std::size_t i, double h, bool by_mass) {
    double sum = spline(0.0, h);
    for (const Neighbour& neighbour : oracle.neighbours[i]) {
        if (neighbour.r >= 2.0 * h) break; // nearest first
        const double weight = by_mass ? oracle.mass[neighbour.index] / oracle.mass[i] : 1.0;
        sum += weight * spline(neighbour.r, h);
    }
    const double support = 2.0 * h;
    return 4.0 * std::numbers::pi / 3.0 * support * support * support * sum;
}

// h_i under each rule of the brief and schemas/scene.schema.json, floored at h_min.
std::vector<double> reference_smoothing_lengths(const OracleParticles& oracle,
                                                SmoothingLengthRule rule) {
    std::vector<double> h(particle_count);
    const auto rank = static_cast<std::size_t>(neighbour_target);
    for (std::size_t i = 0; i < particle_count; ++i) {
        const std::vector<Neighbour>& neighbours = oracle.neighbours[i];
        if (rule == SmoothingLengthRule::neighbour_count) {
            // Half the distance to the N_SPH-th nearest other particle, self not counted.
            // Fewer than N_SPH within candidate_radius: h is then at least half of it, which
            // the test refuses (2h < candidate_radius).
            h[i] = neighbours.size() < rank
                       ? candidate_radius
                       : std::max(0.5 * neighbours[rank - 1].r, smoothing_length_floor);
            continue;
        }
        // The root of the count, which rises with h: bisection between h -> 0 (the count there
        // is self's 32/3 < N_SPH) and half the candidate radius, to 1e-15 relative.
        const bool by_mass = rule == SmoothingLengthRule::mass;
        double low = 0.0, high = 0.5 * candidate_radius;
        EXPECT_GE(weighted_count(oracle, i, high, by_mass), neighbour_target)
            << "the root of particle " << i + 1 << " lies beyond candidate_radius / 2";
        for (int iteration = 0; iteration < 200 && high - low > 1e-15 * high; ++iteration) {
            const double middle = 0.5 * (low + high);
            (weighted_count(oracle, i, middle, by_mass) < neighbour_target ? low : high) = middle;
        }
        h[i] = std::max(0.5 * (low + high), smoothing_length_floor);
    }
    return h;
}

// h_ij of the symmetrisation; kernel averaging and the split form take the arithmetic mean for
// the viscosity's mu_ij (symmetrisation.hpp's header and README.md, "Scheme choices recorded").
double mean_smoothing_length(ForceKernel kernel, double h_i, double h_j) {
    switch (kernel) {
    case ForceKernel::geometric:
        return std::sqrt(h_i * h_j);
    case ForceKernel::harmonic:
        return 2.0 * h_i * h_j / (h_i + h_j);
    default:
        return 0.5 * (h_i + h_j);
    }
}

// W̄_ij of the brief's four symmetrisations (kernel averaging is Eq. 7).
double symmetrised_spline(ForceKernel kernel, double r, double h_i, double h_j) {
    if (kernel == ForceKernel::kernel_average || kernel == ForceKernel::split)
        return 0.5 * (spline(r, h_i) + spline(r, h_j));
    return spline(r, mean_smoothing_length(kernel, h_i, h_j));
}

double symmetrised_spline_derivative(ForceKernel kernel, double r, double h_i, double h_j) {
    if (kernel == ForceKernel::kernel_average || kernel == ForceKernel::split)
        return 0.5 * (spline_derivative(r, h_i) + spline_derivative(r, h_j));
    return spline_derivative(r, mean_smoothing_length(kernel, h_i, h_j));
}

// What the reference computes for every particle (index id - 1), with the scales its errors
// are measured against: the sums of the magnitudes of the pair terms of a and of du/dt.
struct ReferenceFields {
    std::vector<double> density, ax, ay, az, heating;
    std::vector<double> acceleration_scale, heating_scale;
    long interacting_pairs = 0, approaching_pairs = 0;
};

ReferenceFields reference_fields(const OracleParticles& oracle, const std::vector<double>& h,
                                 ForceKernel kernel, DensityForm density_form) {
    ReferenceFields out;
    for (auto* field : {&out.density, &out.ax, &out.ay, &out.az, &out.heating,
                        &out.acceleration_scale, &out.heating_scale})
        field->assign(particle_count, 0.0);
    // The symmetric density takes the W̄_ij of sph.symmetrisation, which the split form leaves
    // at arithmetic (oracle_scene).
    const ForceKernel density_kernel =
        kernel == ForceKernel::split ? ForceKernel::arithmetic : kernel;
    // rho_i = sum_j m_j W(r_ij, h_i) (gather) or sum_j m_j W̄_ij (symmetric), self included:
    // W̄_ii = W(0, h_i) under every symmetrisation.
    for (std::size_t i = 0; i < particle_count; ++i) {
        double sum = oracle.mass[i] * spline(0.0, h[i]);
        for (const Neighbour& neighbour : oracle.neighbours[i]) {
            const std::size_t j = neighbour.index;
            sum += oracle.mass[j] *
                   (density_form == DensityForm::gather
                        ? spline(neighbour.r, h[i])
                        : symmetrised_spline(density_kernel, neighbour.r, h[i], h[j]));
        }
        out.density[i] = sum;
    }
    // P = (gamma - 1) rho u and c = sqrt(gamma P / rho) (brief, "The SPH scheme").
    std::vector<double> pressure_term(particle_count), sound_speed(particle_count);
    for (std::size_t i = 0; i < particle_count; ++i) {
        const double pressure = (gamma_ratio - 1.0) * out.density[i] * oracle.internal_energy[i];
        pressure_term[i] = pressure / (out.density[i] * out.density[i]);
        sound_speed[i] = std::sqrt(gamma_ratio * pressure / out.density[i]);
    }
    for (std::size_t i = 0; i < particle_count; ++i) {
        for (const Neighbour& neighbour : oracle.neighbours[i]) {
            const std::size_t j = neighbour.index;
            const double r = neighbour.r;
            // Pairs interact within 2 max(h_i, h_j); the kernels vanish beyond.
            if (r >= 2.0 * std::max(h[i], h[j])) continue;
            ++out.interacting_pairs;
            const double dvx = oracle.vx[i] - oracle.vx[j], dvy = oracle.vy[i] - oracle.vy[j],
                         dvz = oracle.vz[i] - oracle.vz[j];
            const double v_dot_r = dvx * neighbour.dx + dvy * neighbour.dy + dvz * neighbour.dz;
            // Monaghan viscosity (brief): Pi_ij = (-alpha c̄ mu + beta mu^2) / rhō for an
            // approaching pair, mu = h_ij v_ij . r_ij / (r^2 + eta^2), eta^2 = eta2 h_ij^2.
            double viscosity = 0.0;
            if (v_dot_r < 0.0) {
                ++out.approaching_pairs;
                const double h_ij = mean_smoothing_length(kernel, h[i], h[j]);
                const double mu = h_ij * v_dot_r / (r * r + viscosity_eta2 * h_ij * h_ij);
                const double mean_sound_speed = 0.5 * (sound_speed[i] + sound_speed[j]);
                const double mean_density = 0.5 * (out.density[i] + out.density[j]);
                viscosity = (-viscosity_alpha * mean_sound_speed * mu + viscosity_beta * mu * mu) /
                            mean_density;
            }
            // grad_i W = dW/dr r_ij / r: the factors below multiply r_ij.
            double force_factor = 0.0, heating_factor = 0.0;
            if (kernel == ForceKernel::split) {
                // P_i/rho_i^2 grad W(h_i) + P_j/rho_j^2 grad W(h_j) + Pi_ij times the mean of the
                // two gradients; du_i/dt takes P_i/rho_i^2 grad W(h_i) + Pi_ij/2 times the mean
                // (hydro_forces_kern.hpp's header, README.md).
                const double own = spline_derivative(r, h[i]) / r;
                const double other = spline_derivative(r, h[j]) / r;
                const double mean = 0.5 * (own + other);
                force_factor = pressure_term[i] * own + pressure_term[j] * other + viscosity * mean;
                heating_factor = (pressure_term[i] * own + 0.5 * viscosity * mean) * v_dot_r;
            } else {
                // Eq. 6 of the brief: dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij)
                // grad_i W̄_ij and du_i/dt = sum_j m_j (P_i/rho_i^2 + Pi_ij/2) v_ij . grad_i W̄_ij.
                const double gradient = symmetrised_spline_derivative(kernel, r, h[i], h[j]) / r;
                force_factor = (pressure_term[i] + pressure_term[j] + viscosity) * gradient;
                heating_factor = (pressure_term[i] + 0.5 * viscosity) * gradient * v_dot_r;
            }
            const double m_j = oracle.mass[j];
            out.ax[i] -= m_j * force_factor * neighbour.dx;
            out.ay[i] -= m_j * force_factor * neighbour.dy;
            out.az[i] -= m_j * force_factor * neighbour.dz;
            out.heating[i] += m_j * heating_factor;
            out.acceleration_scale[i] += m_j * std::abs(force_factor) * r;
            out.heating_scale[i] += m_j * std::abs(heating_factor);
        }
    }
    return out;
}

// Everything the combinations share: the particles, the reference's copy of them and its h under
// each rule (h depends on nothing else), built once.
struct OracleData {
    Particles particles;
    OracleParticles oracle;
    std::array<std::vector<double>, 3> smoothing_lengths; // by SmoothingLengthRule
};

const OracleData& oracle_data() {
    static const OracleData data = [] {
        OracleData built;
        const Scene scene = oracle_scene(SmoothingLengthRule::neighbour_count,
                                         ForceKernel::arithmetic, DensityForm::gather);
        built.particles = make_particles(scene);
        built.oracle = copy_for_reference(built.particles, scene.box);
        for (const SmoothingLengthRule rule :
             {SmoothingLengthRule::neighbour_count, SmoothingLengthRule::weighted_count,
              SmoothingLengthRule::mass})
            built.smoothing_lengths[static_cast<std::size_t>(rule)] =
                reference_smoothing_lengths(built.oracle, rule);
        return built;
    }();
    return data;
}

const std::vector<double>& reference_h(SmoothingLengthRule rule) {
    return oracle_data().smoothing_lengths[static_cast<std::size_t>(rule)];
}

// The largest error of one quantity over the particles, and whose.
struct WorstError {
    double error = 0.0;
    std::uint64_t id = 0;
    void update(double candidate, std::uint64_t candidate_id) {
        if (!(candidate <= error)) { // NaN counts as worst
            error = candidate;
            id = candidate_id;
        }
    }
};

using Combination = std::tuple<SmoothingLengthRule, ForceKernel, DensityForm>;

class WholeStepOracle : public ::testing::TestWithParam<Combination> {};

TEST_P(WholeStepOracle, SolverMatchesBruteForceReference) {
    const auto [rule, kernel, density_form] = GetParam();
    const Scene scene = oracle_scene(rule, kernel, density_form);
    // Every combination of the grid passes the solver's own scene checks (none is refused: grad-h
    // is off and N_SPH is whole); a refused one would be no scheme the solver runs.
    ASSERT_NO_THROW(check_scene(scene, "whole_step_oracle"));
    const OracleData& data = oracle_data();
    const std::vector<double>& h = reference_h(rule);
    const ReferenceFields reference = reference_fields(data.oracle, h, kernel, density_form);
    for (std::size_t i = 0; i < particle_count; ++i)
        ASSERT_LT(2.0 * h[i], candidate_radius) << "particle " << i + 1;

    const Simulation simulation(scene, data.particles);
    const Particles& solved = simulation.particles();
    ASSERT_EQ(solved.size(), particle_count);
    std::vector<bool> seen(particle_count, false);
    // Errors relative to what each sum is made of: h and rho plainly (rho's terms are all
    // positive, so rho is their magnitude), a and du/dt against the sum of the magnitudes of
    // their pair terms, Sum_j |m_j (...) grad_i W̄_ij|. Rounding acts on that scale, and a
    // missed neighbour removes one whole term of it (~1/N_SPH), while |a_i| itself may nearly
    // cancel and would make a plain relative error meaningless for a particle in balance.
    WorstError h_error, density_error, acceleration_error, heating_error;
    for (std::size_t k = 0; k < particle_count; ++k) {
        const std::uint64_t id = solved.ids()[k];
        ASSERT_GE(id, 1u);
        ASSERT_LE(id, particle_count);
        const std::size_t i = id - 1;
        ASSERT_FALSE(seen[i]) << "id " << id << " appears twice";
        seen[i] = true;
        h_error.update(std::abs(solved[Field::smoothing_length][k] - h[i]) / h[i], id);
        density_error.update(
            std::abs(solved[Field::density][k] - reference.density[i]) / reference.density[i], id);
        const double dax = solved[Field::acceleration_x][k] - reference.ax[i];
        const double day = solved[Field::acceleration_y][k] - reference.ay[i];
        const double daz = solved[Field::acceleration_z][k] - reference.az[i];
        acceleration_error.update(
            std::sqrt(dax * dax + day * day + daz * daz) / reference.acceleration_scale[i], id);
        heating_error.update(
            std::abs(solved[Field::internal_energy_rate][k] - reference.heating[i]) /
                reference.heating_scale[i],
            id);
    }
    std::printf("oracle %-15s %-14s %-9s  h %.1e  rho %.1e  a %.1e  du/dt %.1e\n",
                to_string(rule).c_str(), kernel_name(kernel), density_name(density_form),
                h_error.error, density_error.error, acceleration_error.error, heating_error.error);
    RecordProperty("max_h_error", std::to_string(h_error.error));
    RecordProperty("max_density_error", std::to_string(density_error.error));
    RecordProperty("max_acceleration_error", std::to_string(acceleration_error.error));
    RecordProperty("max_heating_error", std::to_string(heating_error.error));
    EXPECT_LT(h_error.error, tolerance) << "worst particle id " << h_error.id;
    EXPECT_LT(density_error.error, tolerance) << "worst particle id " << density_error.id;
    EXPECT_LT(acceleration_error.error, tolerance) << "worst particle id " << acceleration_error.id;
    EXPECT_LT(heating_error.error, tolerance) << "worst particle id " << heating_error.id;
}

INSTANTIATE_TEST_SUITE_P(
    Grid, WholeStepOracle,
    ::testing::Combine(::testing::Values(SmoothingLengthRule::neighbour_count,
                                         SmoothingLengthRule::weighted_count,
                                         SmoothingLengthRule::mass),
                       ::testing::Values(ForceKernel::arithmetic, ForceKernel::geometric,
                                         ForceKernel::harmonic, ForceKernel::kernel_average,
                                         ForceKernel::split),
                       ::testing::Values(DensityForm::gather, DensityForm::symmetric)),
    [](const ::testing::TestParamInfo<Combination>& info) {
        return to_string(std::get<0>(info.param)) + "_" + kernel_name(std::get<1>(info.param)) +
               "_" + density_name(std::get<2>(info.param));
    });

// The largest difference between two references' accelerations, against the first's scale.
double largest_acceleration_difference(const ReferenceFields& a, const ReferenceFields& b) {
    double largest = 0.0;
    for (std::size_t i = 0; i < particle_count; ++i) {
        const double dx = a.ax[i] - b.ax[i], dy = a.ay[i] - b.ay[i], dz = a.az[i] - b.az[i];
        largest =
            std::max(largest, std::sqrt(dx * dx + dy * dy + dz * dz) / a.acceleration_scale[i]);
    }
    return largest;
}

// The grid cannot pass vacuously: in this scene the rules, the symmetrisations and the density
// forms all give different answers, far beyond the 1e-10 the comparison resolves, and the
// viscosity acts on many pairs.
TEST(WholeStepOracleScene, ExercisesEveryDifferenceTheGridTests) {
    const OracleData& data = oracle_data();
    const OracleParticles& oracle = data.oracle;
    const std::vector<double>& by_neighbours = reference_h(SmoothingLengthRule::neighbour_count);
    const std::vector<double>& by_weight = reference_h(SmoothingLengthRule::weighted_count);
    const std::vector<double>& by_mass = reference_h(SmoothingLengthRule::mass);

    // The clump sits at the floor under every rule; the hot gas above it.
    for (const auto* h : {&by_neighbours, &by_weight, &by_mass}) {
        for (std::size_t i = hot_count; i < particle_count; ++i)
            EXPECT_EQ((*h)[i], smoothing_length_floor) << "clump particle " << i + 1;
        std::vector<double> hot(h->begin(), h->begin() + hot_count);
        std::nth_element(hot.begin(), hot.begin() + hot_count / 2, hot.end());
        EXPECT_GT(hot[hot_count / 2], 2.0 * smoothing_length_floor);
    }

    // Hot particles with clump particles inside their 2h, where the two count rules part: the
    // clump fills the nearest-neighbour count but adds little to the kernel-weighted one.
    int hot_near_clump = 0;
    double largest_rule_difference = 0.0;
    for (std::size_t i = 0; i < hot_count; ++i) {
        bool near_clump = false;
        for (const Neighbour& neighbour : oracle.neighbours[i])
            near_clump = near_clump ||
                         (oracle.in_clump(neighbour.index) && neighbour.r < 2.0 * by_neighbours[i]);
        if (!near_clump) continue;
        ++hot_near_clump;
        largest_rule_difference = std::max(
            largest_rule_difference, std::abs(by_neighbours[i] - by_weight[i]) / by_weight[i]);
    }
    std::printf("oracle scene: %d hot particles with the clump inside 2h; neighbour_count and "
                "weighted_count h differ there by up to %.1f%%\n",
                hot_near_clump, 100.0 * largest_rule_difference);
    EXPECT_GE(hot_near_clump, 20);
    EXPECT_GT(largest_rule_difference, 0.01);

    // Unequal masses: the mass rule differs from the weighted count.
    double largest_mass_difference = 0.0;
    for (std::size_t i = 0; i < particle_count; ++i)
        largest_mass_difference =
            std::max(largest_mass_difference, std::abs(by_mass[i] - by_weight[i]) / by_weight[i]);
    EXPECT_GT(largest_mass_difference, 0.01);

    // Every pair of force kernels, and the two density forms, differ somewhere by far more than
    // the tolerance.
    const ForceKernel kernels[] = {ForceKernel::arithmetic, ForceKernel::geometric,
                                   ForceKernel::harmonic, ForceKernel::kernel_average,
                                   ForceKernel::split};
    std::vector<ReferenceFields> by_kernel;
    for (const ForceKernel kernel : kernels)
        by_kernel.push_back(reference_fields(oracle, by_neighbours, kernel, DensityForm::gather));
    for (std::size_t a = 0; a < by_kernel.size(); ++a)
        for (std::size_t b = a + 1; b < by_kernel.size(); ++b)
            EXPECT_GT(largest_acceleration_difference(by_kernel[a], by_kernel[b]), 1e-3)
                << kernel_name(kernels[a]) << " and " << kernel_name(kernels[b]);
    const ReferenceFields symmetric =
        reference_fields(oracle, by_neighbours, ForceKernel::harmonic, DensityForm::symmetric);
    double largest_density_difference = 0.0;
    for (std::size_t i = 0; i < particle_count; ++i)
        largest_density_difference = std::max(
            largest_density_difference,
            std::abs(symmetric.density[i] - by_kernel[2].density[i]) / by_kernel[2].density[i]);
    EXPECT_GT(largest_density_difference, 0.01);

    // The viscosity acts: a good fraction of the interacting pairs approach.
    const ReferenceFields& study = by_kernel[0];
    std::printf("oracle scene: %ld interacting pairs, %.0f%% approaching\n",
                study.interacting_pairs,
                100.0 * static_cast<double>(study.approaching_pairs) /
                    static_cast<double>(study.interacting_pairs));
    EXPECT_GT(study.approaching_pairs, study.interacting_pairs / 4);
}

} // namespace
} // namespace remora
