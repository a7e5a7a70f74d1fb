#include "remora/gravity/direct_gravity.hpp"

#include "remora/gravity/gravity_arrays.hpp"

#include <stdexcept>

namespace remora::gravity {

namespace {

void check(const Particles& particles, const std::vector<std::uint32_t>& members,
           const std::vector<std::uint32_t>& targets, const DirectGravityConfig& config) {
    if (!(config.softening > 0.0)) throw std::invalid_argument("softening must be positive");
    for (const auto* indices : {&members, &targets})
        for (const std::uint32_t i : *indices)
            if (i >= particles.size()) throw std::invalid_argument("member index out of range");
}

// Each i sums over all j, so no two threads write the same particle. The pair separation is
// antisymmetric bit for bit (Box::separation) and g depends on r^2 only, so the pair forces
// cancel to round-off.
template <class Law>
void add_pair_sums(Particles& particles, const Box& box, const std::vector<std::uint32_t>& members,
                   const std::vector<std::uint32_t>& targets, double gravitational_constant,
                   const Law& law) {
    // Named pointers, not a structured binding: Clang 14 cannot capture a binding in an
    // OpenMP region (the fuzz build, make fuzz).
    const GravityArrays arrays = GravityArrays::of(particles);
    const double *x = arrays.x, *y = arrays.y, *z = arrays.z, *mass = arrays.mass;
    double *ax = arrays.ax, *ay = arrays.ay, *az = arrays.az;
    const auto count = static_cast<std::ptrdiff_t>(targets.size());
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t a = 0; a < count; ++a) {
        const std::uint32_t i = targets[static_cast<std::size_t>(a)];
        double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
        for (const std::uint32_t j : members) {
            if (j == i) continue;
            const double dx = box.separation(x[i], x[j], 0);
            const double dy = box.separation(y[i], y[j], 1);
            const double dz = box.separation(z[i], z[j], 2);
            const double weight =
                mass[j] * law.force_factor(std::sqrt(dx * dx + dy * dy + dz * dz));
            sum_x += weight * dx;
            sum_y += weight * dy;
            sum_z += weight * dz;
        }
        ax[i] -= gravitational_constant * sum_x;
        ay[i] -= gravitational_constant * sum_y;
        az[i] -= gravitational_constant * sum_z;
    }
}

} // namespace

void add_direct_gravity(Particles& particles, const Box& box,
                        const std::vector<std::uint32_t>& members,
                        const std::vector<std::uint32_t>& targets,
                        const DirectGravityConfig& config) {
    check(particles, members, targets, config);
    const double G = config.gravitational_constant;
    if (config.law == PairLaw::spline)
        add_pair_sums(particles, box, members, targets, G, SplineSoftening{config.softening});
    else
        add_pair_sums(particles, box, members, targets, G,
                      RepulsiveCore{config.softening, config.repulsive_core});
}

} // namespace remora::gravity
