#include "remora/spec/output_units.hpp"

#include "remora/spec/units.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <utility>

namespace remora {

namespace {

struct Unit {
    double factor;
    std::string_view name;
    std::string_view column_suffix;
};

// The astro system's output units, from the internal Mpc, 1e10 Msun, km/s (time unit
// 1 Mpc / (km/s) = 977.8 Gyr).
Unit astro_unit(Quantity quantity) {
    using namespace units;
    const double mass_g = internal_mass_msun * grams_per_msun;
    switch (quantity) {
    case Quantity::time:
        return {internal_time_gyr, "Gyr", "gyr"};
    case Quantity::length:
        return {1.0, "Mpc", "mpc"};
    case Quantity::velocity:
        return {1.0, "km/s", "km_s"};
    case Quantity::mass:
        return {internal_mass_msun, "Msun", "msun"};
    case Quantity::density:
        return {internal_mass_msun, "Msun/Mpc^3", "msun_mpc3"};
    case Quantity::momentum:
        return {internal_mass_msun, "Msun km/s", "msun_km_s"};
    case Quantity::energy:
        return {mass_g * centimetres_per_km * centimetres_per_km, "erg", "erg"};
    case Quantity::force:
        return {mass_g * centimetres_per_km / internal_time_s, "dyn", "dyn"};
    }
    return {1.0, "code", "code"};
}

Unit unit_of(UnitSystemName system, Quantity quantity) {
    if (system == UnitSystemName::code) return {1.0, "code", "code"};
    return astro_unit(quantity);
}

// Every dimensional number of a result record (app/run.cpp, measure/drag_summary.cpp, ic/drag_scene.cpp),
// by JSON pointer. Fields absent from a record (a free clump has no force) are skipped.
constexpr std::array<std::pair<std::string_view, Quantity>, 31> result_fields{{
    {"/time", Quantity::time},
    {"/conservation/energy_initial", Quantity::energy},
    {"/conservation/energy_final", Quantity::energy},
    {"/conservation/momentum_initial", Quantity::momentum},
    {"/conservation/momentum_final", Quantity::momentum},
    {"/drag/initial_speed", Quantity::velocity},
    {"/drag/gas_density", Quantity::density},
    {"/drag/clump_mass", Quantity::mass},
    {"/drag/h_clump", Quantity::length},
    {"/drag/h_hot", Quantity::length},
    {"/drag/h_ij", Quantity::length},
    {"/drag/r_eff", Quantity::length},
    {"/drag/early_radius", Quantity::length},
    {"/drag/local_radius_median", Quantity::length},
    {"/drag/clump_half_mass_radius", Quantity::length},
    {"/drag/clump_outer_radius", Quantity::length},
    {"/drag/force/mean", Quantity::force},
    {"/drag/force/standard_error", Quantity::force},
    {"/drag/fit/t_start", Quantity::time},
    {"/drag/fit/t_end", Quantity::time},
    {"/drag/fit/t_half", Quantity::time},
    {"/drag/fit/v0", Quantity::velocity},
    {"/drag/fit/r_eff", Quantity::length},
    {"/drag/remoras/path/longest_trap", Quantity::time},
    {"/initial_conditions/medium_particle_mass", Quantity::mass},
    {"/initial_conditions/medium_density", Quantity::density},
    {"/initial_conditions/clump/radius", Quantity::length},
    {"/initial_conditions/clump/half_mass_radius", Quantity::length},
    {"/initial_conditions/clump/mean_smoothing_length", Quantity::length},
    {"/initial_conditions/clump/central_density", Quantity::density},
    {"/initial_conditions/clump/diffuse_core/compact_half_mass_radius", Quantity::length},
}};

void scale(nlohmann::json& value, double factor) {
    if (value.is_number()) value = value.get<double>() * factor;
    if (value.is_array())
        for (auto& element : value)
            scale(element, factor);
}

} // namespace

double OutputUnits::factor(Quantity quantity) const {
    return unit_of(system_, quantity).factor;
}

std::string_view OutputUnits::name(Quantity quantity) const {
    return unit_of(system_, quantity).name;
}

std::string OutputUnits::column(std::string_view base, Quantity quantity) const {
    std::string column(base);
    column += '_';
    column += unit_of(system_, quantity).column_suffix;
    return column;
}

void express_in_output_units(nlohmann::json& record, const OutputUnits& units) {
    nlohmann::json& recorded = record["units"];
    recorded = nlohmann::json::object();
    for (const auto& [pointer, quantity] : result_fields) {
        const nlohmann::json::json_pointer at{std::string(pointer)};
        if (!record.contains(at)) continue;
        scale(record[at], units.factor(quantity));
        recorded[std::string(pointer)] = units.name(quantity);
    }
}

} // namespace remora
