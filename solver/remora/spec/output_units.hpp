#pragma once
// The units of everything a run writes for its user: CSV columns, result.json and, through
// them, the campaign database. An astro scene's outputs are in the units its scene is written
// in (Gyr, Mpc, km/s, Msun, K), with force and energy in cgs (dyn, erg) since the scene names
// no unit for them; a code-unit scene's are dimensionless ("code"). The solver computes in its
// internal system (remora/units.hpp) and converts only here, on the way out.
#include "remora/spec/scene.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

namespace remora {

enum class Quantity { time, length, velocity, mass, density, momentum, energy, force };

class OutputUnits {
public:
    explicit OutputUnits(UnitSystemName system) : system_(system) {}

    // Multiplies an internal value into the output unit.
    double factor(Quantity quantity) const;
    // "Gyr", "Msun/Mpc^3", ...; "code" for a code-unit scene.
    std::string_view name(Quantity quantity) const;
    // A CSV column: the base name and the unit, as in time_gyr or forcing_fx_dyn.
    std::string column(std::string_view base, Quantity quantity) const;

private:
    UnitSystemName system_;
};

// Converts every dimensional number of a result record from internal units into the output
// units and records each one's unit under "units", keyed by its JSON pointer. The list of
// those fields is in output_units.cpp, the one place that says which field has which unit.
void express_in_output_units(nlohmann::json& record, const OutputUnits& units);

} // namespace remora
