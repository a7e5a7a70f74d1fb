#include "remora/ic/drag_scene.hpp"

#include "remora/ic/phase_file.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/spec/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace remora {

namespace {

const Field stored_fields[] = {Field::position_x, Field::position_y,      Field::position_z,
                               Field::velocity_x, Field::velocity_y,      Field::velocity_z,
                               Field::mass,       Field::internal_energy, Field::smoothing_length,
                               Field::phase};

void append(Particles& particles, const Vector3& position, const Vector3& velocity, double mass,
            double internal_energy, double smoothing_length, double phase) {
    const std::size_t slot = particles.append(particles.size() + 1);
    particles[Field::position_x][slot] = position[0];
    particles[Field::position_y][slot] = position[1];
    particles[Field::position_z][slot] = position[2];
    particles[Field::velocity_x][slot] = velocity[0];
    particles[Field::velocity_y][slot] = velocity[1];
    particles[Field::velocity_z][slot] = velocity[2];
    particles[Field::mass][slot] = mass;
    particles[Field::internal_energy][slot] = internal_energy;
    particles[Field::smoothing_length][slot] = smoothing_length;
    particles[Field::phase][slot] = phase;
}

// The shift that puts a file clump's centre of mass at the scene's position, or none when it
// is there to round-off already, so that a clump exported from a scene comes back where it was
// (to the ulp of the file's kpc).
// The file's coordinates are taken as one contiguous cloud, wherever it is centred.
Vector3 placement_shift(const Particles& clump, const Vector3& centre, const Box& box) {
    const auto& mass = clump[Field::mass];
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    double total = 0.0;
    Vector3 weighted{};
    for (std::size_t i = 0; i < clump.size(); ++i) {
        total += mass[i];
        for (int a = 0; a < 3; ++a)
            weighted[a] += mass[i] * clump[coordinates[a]][i];
    }
    Vector3 shift{};
    for (int a = 0; a < 3; ++a) {
        shift[a] = centre[a] - weighted[a] / total;
        if (std::abs(shift[a]) <= 1e-12 * box.size[a]) shift[a] = 0.0;
    }
    return shift;
}

// The report a made clump gets from its relaxation, measured on a file clump as placed; its
// central density is unknown before the first density sum.
ClumpReport measure_placed_clump(const Particles& clump, const Vector3& centre, const Box& box) {
    std::vector<double> radii;
    double mean_h = 0.0;
    for (std::size_t i = 0; i < clump.size(); ++i) {
        radii.push_back(std::hypot(box.separation(clump[Field::position_x][i], centre[0], 0),
                                   box.separation(clump[Field::position_y][i], centre[1], 1),
                                   box.separation(clump[Field::position_z][i], centre[2], 2)));
        mean_h += clump[Field::smoothing_length][i] / static_cast<double>(clump.size());
    }
    const measure::ClumpSize size = measure::clump_size(std::move(radii));
    ClumpReport report;
    report.radius = size.outer_radius;
    report.half_mass_radius = size.half_mass_radius;
    report.central_density = std::numeric_limits<double>::quiet_NaN();
    report.mean_smoothing_length = mean_h;
    return report;
}

nlohmann::json file_or_null(const std::string& file) {
    return file.empty() ? nlohmann::json() : nlohmann::json(file);
}

template <class T> nlohmann::json value_or_null(const std::optional<T>& value) {
    return value ? nlohmann::json(*value) : nlohmann::json();
}

nlohmann::json clump_record(const ClumpReport& clump) {
    nlohmann::json record = {{"radius", clump.radius},
                             {"half_mass_radius", clump.half_mass_radius},
                             {"central_density", clump.central_density},
                             {"mean_smoothing_length", clump.mean_smoothing_length},
                             {"relaxation_steps", clump.steps}};
    if (const auto& diffuse = clump.diffuse_core)
        record["diffuse_core"] = {
            {"compact_half_mass_radius", diffuse->compact_half_mass_radius},
            {"virial_ratio", diffuse->virial_ratio},
            {"equilibrium_repulsion_scale", value_or_null(diffuse->equilibrium_repulsion_scale)}};
    return record;
}

} // namespace

