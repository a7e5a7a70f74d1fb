#pragma once
// The state of one run and the two things done to it: evaluate the hydro right-hand side, and
// advance by one kick-drift-kick step.
#include "remora/forcing.hpp"
#include "remora/gravity/gravity_module.hpp"
#include "remora/neighbours.hpp"
#include "remora/particles.hpp"
#include "remora/spec/scene.hpp"
#include "remora/timestep.hpp"
#include "remora/verlet_list.hpp"

#include <cstdint>
#include <memory>
#include <optional>

namespace remora {

// The fields a scene needs: hydro always; the Balsara fields only with the switch on.
std::vector<Field> fields_for(const Scene& scene);

class Simulation {
public:
    // Enables the scene's fields on the particles and evaluates the initial forces. The scene
    // must be in internal units (units::to_internal_units).
    Simulation(const Scene& scene, Particles particles);

    // Kick-drift-kick leapfrog. Forces are evaluated at the drifted positions with the
    // velocities and energies predicted to the end of the step.
    void step(double dt);

    TimestepLimit next_timestep() const;

    const Particles& particles() const { return particles_; }
    // For changes between steps that a scene's preparation needs (damping, fixed temperature).
    Particles& particles_between_steps() { return particles_; }

    // The force the constant-velocity forcing applied in the last step; zero without it.
    const Vector3& forcing_force() const { return forcing_force_; }
    const Scene& scene() const { return scene_; }
    double time() const { return time_; }
    long steps() const { return steps_; }
    std::uint64_t pair_interactions() const { return pair_interactions_; }
    std::uint64_t particle_updates() const { return particle_updates_; }
    // How many times the Verlet list was built (once per cell search).
    long neighbour_list_builds() const { return verlet_.builds(); }

private:
    void compute_forces();
    // Smoothing lengths and the interacting pairs: from the Verlet list while it covers every
    // pair, else from a cell search that also rebuilds the list and reorders the particles.
    void find_neighbours();
    double mean_smoothing_length() const;

    // The leapfrog's half-step velocities and energies: integrator state, not particle
    // fields, allocated once.
    struct HalfStep {
        std::vector<double> vx, vy, vz, u;
    };

    Scene scene_;
    Particles particles_;
    CellGrid grid_;
    VerletList verlet_;
    NeighbourList neighbours_; // the interacting pairs
    HalfStep half_;
    std::unique_ptr<gravity::GravityModule> gravity_;
    std::optional<ConstantVelocityForcing> forcing_;
    Vector3 forcing_force_{};
    ReorderScratch reorder_scratch_;
    double time_ = 0.0;
    long steps_ = 0;
    std::uint64_t pair_interactions_ = 0;
    std::uint64_t particle_updates_ = 0;
};

} // namespace remora
