#include "remora/simulation.hpp"

#include "remora/density.hpp"
#include "remora/eos.hpp"
#include "remora/health.hpp"
#include "remora/hydro_forces.hpp"
#include "remora/smoothing_length.hpp"

#include <numeric>

namespace remora {

std::vector<Field> fields_for(const Scene& scene) {
    std::vector<Field> fields = hydro_fields();
    if (scene.viscosity.balsara)
        fields.insert(fields.end(),
                      {Field::velocity_divergence, Field::velocity_curl, Field::balsara_factor});
    if (std::holds_alternative<DragInitialConditions>(scene.initial_conditions))
        fields.insert(fields.end(), {Field::phase, Field::initial_internal_energy});
    return fields;
}

Simulation::Simulation(const Scene& scene, Particles particles)
    : scene_(scene), particles_(std::move(particles)) {
    for (const Field field : fields_for(scene_))
        particles_.enable(field);
    if (particles_.has(Field::initial_internal_energy))
        particles_[Field::initial_internal_energy] = particles_[Field::internal_energy];
    const std::size_t count = particles_.size();
    for (auto* half : {&half_.vx, &half_.vy, &half_.vz, &half_.u})
        half->assign(count, 0.0);
    gravity_ = gravity::GravityModule::create(scene_);
    if (scene_.clump_mode == ClumpMode::constant_velocity)
        if (const auto* drag = std::get_if<DragInitialConditions>(&scene_.initial_conditions))
            forcing_.emplace(drag->clump.velocity);
    compute_forces();
}

void Simulation::find_neighbours() {
    const Box& box = scene_.box;
    if (verlet_.built() && solve_smoothing_lengths_in_list(particles_, box, scene_.sph, verlet_) &&
        verlet_.covers(particles_, box)) {
        verlet_.select_interacting(particles_, neighbours_);
        return;
    }
    solve_smoothing_lengths(particles_, box, scene_.sph, grid_, steps_);
    // Particles in cell order, so that neighbours sit close in memory; the half-step state
    // moves with them.
    particles_.reorder(grid_.order(), reorder_scratch_);
    for (auto* half : {&half_.vx, &half_.vy, &half_.vz, &half_.u})
        reorder_values(grid_.order(), *half, reorder_scratch_.values);
    const double skin = scene_.sph.neighbour_skin;
    grid_.build(particles_, box, cell_size_per_h * (1.0 + skin) * mean_smoothing_length());
    verlet_.build(particles_, box, grid_, skin);
    verlet_.select_interacting(particles_, neighbours_);
}

void Simulation::compute_forces() {
    find_neighbours();
    if (scene_.collisionless_clump) remove_cross_phase_pairs(particles_, neighbours_);
    compute_density(particles_, neighbours_, scene_.sph);
    apply_equation_of_state(particles_, scene_.eos);
    if (scene_.viscosity.balsara) compute_balsara_factor(particles_, scene_.box, neighbours_);
    pair_interactions_ += compute_hydro_forces(particles_, scene_.box, neighbours_, scene_);
    if (gravity_) gravity_->add_accelerations(particles_);
    particle_updates_ += particles_.size();
    check_particles(particles_, steps_);
}

double Simulation::mean_smoothing_length() const {
    const auto& h = particles_[Field::smoothing_length];
    return std::accumulate(h.begin(), h.end(), 0.0) / static_cast<double>(h.size());
}

TimestepLimit Simulation::next_timestep() const {
    return compute_timestep(particles_, scene_.integrator, scene_.viscosity);
}

namespace {

// What a kick reads and writes.
struct KickFields {
    double *vx, *vy, *vz, *u;
    const double *ax, *ay, *az, *du;
};

KickFields kick_fields(Particles& particles) {
    return {particles.data(Field::velocity_x),     particles.data(Field::velocity_y),
            particles.data(Field::velocity_z),     particles.data(Field::internal_energy),
            particles.data(Field::acceleration_x), particles.data(Field::acceleration_y),
            particles.data(Field::acceleration_z), particles.data(Field::internal_energy_rate)};
}

} // namespace

void Simulation::step(double dt) {
    const Box& box = scene_.box;
    const double half_dt = 0.5 * dt;
    const std::size_t count = particles_.size();
    double* x = particles_.data(Field::position_x);
    double* y = particles_.data(Field::position_y);
    double* z = particles_.data(Field::position_z);
    const KickFields before = kick_fields(particles_);
    // Kick to the half step, drift, and predict v and u at the end of the step for the forces.
#pragma omp parallel for
    for (std::size_t i = 0; i < count; ++i) {
        half_.vx[i] = before.vx[i] + half_dt * before.ax[i];
        half_.vy[i] = before.vy[i] + half_dt * before.ay[i];
        half_.vz[i] = before.vz[i] + half_dt * before.az[i];
        half_.u[i] = before.u[i] + half_dt * before.du[i];
        x[i] = box.wrap(x[i] + dt * half_.vx[i], 0);
        y[i] = box.wrap(y[i] + dt * half_.vy[i], 1);
        z[i] = box.wrap(z[i] + dt * half_.vz[i], 2);
        before.vx[i] = half_.vx[i] + half_dt * before.ax[i];
        before.vy[i] = half_.vy[i] + half_dt * before.ay[i];
        before.vz[i] = half_.vz[i] + half_dt * before.az[i];
        before.u[i] = half_.u[i] + half_dt * before.du[i];
    }
    time_ += dt;
    ++steps_;
    compute_forces();

    // Closing kick with the new forces. compute_forces may have reordered the particles, so
    // the fields are looked up again.
    const KickFields after = kick_fields(particles_);
#pragma omp parallel for
    for (std::size_t i = 0; i < count; ++i) {
        after.vx[i] = half_.vx[i] + half_dt * after.ax[i];
        after.vy[i] = half_.vy[i] + half_dt * after.ay[i];
        after.vz[i] = half_.vz[i] + half_dt * after.az[i];
        after.u[i] = half_.u[i] + half_dt * after.du[i];
    }
    if (forcing_) forcing_force_ = forcing_->apply(particles_, dt);
    check_particles(particles_, steps_);
}

} // namespace remora