nlohmann::json to_json(const DragSceneReport& report) {
    return {
        {"glass",
         {{"density_scatter", report.glass.density_scatter},
          {"neighbour_mean", report.glass.neighbour_mean},
          {"neighbour_spread", report.glass.neighbour_spread},
          {"relaxation_steps", report.glass.steps},
          {"from_cache", report.glass.from_cache}}},
        {"clump", clump_record(report.clump)},
        {"medium_particles", report.medium_particles},
        {"removed_medium_particles", report.removed_medium_particles},
        {"medium_particle_mass", report.medium_particle_mass},
        {"medium_density", report.medium_density},
        {"medium_file", file_or_null(report.medium_file)},
        {"medium_temperature_source", report.medium_file_temperature ? "file_overridden" : "spec"},
        {"medium_file_temperature_k", value_or_null(report.medium_file_temperature)},
        {"clump_file", file_or_null(report.clump_file)}};
}

namespace {

// The glass scaled to the box, at rest, at the medium's temperature and density.
Particles medium_from_glass(const Scene& scene, const DragInitialConditions& drag,
                            DragSceneReport& made, bool show_progress) {
    const Glass glass = cached_glass(drag.medium.particles, drag.medium.glass, scene.sph.neighbours,
                                     default_glass_cache(), show_progress);
    made.glass = glass.quality;
    made.medium_density = drag.medium.overdensity * units::critical_density(scene.units);
    made.medium_particle_mass =
        made.medium_density * scene.box.volume() / static_cast<double>(drag.medium.particles);
    const double energy = units::internal_energy_from_temperature(
        drag.medium.temperature, drag.mean_molecular_weight, scene.eos.gamma);
    Particles medium;
    for (const Field field : stored_fields)
        medium.enable(field);
    const double side = scene.box.size[0];
    for (const Vector3& unit : glass.positions)
        append(medium, {unit[0] * side, unit[1] * side, unit[2] * side}, {0.0, 0.0, 0.0},
               made.medium_particle_mass, energy, 0.0, 0.0);
    return medium;
}

// The file's medium: its positions, velocities, masses and any smoothing lengths, at the
// scene's temperature, as a file clump is, so that the particles have the temperature the
// measurements (sound speed, Mach number) take. The file's own mass-weighted mean temperature
// goes in the record.
Particles medium_from_file(const Scene& scene, const DragInitialConditions& drag,
                           DragSceneReport& made) {
    Particles medium = read_phase(*drag.medium.file, scene, 0.0, "/initial_conditions/medium/file");
    const double energy = units::internal_energy_from_temperature(
        drag.medium.temperature, drag.mean_molecular_weight, scene.eos.gamma);
    double mass = 0.0, mass_times_temperature = 0.0;
    for (std::size_t i = 0; i < medium.size(); ++i) {
        const double m = medium[Field::mass][i];
        double& u = medium[Field::internal_energy][i];
        mass += m;
        mass_times_temperature += m * units::temperature_from_internal_energy(
                                          u, drag.mean_molecular_weight, scene.eos.gamma);
        u = energy;
    }
    made.medium_density = mass / scene.box.volume();
    made.medium_particle_mass = mass / static_cast<double>(medium.size());
    made.medium_file = drag.medium.file->string();
    made.medium_file_temperature = mass_times_temperature / mass;
    return medium;
}

// The clump the scene makes and relaxes, or the file's, placed at its position with its
// velocity and temperature.
Particles placed_clump(const Scene& scene, const DragInitialConditions& drag, DragSceneReport& made,
                       bool show_progress) {
    const Box& box = scene.box;
    const double energy = units::internal_energy_from_temperature(
        drag.clump.temperature, drag.mean_molecular_weight, scene.eos.gamma);
    Particles placed;
    for (const Field field : stored_fields)
        placed.enable(field);
    const Vector3& centre = drag.clump.position;
    if (!drag.clump.file) {
        const RelaxedClump clump =
            make_clump(scene, drag.clump, drag.mean_molecular_weight, show_progress);
        made.clump = clump.report;
        const Particles& cold = clump.particles;
        for (std::size_t i = 0; i < cold.size(); ++i)
            append(placed,
                   {box.wrap(centre[0] + cold[Field::position_x][i], 0),
                    box.wrap(centre[1] + cold[Field::position_y][i], 1),
                    box.wrap(centre[2] + cold[Field::position_z][i], 2)},
                   drag.clump.velocity, cold[Field::mass][i], energy,
                   cold[Field::smoothing_length][i], 1.0);
        return placed;
    }
    const Particles cold =
        read_phase(*drag.clump.file, scene, 1.0, "/initial_conditions/clump/file");
    const Vector3 shift = placement_shift(cold, centre, box);
    const bool has_h = cold.has(Field::smoothing_length);
    for (std::size_t i = 0; i < cold.size(); ++i)
        append(placed,
               {box.wrap(cold[Field::position_x][i] + shift[0], 0),
                box.wrap(cold[Field::position_y][i] + shift[1], 1),
                box.wrap(cold[Field::position_z][i] + shift[2], 2)},
               drag.clump.velocity, cold[Field::mass][i], energy,
               has_h ? cold[Field::smoothing_length][i] : 0.0, 1.0);
    made.clump = measure_placed_clump(placed, centre, box);
    made.clump_file = drag.clump.file->string();
    return placed;
}

} // namespace

