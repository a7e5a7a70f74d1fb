#include "remora/integrate/forcing.hpp"

namespace remora {

Vector3 ConstantVelocityForcing::apply(Particles& particles, double dt) const {
    const auto& phase = particles[Field::phase];
    const auto& mass = particles[Field::mass];
    std::array<std::vector<double>*, 3> velocity{&particles[Field::velocity_x],
                                                 &particles[Field::velocity_y],
                                                 &particles[Field::velocity_z]};
    double clump_mass = 0.0;
    Vector3 momentum{};
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (phase[i] != 1.0) continue;
        clump_mass += mass[i];
        for (int a = 0; a < 3; ++a)
            momentum[a] += mass[i] * (*velocity[a])[i];
    }
    Vector3 force{};
    if (clump_mass == 0.0) return force;
    for (int a = 0; a < 3; ++a) {
        const double kick = target_[a] - momentum[a] / clump_mass;
        force[a] = clump_mass * kick / dt;
        for (std::size_t i = 0; i < particles.size(); ++i)
            if (phase[i] == 1.0) (*velocity[a])[i] += kick;
    }
    return force;
}

} // namespace remora
