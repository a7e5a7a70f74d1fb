#pragma once
// The state of one run and the two things done to it: evaluate the hydro right-hand side, and
// advance by kick-drift-kick steps (leapfrog.hpp), global or individual (time_bins.hpp).
#include "remora/core/active_set.hpp"
#include "remora/core/neighbours.hpp"
#include "remora/core/particles.hpp"
#include "remora/core/verlet_list.hpp"
#include "remora/gravity/gravity_module.hpp"
#include "remora/integrate/forcing.hpp"
#include "remora/integrate/leapfrog.hpp"
#include "remora/integrate/step_assignment.hpp"
#include "remora/integrate/time_bins.hpp"
#include "remora/integrate/timestep.hpp"
#include "remora/spec/scene.hpp"
#include "remora/sph/density.hpp"
#include "remora/sph/thermal_floor.hpp"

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

    // A block of length dt, at its end (synchronised()): the global step dt, or with
    // individual steps its power-of-two divisions. advance() then takes its sub-steps, from one
    // end of a particle's step to the next, and returns its length; step(dt) takes them all.
    void start_block(double dt);
    double advance();
    bool synchronised() const { return bins_.synchronised(); }
    void step(double dt);

    TimestepLimit next_timestep() const;
    // The longest block the limits allow: the shortest limit, or with individual steps that
    // times a power of two, within the longest limit and 2^max_bin.
    double longest_block(const TimestepLimit& limit) const;

    const Particles& particles() const { return particles_; }
    // For changes between steps that a scene's preparation needs (damping, fixed temperature).
    Particles& particles_between_steps() { return particles_; }

    // The force the constant-velocity forcing applied in the last step; zero without it.
    const Vector3& forcing_force() const { return forcing_force_; }
    const Scene& scene() const { return scene_; }
    double time() const { return time_; }
    long steps() const { return steps_; } // sub-steps, with individual steps
    std::uint64_t pair_interactions() const { return pair_interactions_; }
    std::uint64_t particle_updates() const { return particle_updates_; }
    // How many times the Verlet list was built (once per cell search).
    long neighbour_list_builds() const { return verlet_.builds(); }

private:
    // For the active particles.
    void compute_forces();
    // Smoothing lengths and the interacting pairs: from the Verlet list while it covers every
    // pair, else from a cell search that also rebuilds the list and reorders the particles.
    void find_neighbours();
    // h solved on the Verlet list's pairs, true when that list covers the pairs it gives.
    // just_built: the list was built at the present positions, its distances are current.
    bool solve_in_list(bool just_built);
    // Reorders the particles by cell and builds the Verlet list at the present h.
    void rebuild_list();
    double mean_smoothing_length() const;
    // Bins and opening kicks for the particles whose step has ended.
    void start_steps();

    Scene scene_;
    Particles particles_;
    CellGrid grid_;
    VerletList verlet_;
    NeighbourList neighbours_; // the interacting pairs
    HalfStep half_;
    TimeBins bins_;
    ActiveSet active_; // the particles whose step ends now
    StepAssignment assignment_;
    std::unique_ptr<gravity::GravityModule> gravity_;
    std::optional<ConstantVelocityForcing> forcing_;
    std::optional<TemperatureFloor> temperature_floor_;
    std::optional<PhaseDecoupling> decoupling_;
    Vector3 forcing_force_{};
    ReorderScratch reorder_scratch_;
    double time_ = 0.0;
    double block_start_ = 0.0;
    long steps_ = 0;
    std::uint64_t pair_interactions_ = 0;
    std::uint64_t particle_updates_ = 0;
};

} // namespace remora
