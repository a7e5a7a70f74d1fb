#pragma once
// The constant-velocity clump (clump_mode constant_velocity): after each step the clump's
// centre-of-mass velocity is reset to its target, and the force that took is the drag's
// opposite (brief, "Measurements").
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

namespace remora {

class ConstantVelocityForcing {
public:
    explicit ConstantVelocityForcing(const Vector3& target_velocity) : target_(target_velocity) {}

    // Shifts every clump particle (phase 1) by the same velocity so that the clump's centre
    // of mass moves at the target; returns the force applied, M (V - v_cm) / dt.
    Vector3 apply(Particles& particles, double dt) const;

private:
    Vector3 target_;
};

} // namespace remora
