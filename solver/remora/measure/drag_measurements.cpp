#include "remora/measure/drag_measurements.hpp"

#include "remora/measure/drag_summary.hpp"
#include "remora/spec/ideal_gas.hpp"
#include "remora/spec/units.hpp"

#include <algorithm>

namespace remora::measure {

namespace {
// 2.5 kpc shells resolve a remora shell ~10 kpc wide (issue 3); 0.5 Mpc spans 2 h_hot.
constexpr double radial_shell_width = 0.0025;
constexpr double radial_max_radius = 0.5;
} // namespace

DragMeasurements::DragMeasurements(const Scene& scene, const Simulation& simulation,
                                   const std::filesystem::path& directory)
    : scene_(scene), directory_(directory) {
    const Particles& particles = simulation.particles();
    if (!particles.has(Field::phase)) return;
    const auto& ids = particles.ids();
    series_.emplace(directory / "clump.csv", OutputUnits(scene.units));
    remoras_.emplace(
        *std::max_element(ids.begin(), ids.end()),
        remora_rules({scene.measurement.remora_radius, scene.measurement.remora_speed_fraction}),
        scene.measurement.transient, OutputUnits(scene.units));
    radial_.emplace(radial_shell_width, radial_max_radius);
    record(sample_clump(particles, scene.box, 0.0, {}));
}

void DragMeasurements::after_step(const Simulation& simulation, double dt) {
    if (!active()) return;
    const Particles& particles = simulation.particles();
    ClumpSample sample =
        sample_clump(particles, scene_.box, simulation.time(), simulation.forcing_force());
    sample.remoras = remoras_->update(particles, scene_.box, sample, dt);
    if (sample.time >= scene_.measurement.transient)
        radial_->accumulate(particles, scene_.box, sample);
    record(sample);
}

nlohmann::json DragMeasurements::finish(double gas_density) {
    series_->close();
    radial_->write_csv(directory_ / "radial.csv", OutputUnits(scene_.units));
    const auto& drag = std::get<DragInitialConditions>(scene_.initial_conditions);
    const double hot_energy = units::internal_energy_from_temperature(
        drag.medium.temperature, drag.mean_molecular_weight, scene_.eos.gamma);
    remoras_->write_path_csv(directory_ / "remora_path.csv");
    nlohmann::json record = summarise_drag(samples_, scene_, gas_density,
                                           ideal_gas_sound_speed(scene_.eos.gamma, hot_energy));
    record["remoras"] = remoras_->summary();
    return record;
}

void DragMeasurements::record(const ClumpSample& sample) {
    series_->write(sample);
    samples_.push_back(sample);
}

} // namespace remora::measure
