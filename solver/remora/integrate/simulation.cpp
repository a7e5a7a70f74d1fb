#include "remora/integrate/simulation.hpp"

#include "remora/core/health.hpp"
#include "remora/spec/units.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/equation_of_state.hpp"
#include "remora/sph/hydro_forces.hpp"
#include "remora/sph/smoothing_length.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace remora {

std::vector<Field> fields_for(const Scene& scene) {
    std::vector<Field> fields = hydro_fields();
    const bool evolving_alpha = scene.viscosity.alpha_evolution.type != AlphaEvolution::constant;
    if (scene.viscosity.balsara || evolving_alpha)
        fields.insert(fields.end(), {Field::velocity_divergence, Field::velocity_curl});
    if (scene.viscosity.balsara) fields.push_back(Field::balsara_factor);
    if (evolving_alpha)
        fields.insert(fields.end(), {Field::viscosity_alpha, Field::previous_divergence,
                                     Field::alpha_update_time});
    if (scene.sph.grad_h) fields.push_back(Field::grad_h_factor);
    if (scene.sph.formulation == Formulation::pressure_energy)
        fields.push_back(Field::energy_density);
    if (std::holds_alternative<DragInitialConditions>(scene.initial_conditions))
        fields.insert(fields.end(), {Field::phase, Field::initial_internal_energy});
    return fields;
}

namespace {

int deepest_bin(const IntegratorConfig& integrator) {
    return integrator.time_stepping == TimeStepping::individual ? integrator.max_bin : 0;
}

std::optional<PhaseDecoupling> phase_decoupling(const Scene& scene) {
    const auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions);
    const DecouplingConfig& decoupling = scene.sph.decoupling;
    if (!drag || decoupling.type == DecouplingType::none) return std::nullopt;
    auto energy = [&](double temperature) {
        return units::internal_energy_from_temperature(temperature, drag->mean_molecular_weight,
                                                       scene.eos.gamma);
    };
    return PhaseDecoupling{energy(decoupling.hot_temperature), energy(decoupling.cold_temperature)};
}

} // namespace

Simulation::Simulation(const Scene& scene, Particles particles)
    : scene_(scene), particles_(std::move(particles)),
      bins_(particles_.size(), deepest_bin(scene.integrator), scene.integrator.neighbour_bins) {
    for (const Field field : fields_for(scene_))
        particles_.enable(field);
    if (particles_.has(Field::initial_internal_energy))
        particles_[Field::initial_internal_energy] = particles_[Field::internal_energy];
    half_.resize(particles_.size());
    active_ = ActiveSet::all(particles_.size());
    gravity_ = gravity::GravityModule::create(scene_);
    temperature_floor_ = TemperatureFloor::create(scene_);
    decoupling_ = phase_decoupling(scene_);
    if (scene_.clump_mode == ClumpMode::constant_velocity)
        if (const auto* drag = std::get_if<DragInitialConditions>(&scene_.initial_conditions))
            forcing_.emplace(drag->clump.velocity);
    compute_forces();
}

bool Simulation::solve_in_list(bool just_built) {
    return solve_smoothing_lengths_in_list(particles_, scene_.box, scene_.sph, verlet_, active_,
                                           decoupling_, just_built) &&
           verlet_.covers(particles_, scene_.box);
}

void Simulation::find_neighbours() {
    // The list kept; else a new one at the present smoothing lengths, on which h is solved as
    // on the old (h moves little in a step); a cell search for h itself only when a root lies
    // beyond the new list's reach, and at the start.
    bool solved = verlet_.built() && solve_in_list(false);
    if (!solved && verlet_.built()) {
        rebuild_list();
        solved = solve_in_list(true);
    }
    if (!solved) {
        solve_smoothing_lengths(particles_, scene_.box, scene_.sph, grid_, steps_, active_,
                                decoupling_);
        rebuild_list();
    }
    verlet_.select_interacting(particles_, active_, neighbours_);
}

