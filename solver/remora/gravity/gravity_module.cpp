#include "remora/gravity/gravity_module.hpp"

#include "remora/spec/units.hpp"

#include <stdexcept>

namespace remora::gravity {

std::unique_ptr<GravityModule> GravityModule::create(const Scene& scene) {
    if (scene.gravity.type == GravityType::none) return nullptr;
    return std::unique_ptr<GravityModule>(new GravityModule(scene));
}

GravityModule::GravityModule(const Scene& scene) : box_(scene.box), type_(scene.gravity.type) {
    const double gravitational_constant = units::gravitational_constant(scene.units);
    direct_.gravitational_constant = gravitational_constant;
    direct_.law =
        scene.gravity.law == SofteningLaw::spline ? PairLaw::spline : PairLaw::repulsive_core;
    // Eq. 14's length may differ from the spline's (a diffuse_core clump's, ic/clump.hpp).
    direct_.softening = direct_.law == PairLaw::spline
                            ? scene.gravity.softening
                            : scene.gravity.softening * scene.gravity.repulsion_scale;
    direct_.repulsive_core = {scene.gravity.repulsion_a, scene.gravity.repulsion_n};
    if (type_ == GravityType::periodic)
        periodic_.emplace(box_, scene.gravity.mesh, gravitational_constant,
                          scene.gravity.softening);
}

void GravityModule::add_accelerations(Particles& particles, const ActiveSet& active) {
    if (periodic_) {
        if (!active.everyone())
            throw std::logic_error("periodic gravity needs every particle active");
        periodic_->add_accelerations(particles);
        return;
    }
    members_.clear();
    targets_.clear();
    const bool phased = particles.has(Field::phase);
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (!phased || particles[Field::phase][i] == 1.0) {
            members_.push_back(static_cast<std::uint32_t>(i));
            if (active.contains(i)) targets_.push_back(static_cast<std::uint32_t>(i));
        }
    add_direct_gravity(particles, box_, members_, targets_, direct_);
}

} // namespace remora::gravity
