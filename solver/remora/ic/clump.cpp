#include "remora/ic/clump.hpp"

#include "remora/gravity/softening.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/io/progress.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/spec/units.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace remora {

namespace {

// Velocities decay by e in this fraction of the relaxation time, so that the clump settles
// into equilibrium well before the relaxation ends.
constexpr double damping_time_fraction = 0.1;

Particles random_sphere(const ClumpConfig& clump, double internal_energy) {
    std::mt19937_64 random(clump.seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const auto count = static_cast<std::size_t>(clump.particles);
    Particles particles(count);
    for (const Field field : hydro_fields())
        particles.enable(field);
    for (std::size_t i = 0; i < count; ++i) {
        Vector3 point{};
        do {
            for (double& coordinate : point)
                coordinate = unit(random);
        } while (point[0] * point[0] + point[1] * point[1] + point[2] * point[2] >= 1.0);
        particles.ids()[i] = i + 1;
        particles[Field::position_x][i] = clump.initial_radius * point[0];
        particles[Field::position_y][i] = clump.initial_radius * point[1];
        particles[Field::position_z][i] = clump.initial_radius * point[2];
        particles[Field::mass][i] = clump.particle_mass;
        particles[Field::internal_energy][i] = internal_energy;
    }
    return particles;
}

// Moves the centre of mass to the origin and stops the bulk motion.
void centre(Particles& particles) {
    const auto& mass = particles[Field::mass];
    double total = 0.0;
    Vector3 position{}, momentum{};
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    const Field velocities[] = {Field::velocity_x, Field::velocity_y, Field::velocity_z};
    for (std::size_t i = 0; i < particles.size(); ++i) {
        total += mass[i];
        for (int a = 0; a < 3; ++a) {
            position[a] += mass[i] * particles[coordinates[a]][i];
            momentum[a] += mass[i] * particles[velocities[a]][i];
        }
    }
    for (std::size_t i = 0; i < particles.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            particles[coordinates[a]][i] -= position[a] / total;
            particles[velocities[a]][i] = 0.0;
        }
}

double distance_from_origin(const Particles& particles, std::size_t i) {
    return std::hypot(particles[Field::position_x][i], particles[Field::position_y][i],
                      particles[Field::position_z][i]);
}

void scale_position(Particles& particles, std::size_t i, double factor) {
    for (const Field x : {Field::position_x, Field::position_y, Field::position_z})
        particles[x][i] *= factor;
}

ClumpReport clump_report(const Particles& particles, long steps) {
    std::vector<double> radii;
    for (std::size_t i = 0; i < particles.size(); ++i)
        radii.push_back(distance_from_origin(particles, i));
    const measure::ClumpSize size = measure::clump_size(std::move(radii));
    const auto& density = particles[Field::density];
    const auto& h = particles[Field::smoothing_length];
    ClumpReport report;
    report.radius = size.outer_radius;
    report.half_mass_radius = size.half_mass_radius;
    report.central_density = *std::max_element(density.begin(), density.end());
    for (const double value : h)
        report.mean_smoothing_length += value / static_cast<double>(h.size());
    report.steps = steps;
    return report;
}

// The diffuse core: the particles, centred, keep their directions and their order in radius,
// and the k-th innermost of N moves to R ((k + 1/2) / (N - 1/2))^(1/3), where a uniform sphere
// of radius R encloses k + 1/2 particles' mass (the clump's particles are of equal mass), scaled
// so that the outermost stays at R. Spreading moves the centre of mass a little; the clump is
// centred again and scaled back to R, which keeps the centre.
void spread_core(Particles& particles, double outer_radius) {
    const std::size_t count = particles.size();
    std::vector<double> radius(count);
    std::vector<std::size_t> order(count);
    for (std::size_t i = 0; i < count; ++i) {
        radius[i] = distance_from_origin(particles, i);
        order[i] = i;
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return radius[a] < radius[b]; });
    const double last = static_cast<double>(count) - 0.5;
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = order[k];
        const double target = outer_radius * std::cbrt((static_cast<double>(k) + 0.5) / last);
        scale_position(particles, i, target / radius[i]);
    }
    centre(particles);
    double outermost = 0.0;
    for (std::size_t i = 0; i < count; ++i)
        outermost = std::max(outermost, distance_from_origin(particles, i));
    for (std::size_t i = 0; i < count; ++i)
        scale_position(particles, i, outer_radius / outermost);
}

// The sum over pairs of r_ij . F_ij / G under Eq. 14 at the given length, positive where the
// pairs push the clump apart, and the sum of |r_ij . F_ij| / G, for the ratio.
struct PairVirial {
    double sum = 0.0;
    double magnitude = 0.0;
};