Particles assemble_drag_scene(const Scene& scene, DragSceneReport* report, bool show_progress) {
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    const Box& box = scene.box;
    if (!box.periodic || box.size[0] != box.size[1] || box.size[0] != box.size[2])
        throw std::invalid_argument("the drag scene needs a periodic cubic box");

    DragSceneReport made;
    const Particles medium = drag.medium.file ? medium_from_file(scene, drag, made)
                                              : medium_from_glass(scene, drag, made, show_progress);
    const Particles clump = placed_clump(scene, drag, made, show_progress);

    Particles particles;
    for (const Field field : stored_fields)
        particles.enable(field);
    const Vector3& centre = drag.clump.position;
    const bool medium_has_h = medium.has(Field::smoothing_length);
    for (std::size_t i = 0; i < medium.size(); ++i) {
        const Vector3 position{medium[Field::position_x][i], medium[Field::position_y][i],
                               medium[Field::position_z][i]};
        const double distance = std::hypot(box.separation(position[0], centre[0], 0),
                                           box.separation(position[1], centre[1], 1),
                                           box.separation(position[2], centre[2], 2));
        if (distance < made.clump.radius) {
            ++made.removed_medium_particles;
            continue;
        }
        append(particles, position,
               {medium[Field::velocity_x][i], medium[Field::velocity_y][i],
                medium[Field::velocity_z][i]},
               medium[Field::mass][i], medium[Field::internal_energy][i],
               medium_has_h ? medium[Field::smoothing_length][i] : 0.0, 0.0);
    }
    made.medium_particles = static_cast<long>(particles.size());
    for (std::size_t i = 0; i < clump.size(); ++i)
        append(
            particles,
            {clump[Field::position_x][i], clump[Field::position_y][i], clump[Field::position_z][i]},
            {clump[Field::velocity_x][i], clump[Field::velocity_y][i], clump[Field::velocity_z][i]},
            clump[Field::mass][i], clump[Field::internal_energy][i],
            clump[Field::smoothing_length][i], 1.0);
    if (report) *report = made;
    return particles;
}

} // namespace remora
