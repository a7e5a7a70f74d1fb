#include "support/scheme_variants.hpp"

namespace remora::testing {

const std::vector<SchemeVariant>& single_phase_variants() {
    static const std::vector<SchemeVariant> variants = {
        {"split_grad_h",
         [](Scene& scene) {
             scene.sph.force_form = ForceForm::split;
             scene.sph.grad_h = true;
             // Grad-h factors differentiate the h rule: a smooth one (scene_file.cpp).
             scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count;
         }},
        {"signal_velocity_balsara",
         [](Scene& scene) {
             scene.viscosity.type = ViscosityType::signal_velocity;
             scene.viscosity.balsara = true;
         }},
        {"cullen_dehnen",
         [](Scene& scene) {
             scene.viscosity.alpha_evolution.type = AlphaEvolution::cullen_dehnen;
         }},
        {"pressure_energy",
         [](Scene& scene) { scene.sph.formulation = Formulation::pressure_energy; }},
        {"conduction", [](Scene& scene) { scene.sph.conduction.type = ConductionType::price2008; }},
    };
    return variants;
}

std::string variant_name(const SchemeVariant& variant) {
    return variant.name;
}

void PrintTo(const SchemeVariant& variant, std::ostream* out) {
    *out << variant.name;
}

} // namespace remora::testing
