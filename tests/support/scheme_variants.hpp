#pragma once
// The scheme switches of issue 10 as named scene changes, so that the Sod, Sedov and momentum
// tests run each formulation through the same checks as the study's scheme.
#include "remora/spec/scene.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace remora::testing {

struct SchemeVariant {
    std::string name;
    void (*apply)(Scene&);
};

// Each formulation that changes a single-phase flow: split force form with grad-h terms,
// signal-velocity viscosity with the Balsara switch, a Cullen-Dehnen alpha, pressure-energy
// SPH and Price's conduction. (The mass-weighted h rule equals the count rule where masses are
// equal, as in the Sod and Sedov scenes; the phase decoupling needs two phases.)
const std::vector<SchemeVariant>& single_phase_variants();

// gtest's name for a variant parameter, and how it prints one.
std::string variant_name(const SchemeVariant& variant);
void PrintTo(const SchemeVariant& variant, std::ostream* out);

} // namespace remora::testing
