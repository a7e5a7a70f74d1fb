#include "remora/ic/phase_file.hpp"

#include "remora/io/initial_conditions_file.hpp"
#include "remora/spec/schema.hpp"
#include "remora/spec/units.hpp"

#include <stdexcept>

namespace remora {

Particles read_phase(const std::filesystem::path& file, const Scene& scene, double phase,
                     const char* pointer) {
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    InitialConditionsReading reading;
    reading.internal_units = units::snapshot_units(scene.units);
    reading.energy_from_temperature = [&](double temperature) {
        return units::internal_energy_from_temperature(temperature, drag.mean_molecular_weight,
                                                       scene.eos.gamma);
    };
    // Only the medium must fill the box; a clump's own coordinates may lie anywhere.
    const Box box{scene.box.size, phase == 0.0 && scene.box.periodic};
    Particles particles;
    try {
        particles = read_initial_conditions(file, box, reading);
    } catch (const std::runtime_error& error) {
        throw SpecError(scene.source + ": at " + pointer + ": " + error.what());
    }
    if (!particles.has(Field::phase)) return particles;
    Particles selected;
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z,
                              Field::velocity_x, Field::velocity_y, Field::velocity_z, Field::mass,
                              Field::internal_energy, Field::smoothing_length})
        if (particles.has(field)) selected.enable(field);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles[Field::phase][i] != phase) continue;
        const std::size_t slot = selected.append(particles.ids()[i]);
        for (std::size_t f = 0; f < field_count; ++f) {
            const auto field = static_cast<Field>(f);
            if (selected.has(field)) selected[field][slot] = particles[field][i];
        }
    }
    if (selected.size() == 0)
        throw SpecError(scene.source + ": at " + pointer + ": " + file.string() +
                        ": PartType0/Phase marks no particle as " +
                        (phase == 0.0 ? "medium (phase 0)" : "clump (phase 1)"));
    return selected;
}

} // namespace remora
