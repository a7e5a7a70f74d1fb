#pragma once
// Units, in one place. Scenes are written in one of two systems:
//   "code":  everything dimensionless (Sod, Sedov, Noh);
//   "astro": lengths in Mpc, masses in Msun, velocities in km/s, times in Gyr, temperatures
//            in K, with h100 = 1 throughout as in the study.
// Internally an astro scene runs in Mpc, 1e10 Msun and km/s, so that the time unit is
// 1 Mpc / (km/s) = 977.8 Gyr and G = 43.0. to_internal_units() converts a scene once, after
// its resolved spec (in the user's units) has been written. Snapshots and exports of astro
// scenes are in GADGET's default system, kpc, 1e10 Msun and km/s (snapshot_scaling).
#include "remora/spec/scene.hpp"
#include "remora/spec/unit_system.hpp"

namespace remora::units {

inline constexpr double centimetres_per_mpc = 3.0856775814913673e24;
inline constexpr double grams_per_msun = 1.98847e33;
inline constexpr double seconds_per_gyr = 3.15576e16;
inline constexpr double centimetres_per_km = 1e5;
inline constexpr double gravitational_constant_cgs = 6.6743e-8;
inline constexpr double boltzmann_cgs = 1.380649e-16;
inline constexpr double proton_mass_cgs = 1.67262192e-24;
inline constexpr double hubble_100_km_s_mpc = 100.0; // H0 = 100 h km/s/Mpc with h = 1

// The internal astro system.
inline constexpr double internal_mass_msun = 1e10;
inline constexpr double internal_time_s = centimetres_per_mpc / centimetres_per_km;
inline constexpr double internal_time_gyr = internal_time_s / seconds_per_gyr;

// G in internal astro units: Mpc (km/s)^2 / (1e10 Msun).
double gravitational_constant(UnitSystemName system);

// The critical density 3 H0^2 / (8 pi G), internal units.
double critical_density(UnitSystemName system);

// u = k T / ((gamma - 1) mu m_p), internal units ((km/s)^2).
double internal_energy_from_temperature(double temperature, double mean_molecular_weight,
                                        double gamma);
double temperature_from_internal_energy(double internal_energy, double mean_molecular_weight,
                                        double gamma);

// The cgs value of each of the solver's units for `system` (every one 1 for "code"): what the
// numbers handed to write_snapshot are in, and what read_initial_conditions converts a file into.
UnitSystem snapshot_units(UnitSystemName system);

// How write_snapshot stores numbers given in `data` units. Dimensionless data (length, mass and
// time units 1) are stored as they are. Dimensional data are stored in GADGET's default unit
// system: kpc, 1e10 Msun and km/s, so times in kpc / (km/s), specific energies in (km/s)^2 and
// densities in 1e10 Msun / kpc^3. GADGET readers told no units (yt's GADGET front end, GADGET
// itself) assume that system, and the Units group states it for readers that look. The data's
// masses and velocities must already be in 1e10 Msun and km/s, as the solver's astro units are:
// only lengths change, and with them times and densities, so that the extra fields (specific
// energies, temperatures, labels) are stored as given.
struct SnapshotScaling {
    UnitSystem file; // the units of the file's numbers, which its Units group states
    // File number per data number.
    double length = 1.0;
    double time = 1.0;
    double density = 1.0;
};
// Throws std::invalid_argument for dimensional data in other mass or velocity units.
SnapshotScaling snapshot_scaling(const UnitSystem& data);

// The scene with every dimensional field in internal units. Identity for "code".
Scene to_internal_units(const Scene& scene);

} // namespace remora::units