PairVirial pair_virial(const Particles& particles, const GravityConfig& gravity, double length) {
    const gravity::RepulsiveCore law{length, {gravity.repulsion_a, gravity.repulsion_n}};
    const auto& mass = particles[Field::mass];
    PairVirial virial;
    for (std::size_t i = 0; i < particles.size(); ++i)
        for (std::size_t j = i + 1; j < particles.size(); ++j) {
            const double dx = particles[Field::position_x][i] - particles[Field::position_x][j];
            const double dy = particles[Field::position_y][i] - particles[Field::position_y][j];
            const double dz = particles[Field::position_z][i] - particles[Field::position_z][j];
            const double squared = dx * dx + dy * dy + dz * dz;
            // The pair force is -G m_i m_j g(r) r_ij, so r_ij . F_ij = -G m_i m_j g(r) r^2.
            const double term = -mass[i] * mass[j] * law.force_factor(std::sqrt(squared)) * squared;
            virial.sum += term;
            virial.magnitude += std::abs(term);
        }
    return virial;
}

// Long lengths make every pair repel (U_g' > 0 near x = 0 for a < 1) and short ones make
// every pair attract (U_g -> 1/x), so the balancing length is bracketed by these multiples of
// the clump's radius; 60 halvings of the bracket in log length go past double precision.
constexpr double equilibrium_bracket = 1e3;
constexpr int equilibrium_bisections = 60;

DiffuseCoreReport balance(const Particles& particles, const GravityConfig& gravity,
                          double compact_half_mass_radius, double outer_radius) {
    DiffuseCoreReport report;
    report.compact_half_mass_radius = compact_half_mass_radius;
    const PairVirial virial =
        pair_virial(particles, gravity, gravity.softening * gravity.repulsion_scale);
    report.virial_ratio = virial.magnitude > 0.0 ? virial.sum / virial.magnitude : 0.0;
    double shorter = outer_radius / equilibrium_bracket;
    double longer = outer_radius * equilibrium_bracket;
    if (!(pair_virial(particles, gravity, shorter).sum < 0.0 &&
          pair_virial(particles, gravity, longer).sum > 0.0))
        return report;
    for (int step = 0; step < equilibrium_bisections; ++step) {
        const double middle = std::sqrt(shorter * longer);
        (pair_virial(particles, gravity, middle).sum > 0.0 ? longer : shorter) = middle;
    }
    report.equilibrium_repulsion_scale = std::sqrt(shorter * longer) / gravity.softening;
    return report;
}

} // namespace

// A diffuse_core clump relaxes as the compact one does, under the spline law.
Scene clump_relaxation_scene(const Scene& scene, const ClumpConfig& clump) {
    Scene isolated;
    isolated.name = scene.name + "_clump";
    isolated.units = scene.units;
    isolated.box = Box{scene.box.size, false};
    isolated.eos = scene.eos;
    isolated.sph = scene.sph;
    isolated.viscosity = scene.viscosity;
    isolated.integrator.courant = scene.integrator.courant;
    isolated.integrator.t_end = clump.relaxation_time;
    isolated.gravity = scene.gravity;
    isolated.gravity.type = GravityType::clump;
    if (clump.profile == ClumpProfile::diffuse_core) isolated.gravity.law = SofteningLaw::spline;
    return isolated;
}

RelaxedClump make_clump(const Scene& scene, const ClumpConfig& clump, double mean_molecular_weight,
                        bool show_progress) {
    const double internal_energy = units::internal_energy_from_temperature(
        clump.temperature, mean_molecular_weight, scene.eos.gamma);
    const Scene isolated = clump_relaxation_scene(scene, clump);
    ProgressSettings progress_settings;
    progress_settings.enabled = show_progress;
    progress_settings.label = "clump: relaxation";
    progress_settings.t_end = clump.relaxation_time;
    progress_settings.show_times_as(OutputUnits(scene.units));
    ProgressReporter progress(progress_settings);
    Simulation simulation(isolated, random_sphere(clump, internal_energy));
    const double damping_time = damping_time_fraction * clump.relaxation_time;
    const bool isothermal = clump.preparation != ClumpPreparation::adiabatic;
    if (clump.relaxation_time > 0.0)
        integrate(simulation, [&](const Simulation&, double dt, bool) {
            // Fixed temperature, a stand-in for the radiative cooling of the study's code,
            // unless the preparation is adiabatic.
            Particles& state = simulation.particles_between_steps();
            const double damping = std::exp(-dt / damping_time);
            for (std::size_t i = 0; i < state.size(); ++i) {
                if (isothermal) state[Field::internal_energy][i] = internal_energy;
                for (const Field v : {Field::velocity_x, Field::velocity_y, Field::velocity_z})
                    state[v][i] *= damping;
            }
            progress.update(simulation.steps(), simulation.time(), dt);
        });
    progress.finish(simulation.steps(), simulation.time());
    RelaxedClump relaxed{simulation.particles(), {}};
    centre(relaxed.particles);
    relaxed.report = clump_report(relaxed.particles, simulation.steps());
    if (clump.profile == ClumpProfile::compact) return relaxed;

    const ClumpReport compact = relaxed.report;
    spread_core(relaxed.particles, compact.radius);
    // Densities and smoothing lengths of the spread clump, for its record and as the run's
    // first guess of h.
    const Simulation spread(isolated, std::move(relaxed.particles));
    relaxed.particles = spread.particles();
    relaxed.report = clump_report(relaxed.particles, compact.steps);
    relaxed.report.diffuse_core =
        balance(relaxed.particles, scene.gravity, compact.half_mass_radius, compact.radius);
    return relaxed;
}

} // namespace remora