void Simulation::rebuild_list() {
    const Box& box = scene_.box;
    // Particles in cell order, so that neighbours sit close in memory; the integrator's state
    // moves with them.
    grid_.build(particles_, box, scene_.sph.cell_size * mean_smoothing_length());
    particles_.reorder(grid_.order(), reorder_scratch_);
    half_.reorder(grid_.order(), reorder_scratch_.values);
    bins_.reorder(grid_.order());
    active_.select(particles_.size(), [&](std::size_t i) { return bins_.ends_now(i); });
    const double skin = scene_.sph.neighbour_skin;
    grid_.build(particles_, box, scene_.sph.cell_size * (1.0 + skin) * mean_smoothing_length());
    verlet_.build(particles_, box, grid_, skin);
}

void Simulation::compute_forces() {
    find_neighbours();
    if (scene_.collisionless_clump) remove_cross_phase_pairs(particles_, neighbours_);
    const SphConfig& sph = scene_.sph;
    compute_density(particles_, neighbours_, sph, active_, decoupling_);
    if (sph.grad_h) compute_grad_h_factors(particles_, neighbours_, sph, active_);
    if (sph.formulation == Formulation::pressure_energy)
        compute_energy_density(particles_, neighbours_, sph, active_);
    // All particles: those in mid-step have predicted energies.
    apply_equation_of_state(particles_, scene_.eos);
    if (particles_.has(Field::velocity_divergence))
        compute_velocity_derivatives(particles_, scene_.box, neighbours_, active_);
    if (scene_.viscosity.balsara) compute_balsara_factor(particles_, active_);
    if (particles_.has(Field::viscosity_alpha))
        update_viscosity_alpha(particles_, scene_.viscosity, time_, active_);
    pair_interactions_ +=
        compute_hydro_forces(particles_, scene_.box, neighbours_, scene_, active_);
    if (gravity_) gravity_->add_accelerations(particles_, active_);
    particle_updates_ += active_.size();
    check_particles(particles_, steps_, active_);
}

double Simulation::mean_smoothing_length() const {
    const auto& h = particles_[Field::smoothing_length];
    return std::accumulate(h.begin(), h.end(), 0.0) / static_cast<double>(h.size());
}

TimestepLimit Simulation::next_timestep() const {
    return compute_timestep(particles_, scene_.integrator, scene_.viscosity);
}

double Simulation::longest_block(const TimestepLimit& limit) const {
    // The shortest limit times the largest power of two that stays within the longest: the
    // particle with the shortest limit then steps at exactly that limit, as a global step
    // would, and no particle steps shorter than it.
    int bins = 0;
    while (bins < bins_.max_bin() && std::ldexp(limit.dt, bins + 1) <= limit.longest)
        ++bins;
    return std::ldexp(limit.dt, bins);
}

void Simulation::start_block(double dt) {
    bins_.start_block(dt);
    block_start_ = time_;
}

void Simulation::start_steps() {
    // The particles whose step has ended are the last step's active ones (every particle
    // before the first step and at a block's start).
    if (bins_.max_bin() == 0) {
        for (std::size_t n = 0; n < active_.size(); ++n)
            bins_.start_step(active_[n], 0);
    } else {
        for (const auto& cut :
             assignment_.assign(bins_, active_, neighbours_, particles_, scene_, steps_))
            shorten_step(particles_, half_, bins_, scene_.box, cut.particle, cut.former_length);
    }
    open_steps(particles_, half_, bins_, active_);
}

double Simulation::advance() {
    if (bins_.synchronised()) throw std::logic_error("advance() needs start_block() first");
    start_steps();
    const std::int64_t end = bins_.next_end();
    const double dt = bins_.ticks_to_time(end - bins_.now());
    drift(particles_, half_, scene_.box, dt);
    bins_.advance_to(end);
    time_ = block_start_ + bins_.time_in_block();
    ++steps_;
    predict(particles_, half_, bins_);
    active_.select(particles_.size(), [&](std::size_t i) { return bins_.ends_now(i); });
    compute_forces();
    close_steps(particles_, half_, bins_, active_);
    if (temperature_floor_) temperature_floor_->apply(particles_, active_);
    if (forcing_) forcing_force_ = forcing_->apply(particles_, dt);
    check_particles(particles_, steps_, active_);
    return dt;
}

void Simulation::step(double dt) {
    start_block(dt);
    do
        advance();
    while (!synchronised());
}

} // namespace remora
