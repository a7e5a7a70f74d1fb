#pragma once
// The gravity a scene switches on (gravity.type): none allocates and costs nothing; clump is
// direct softened self-gravity among the clump particles (phase 1; every particle when the
// scene has no phases, as in the clump's isolated relaxation); periodic is all particles by
// PM + PP.
#include "remora/core/active_set.hpp"
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/gravity/direct_gravity.hpp"
#include "remora/gravity/periodic_gravity.hpp"
#include "remora/spec/scene.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace remora::gravity {

class GravityModule {
public:
    // Null for gravity.type none. The scene must be in internal units.
    static std::unique_ptr<GravityModule> create(const Scene& scene);

    // Adds gravity to the active particles' accelerations. Periodic gravity needs every
    // particle active (the scene checks refuse it with individual steps).
    void add_accelerations(Particles& particles, const ActiveSet& active);

private:
    GravityModule(const Scene& scene);

    Box box_;
    GravityType type_;
    DirectGravityConfig direct_;
    std::optional<PeriodicGravity> periodic_;
    std::vector<std::uint32_t> members_; // reused every step
    std::vector<std::uint32_t> targets_; // the active members
};

} // namespace remora::gravity
