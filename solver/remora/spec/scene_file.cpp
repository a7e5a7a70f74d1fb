#include "remora/spec/scene_file.hpp"

#include "remora/spec/schema.hpp"

#include <cmath>
#include <string>

namespace remora {

namespace {

[[noreturn]] void reject(const std::string& source, const std::string& pointer,
                         const std::string& reason) {
    throw SpecError(source + ": at " + pointer + ": " + reason);
}

void check_region_inside_box(const Region& region, const Box& box, const std::string& source,
                             const std::string& pointer) {
    const auto* shape = std::get_if<BoxShape>(&region.shape);
    if (!shape) return;
    for (int axis = 0; axis < 3; ++axis) {
        if (shape->min[axis] >= shape->max[axis])
            reject(source, pointer + "/shape", "min must be below max on every axis");
        if (box.periodic && (shape->min[axis] < 0.0 || shape->max[axis] > box.size[axis]))
            reject(source, pointer + "/shape", "the region must lie inside the periodic box");
    }
}

// Combinations the formulations are not derived for.
void check_scheme(const Scene& scene, const std::string& source) {
    const SphConfig& sph = scene.sph;
    if (sph.grad_h) {
        // The grad-h factors follow from a Lagrangian with one h per particle: the split form,
        // the gather density and forces on rho.
        if (sph.force_form != ForceForm::split)
            reject(source, "/sph/grad_h", "grad-h terms need force_form split");
        if (sph.density_form != DensityForm::gather)
            reject(source, "/sph/grad_h", "grad-h terms need density_form gather");
        if (sph.formulation != Formulation::density_energy)
            reject(source, "/sph/grad_h", "grad-h terms need formulation density_energy");
        // f_i differentiates the h rule; the neighbour count's h jumps as neighbours cross 2h.
        if (sph.smoothing_length_rule == SmoothingLengthRule::neighbour_count)
            reject(source, "/sph/grad_h",
                   "grad-h terms need a differentiable /sph/smoothing_length_rule "
                   "(weighted_count or mass), not neighbour_count");
    }
    if (sph.smoothing_length_rule == SmoothingLengthRule::neighbour_count &&
        sph.neighbours != std::floor(sph.neighbours))
        reject(source, "/sph/neighbours",
               "smoothing_length_rule neighbour_count counts whole neighbours: N_SPH = " +
                   std::to_string(sph.neighbours) + " is not a whole number");
    if (sph.decoupling.type != DecouplingType::none) {
        if (!std::holds_alternative<DragInitialConditions>(scene.initial_conditions))
            reject(source, "/sph/decoupling",
                   "phase decoupling needs a drag scene (its temperatures need the mean "
                   "molecular weight)");
        if (!(sph.decoupling.cold_temperature < sph.decoupling.hot_temperature))
            reject(source, "/sph/decoupling/cold_temperature",
                   "cold_temperature must lie below hot_temperature");
    }
    const AlphaEvolutionConfig& alpha = scene.viscosity.alpha_evolution;
    if (alpha.type == AlphaEvolution::cullen_dehnen && !(scene.viscosity.alpha > 0.0))
        reject(source, "/viscosity/alpha",
               "a time-dependent alpha needs viscosity.alpha above 0 (its maximum)");
    if (alpha.type == AlphaEvolution::cullen_dehnen && alpha.minimum > scene.viscosity.alpha)
        reject(source, "/viscosity/alpha_evolution/minimum",
               "the minimum alpha must not exceed viscosity.alpha, its maximum");
}

// A diffuse_core clump is a clump remora relaxes, spread and then held by the Eq. 14 law among
// the clump's particles (ic/clump.hpp).
void check_clump_profile(const Scene& scene, const std::string& source) {
    const auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions);
    if (!drag || drag->clump.profile != ClumpProfile::diffuse_core) return;
    const std::string why = "clump.profile diffuse_core ";
    if (drag->clump.file)
        reject(source, "/initial_conditions/clump/profile",
               why + "spreads the core of the clump remora relaxes; a clump from clump.file is "
                     "taken as it is (export a diffuse_core scene to have its clump as a file)");
    if (drag->clump.particles < 2)
        reject(source, "/initial_conditions/clump/particles",
               why + "needs at least two particles to spread");
    if (scene.gravity.type != GravityType::clump)
        reject(source, "/gravity/type",
               why + "needs gravity type clump: the Eq. 14 law that holds the spread core acts "
                     "among the clump's particles, and periodic gravity has the spline law only");
    if (scene.gravity.law != SofteningLaw::repulsive)
        reject(source, "/gravity/law",
               why + "needs law repulsive (Eq. 14): the spline law pulls the spread core back "
                     "in (below the compact clump's half-mass radius within 1 Gyr)");
}

} // namespace

void require_valid_scene(const nlohmann::json& document, const std::string& source) {
    // Renamed values, refused with their new names rather than a bare enum violation.
    const auto rule = nlohmann::json::json_pointer("/sph/smoothing_length_rule");
    if (document.is_object() && document.contains(rule) && document.at(rule) == "count")
        reject(source, rule.to_string(),
               "the rule \"count\" is now called \"weighted_count\" (the kernel-weighted "
               "count); the study's rule, exactly N_SPH neighbours within 2h, is "
               "\"neighbour_count\"");
    require_valid(document, "scene", source);
}

void check_scene(const Scene& scene, const std::string& source) {
    if (scene.integrator.t_end)
        for (std::size_t i = 0; i < scene.output.snapshot_times.size(); ++i)
            if (scene.output.snapshot_times[i] > *scene.integrator.t_end)
                reject(source, "/output/snapshot_times/" + std::to_string(i),
                       "snapshot time lies after integrator.t_end");
    // Individual steps kick each particle when its own step ends: the constant-velocity
    // forcing needs the whole clump kicked together, and the PM mesh would be recomputed
    // for all particles at every sub-step.
    if (scene.integrator.time_stepping == TimeStepping::individual) {
        if (scene.clump_mode == ClumpMode::constant_velocity)
            reject(source, "/integrator/time_steps",
                   "individual time steps need clump_mode free (the constant-velocity forcing "
                   "kicks the whole clump at once)");
        if (scene.gravity.type == GravityType::periodic)
            reject(source, "/integrator/time_steps",
                   "individual time steps need gravity type none or clump, not periodic");
    }
    check_scheme(scene, source);
    check_clump_profile(scene, source);
    if (const auto* regions = std::get_if<RegionsInitialConditions>(&scene.initial_conditions))
        for (std::size_t i = 0; i < regions->regions.size(); ++i)
            check_region_inside_box(regions->regions[i], scene.box, source,
                                    "/initial_conditions/regions/" + std::to_string(i));
}

Scene load_scene(const std::filesystem::path& file) {
    const nlohmann::json document = read_json_file(file, "scene");
    require_valid_scene(document, file.string());
    Scene scene = document.get<Scene>();
    scene.source = file.string();
    // Files the scene names are relative to the scene file's directory.
    const std::filesystem::path directory = std::filesystem::absolute(file).parent_path();
    auto resolve = [&](std::filesystem::path& named) {
        if (named.is_relative()) named = directory / named;
    };
    if (auto* from_file = std::get_if<FileInitialConditions>(&scene.initial_conditions))
        resolve(from_file->file);
    if (auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions)) {
        if (drag->medium.file) resolve(*drag->medium.file);
        if (drag->clump.file) resolve(*drag->clump.file);
    }
    check_scene(scene, file.string());
    return scene;
}

} // namespace remora
