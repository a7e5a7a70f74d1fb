#pragma once
// One field list per scene section, written once: fields(section, visit) calls visit(key, member)
// for every key of the section in the scene document. from_json and to_json (scene.cpp) walk the
// same lists, so no key can be read under one name and written under another, nor read and never
// written; a new scene field is a member with its default in scene.hpp and one line here. A
// member that is a section itself is a sub-object; a std::optional member is read when present
// and written when set.
#include "remora/spec/scene.hpp"

#include <concepts>
#include <type_traits>

namespace remora {

// Self is the section or the const section: one list serves the reader and the writer.
template <class Self, class Section>
concept section_of = std::same_as<std::remove_const_t<Self>, Section>;

template <section_of<Box> Self, class Visit> void fields(Self& box, Visit&& visit) {
    visit("size", box.size);
    visit("periodic", box.periodic);
}

template <section_of<EosConfig> Self, class Visit> void fields(Self& eos, Visit&& visit) {
    visit("gamma", eos.gamma);
}

template <section_of<ConductionConfig> Self, class Visit>
void fields(Self& conduction, Visit&& visit) {
    visit("type", conduction.type);
    visit("alpha", conduction.alpha);
}

template <section_of<DecouplingConfig> Self, class Visit>
void fields(Self& decoupling, Visit&& visit) {
    visit("type", decoupling.type);
    visit("hot_temperature", decoupling.hot_temperature);
    visit("cold_temperature", decoupling.cold_temperature);
}

template <section_of<SphConfig> Self, class Visit> void fields(Self& sph, Visit&& visit) {
    visit("neighbours", sph.neighbours);
    visit("h_min", sph.h_min);
    visit("h_tolerance", sph.h_tolerance);
    visit("h_max_iterations", sph.h_max_iterations);
    visit("neighbour_skin", sph.neighbour_skin);
    visit("cell_size", sph.cell_size);
    visit("density_form", sph.density_form);
    visit("symmetrisation", sph.symmetrisation);
    visit("force_form", sph.force_form);
    visit("grad_h", sph.grad_h);
    visit("smoothing_length_rule", sph.smoothing_length_rule);
    visit("formulation", sph.formulation);
    visit("conduction", sph.conduction);
    visit("decoupling", sph.decoupling);
}

template <section_of<AlphaEvolutionConfig> Self, class Visit>
void fields(Self& alpha_evolution, Visit&& visit) {
    visit("type", alpha_evolution.type);
    visit("minimum", alpha_evolution.minimum);
    visit("decay", alpha_evolution.decay);
}

template <section_of<ViscosityConfig> Self, class Visit>
void fields(Self& viscosity, Visit&& visit) {
    visit("type", viscosity.type);
    visit("alpha_evolution", viscosity.alpha_evolution);
    visit("alpha", viscosity.alpha);
    visit("beta", viscosity.beta);
    visit("eta2", viscosity.eta2);
    visit("balsara", viscosity.balsara);
}

// integrator.time_steps: a sub-object in the scene, three members of IntegratorConfig here.
template <class Integrator> struct TimeStepsView { Integrator& integrator; };
// A deduction guide, for Clang 14 (the fuzz build), which deduces no aggregate's arguments.
template <class Integrator> TimeStepsView(Integrator&) -> TimeStepsView<Integrator>;

template <class Integrator, class Visit>
void fields(const TimeStepsView<Integrator>& steps, Visit&& visit) {
    visit("type", steps.integrator.time_stepping);
    visit("max_bin", steps.integrator.max_bin);
    visit("neighbour_bins", steps.integrator.neighbour_bins);
}

template <section_of<IntegratorConfig> Self, class Visit>
void fields(Self& integrator, Visit&& visit) {
    visit("t_end", integrator.t_end);
    visit("max_steps", integrator.max_steps);
    visit("courant", integrator.courant);
    visit("acceleration_factor", integrator.acceleration_factor);
    visit("energy_factor", integrator.energy_factor);
    visit("dt_min", integrator.dt_min);
    visit("time_steps", TimeStepsView{integrator});
}

template <section_of<GravityConfig> Self, class Visit> void fields(Self& gravity, Visit&& visit) {
    visit("type", gravity.type);
    visit("softening", gravity.softening);
    visit("law", gravity.law);
    visit("repulsion_a", gravity.repulsion_a);
    visit("repulsion_n", gravity.repulsion_n);
    visit("repulsion_scale", gravity.repulsion_scale);
    visit("mesh", gravity.mesh);
}

template <section_of<DragMeasurementConfig> Self, class Visit>
void fields(Self& measurement, Visit&& visit) {
    visit("transient", measurement.transient);
    visit("early_duration", measurement.early_duration);
    visit("local_window", measurement.local_window);
    visit("remora_radius", measurement.remora_radius);
    visit("remora_speed_fraction", measurement.remora_speed_fraction);
}

template <section_of<ShockTubeState> Self, class Visit> void fields(Self& state, Visit&& visit) {
    visit("density", state.density);
    visit("pressure", state.pressure);
}

template <section_of<ShockTubeConfig> Self, class Visit> void fields(Self& tube, Visit&& visit) {
    visit("interface", tube.interface);
    visit("window", tube.window);
    visit("left", tube.left);
    visit("right", tube.right);
}

// measurement: the drag measurements and, in the same sub-object, Scene::shock_tube.
template <class Drag, class ShockTube> struct MeasurementView {
    Drag& drag;
    ShockTube& shock_tube;
};
// Its deduction guide, for Clang 14 as TimeStepsView's.
template <class Drag, class ShockTube>
MeasurementView(Drag&, ShockTube&) -> MeasurementView<Drag, ShockTube>;

template <class Drag, class ShockTube, class Visit>
void fields(const MeasurementView<Drag, ShockTube>& measurement, Visit&& visit) {
    fields(measurement.drag, visit);
    visit("shock_tube", measurement.shock_tube);
}

template <section_of<OutputConfig> Self, class Visit> void fields(Self& output, Visit&& visit) {
    visit("snapshot_times", output.snapshot_times);
    visit("final_snapshot", output.final_snapshot);
}

template <section_of<BoxShape> Self, class Visit> void fields(Self& box, Visit&& visit) {
    visit("min", box.min);
    visit("max", box.max);
}

template <section_of<SphereShape> Self, class Visit> void fields(Self& sphere, Visit&& visit) {
    visit("centre", sphere.centre);
    visit("radius", sphere.radius);
}

template <section_of<RadialVelocity> Self, class Visit> void fields(Self& velocity, Visit&& visit) {
    visit("centre", velocity.centre);
    visit("speed", velocity.speed);
}

template <section_of<Region> Self, class Visit> void fields(Self& region, Visit&& visit) {
    visit("shape", region.shape);
    visit("arrangement", region.arrangement);
    visit("density", region.density);
    visit("pressure", region.pressure);
    visit("internal_energy", region.internal_energy);
    visit("velocity", region.velocity);
}

template <section_of<PointEnergy> Self, class Visit> void fields(Self& point, Visit&& visit) {
    visit("energy", point.energy);
    visit("centre", point.centre);
    visit("radius", point.radius);
}

template <section_of<RegionsInitialConditions> Self, class Visit>
void fields(Self& regions, Visit&& visit) {
    visit("particle_mass", regions.particle_mass);
    visit("regions", regions.regions);
    visit("point_energy", regions.point_energy);
}

template <section_of<FileInitialConditions> Self, class Visit>
void fields(Self& from_file, Visit&& visit) {
    visit("file", from_file.file);
}

template <section_of<GlassConfig> Self, class Visit> void fields(Self& glass, Visit&& visit) {
    visit("seed", glass.seed);
    visit("density_scatter", glass.density_scatter);
    visit("max_steps", glass.max_steps);
}

template <section_of<MediumConfig> Self, class Visit> void fields(Self& medium, Visit&& visit) {
    visit("file", medium.file);
    visit("particles", medium.particles);
    visit("overdensity", medium.overdensity);
    visit("temperature", medium.temperature);
    visit("glass", medium.glass);
}

template <section_of<ClumpConfig> Self, class Visit> void fields(Self& clump, Visit&& visit) {
    visit("file", clump.file);
    visit("particles", clump.particles);
    visit("particle_mass", clump.particle_mass);
    visit("temperature", clump.temperature);
    visit("initial_radius", clump.initial_radius);
    visit("position", clump.position);
    visit("velocity", clump.velocity);
    visit("seed", clump.seed);
    visit("relaxation_time", clump.relaxation_time);
    visit("preparation", clump.preparation);
    visit("cooling_below", clump.cooling_below);
    visit("profile", clump.profile);
}

template <section_of<DragInitialConditions> Self, class Visit>
void fields(Self& drag, Visit&& visit) {
    visit("mean_molecular_weight", drag.mean_molecular_weight);
    visit("medium", drag.medium);
    visit("clump", drag.clump);
}

// Scene::source names the file in messages and is not part of the scene.
template <section_of<Scene> Self, class Visit> void fields(Self& scene, Visit&& visit) {
    visit("name", scene.name);
    visit("description", scene.description);
    visit("units", scene.units);
    visit("seed", scene.seed);
    visit("box", scene.box);
    visit("eos", scene.eos);
    visit("sph", scene.sph);
    visit("viscosity", scene.viscosity);
    visit("integrator", scene.integrator);
    visit("gravity", scene.gravity);
    visit("clump_mode", scene.clump_mode);
    visit("collisionless_clump", scene.collisionless_clump);
    visit("measurement", MeasurementView{scene.measurement, scene.shock_tube});
    visit("initial_conditions", scene.initial_conditions);
    visit("output", scene.output);
}

} // namespace remora
