#include "remora/spec/units.hpp"

#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace remora::units {

namespace {

// Factors from the astro spec units to internal units.
constexpr double mass_factor = 1.0 / internal_mass_msun; // Msun -> 1e10 Msun
constexpr double time_factor = 1.0 / internal_time_gyr;  // Gyr -> Mpc / (km/s)
constexpr double speed_squared_cgs = centimetres_per_km * centimetres_per_km;
constexpr double kpc_per_mpc = 1e3;

void scale_times(Scene& scene, double factor) {
    auto& integrator = scene.integrator;
    if (integrator.t_end) *integrator.t_end *= factor;
    integrator.dt_min *= factor;
    for (double& t : scene.output.snapshot_times)
        t *= factor;
    if (auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions))
        drag->clump.relaxation_time *= factor;
    for (double* t : {&scene.measurement.transient, &scene.measurement.early_duration,
                      &scene.measurement.local_window})
        *t *= factor;
}

} // namespace

double gravitational_constant(UnitSystemName system) {
    if (system == UnitSystemName::code) return 1.0;
    // G [cm^3 g^-1 s^-2] * (1e10 Msun in g) / (Mpc in cm) / (km/s in cm/s)^2
    return gravitational_constant_cgs * internal_mass_msun * grams_per_msun / centimetres_per_mpc /
           speed_squared_cgs;
}

double critical_density(UnitSystemName system) {
    const double hubble = system == UnitSystemName::astro ? hubble_100_km_s_mpc : 1.0;
    return 3.0 * hubble * hubble / (8.0 * std::numbers::pi * gravitational_constant(system));
}

double internal_energy_from_temperature(double temperature, double mean_molecular_weight,
                                        double gamma) {
    return boltzmann_cgs * temperature / ((gamma - 1.0) * mean_molecular_weight * proton_mass_cgs) /
           speed_squared_cgs;
}

double temperature_from_internal_energy(double internal_energy, double mean_molecular_weight,
                                        double gamma) {
    return internal_energy * speed_squared_cgs * (gamma - 1.0) * mean_molecular_weight *
           proton_mass_cgs / boltzmann_cgs;
}

UnitSystem snapshot_units(UnitSystemName system) {
    if (system == UnitSystemName::code) return UnitSystem{};
    UnitSystem cgs;
    cgs.length_cgs = centimetres_per_mpc;
    cgs.mass_cgs = internal_mass_msun * grams_per_msun;
    cgs.time_cgs = internal_time_s;
    return cgs;
}

SnapshotScaling snapshot_scaling(const UnitSystem& data) {
    if (data.length_cgs == 1 && data.mass_cgs == 1 && data.time_cgs == 1) return {data};
    UnitSystem file = data;
    file.length_cgs = centimetres_per_mpc / kpc_per_mpc;
    file.mass_cgs = internal_mass_msun * grams_per_msun;
    file.time_cgs = file.length_cgs / centimetres_per_km;
    const double velocity_cgs = data.length_cgs / data.time_cgs;
    if (data.mass_cgs != file.mass_cgs || velocity_cgs != centimetres_per_km) {
        char given[96];
        std::snprintf(given, sizeof given, "%.17g g and %.17g cm/s", data.mass_cgs, velocity_cgs);
        throw std::invalid_argument(
            std::string("a snapshot's mass and velocity units must be 1e10 Msun and km/s, not ") +
            given);
    }
    // The data's length unit in Mpc times kpc per Mpc, exactly 1000 for the solver's Mpc, for
    // which data.length_cgs / file.length_cgs rounds to 999.9999999999999.
    const double length = data.length_cgs / centimetres_per_mpc * kpc_per_mpc;
    return {file, length, length, 1.0 / (length * length * length)};
}

Scene to_internal_units(const Scene& scene) {
    Scene internal = scene;
    if (scene.units == UnitSystemName::code) return internal;
    // Lengths (Mpc) and velocities (km/s) are already internal; masses and times are not.
    scale_times(internal, time_factor);
    if (auto* drag = std::get_if<DragInitialConditions>(&internal.initial_conditions))
        drag->clump.particle_mass *= mass_factor;
    return internal;
}

} // namespace remora::units
