#include "remora/sph/thermal_floor.hpp"

#include "remora/spec/units.hpp"

namespace remora {

std::optional<TemperatureFloor> TemperatureFloor::create(const Scene& scene) {
    const auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions);
    if (!drag || drag->clump.preparation != ClumpPreparation::temperature_floor)
        return std::nullopt;
    const double mu = drag->mean_molecular_weight, gamma = scene.eos.gamma;
    return TemperatureFloor(
        units::internal_energy_from_temperature(drag->clump.temperature, mu, gamma),
        units::internal_energy_from_temperature(drag->clump.cooling_below, mu, gamma));
}

void TemperatureFloor::apply(Particles& particles, const ActiveSet& active) const {
    double* u = particles.data(Field::internal_energy);
    for (std::size_t n = 0; n < active.size(); ++n)
        if (u[active[n]] < ceiling_energy_) u[active[n]] = floor_energy_;
}

} // namespace remora
