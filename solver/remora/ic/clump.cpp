#include "remora/ic/clump.hpp"

#include "remora/run.hpp"
#include "remora/simulation.hpp"
#include "remora/units.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace remora {

namespace {

// Velocities decay by e in this fraction of the relaxation time, so that the clump settles
// into equilibrium well before the relaxation ends.
constexpr double damping_time_fraction = 0.1;

// The clump alone in open space, under self-gravity, with the scene's SPH scheme.
Scene isolation_scene(const Scene& scene, const ClumpConfig& clump) {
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
    return isolated;
}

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

ClumpReport measure(const Particles& particles, long steps) {
    std::vector<double> radii;
    for (std::size_t i = 0; i < particles.size(); ++i)
        radii.push_back(std::hypot(particles[Field::position_x][i], particles[Field::position_y][i],
                                   particles[Field::position_z][i]));
    std::sort(radii.begin(), radii.end());
    const auto& density = particles[Field::density];
    const auto& h = particles[Field::smoothing_length];
    double mean_h = 0.0;
    for (const double value : h)
        mean_h += value / static_cast<double>(h.size());
    return {radii.back(), radii[radii.size() / 2],
            *std::max_element(density.begin(), density.end()), mean_h, steps};
}

} // namespace

RelaxedClump make_clump(const Scene& scene, const ClumpConfig& clump,
                        double mean_molecular_weight) {
    const double internal_energy = units::internal_energy_from_temperature(
        clump.temperature, mean_molecular_weight, scene.eos.gamma);
    const Scene isolated = isolation_scene(scene, clump);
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
        });
    RelaxedClump relaxed{simulation.particles(), {}};
    centre(relaxed.particles);
    relaxed.report = measure(relaxed.particles, simulation.steps());
    return relaxed;
}

} // namespace remora
