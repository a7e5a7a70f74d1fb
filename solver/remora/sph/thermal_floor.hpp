#pragma once
// The clump's temperature floor (clump.preparation = temperature_floor): after each step, gas
// colder than cooling_below is reset to the clump's temperature, a stand-in for the radiative
// cooling of the study's code, which holds dense gas near 1e4 K. The hot medium never reaches
// cooling_below, so only the clump's gas feels it. A module the scene switches on.
#include "remora/core/active_set.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <optional>

namespace remora {

class TemperatureFloor {
public:
    // The floor a drag scene asks for, or none.
    static std::optional<TemperatureFloor> create(const Scene& scene);

    TemperatureFloor(double floor_energy, double ceiling_energy)
        : floor_energy_(floor_energy), ceiling_energy_(ceiling_energy) {}

    // Resets the active particles' internal energy where it lies below the ceiling.
    void apply(Particles& particles, const ActiveSet& active) const;

private:
    double floor_energy_, ceiling_energy_;
};

} // namespace remora
