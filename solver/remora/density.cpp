#include "remora/density.hpp"

#include "remora/kernel.hpp"
#include "remora/symmetrisation.hpp"

#include <cmath>

namespace remora {

namespace {

// rho_i = sum_j m_j W̄(r_ij), self included, over the list's recorded distances.
template <class Form>
void sum_density(Particles& particles, const NeighbourList& neighbours, const ActiveSet& active) {
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    double* density = particles.data(Field::density);
    double* neighbour_count = particles.data(Field::neighbour_count);
    const std::size_t count = active.size();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        double sum = mass[i] * Form::kernel(0.0, h[i], h[i]);
        double within_support = 0.0;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const double r = neighbours.distances[k];
            sum += mass[neighbours.indices[k]] * Form::kernel(r, h[i], h[neighbours.indices[k]]);
            within_support += r < 2.0 * h[i] ? 1.0 : 0.0;
        }
        density[i] = sum;
        neighbour_count[i] = within_support;
    }
}

// The gather form, rho_i = sum_j m_j W(r_ij, h_i), the default: one h per particle, so the
// kernel's normalisation leaves the loop and the rest vectorises.
template <>
void sum_density<GatherKernel>(Particles& particles, const NeighbourList& neighbours,
                               const ActiveSet& active) {
    const double* __restrict mass = particles.data(Field::mass);
    const double* __restrict h = particles.data(Field::smoothing_length);
    double* __restrict density = particles.data(Field::density);
    double* __restrict neighbour_count = particles.data(Field::neighbour_count);
    const double* __restrict distance = neighbours.distances.data();
    const std::uint32_t* __restrict index = neighbours.indices.data();
    const std::size_t count = active.size();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        const double inverse_h = 1.0 / h[i];
        double sum = mass[i] * kernel::shape(0.0), within_support = 0.0;
#pragma omp simd reduction(+ : sum, within_support)
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const double q = distance[k] * inverse_h;
            sum += mass[index[k]] * kernel::shape_blended(q);
            within_support += q < 2.0 ? 1.0 : 0.0;
        }
        density[i] = kernel::normalisation * inverse_h * inverse_h * inverse_h * sum;
        neighbour_count[i] = within_support;
    }
}

} // namespace

void compute_density(Particles& particles, const NeighbourList& neighbours, const SphConfig& sph,
                     const ActiveSet& active) {
    if (sph.density_form == DensityForm::gather) {
        sum_density<GatherKernel>(particles, neighbours, active);
        return;
    }
    with_symmetrisation(sph.symmetrisation, [&](auto policy) {
        sum_density<decltype(policy)>(particles, neighbours, active);
    });
}

void compute_balsara_factor(Particles& particles, const Box& box, const NeighbourList& neighbours,
                            const ActiveSet& active) {
    const double* x = particles.data(Field::position_x);
    const double* y = particles.data(Field::position_y);
    const double* z = particles.data(Field::position_z);
    const double* vx = particles.data(Field::velocity_x);
    const double* vy = particles.data(Field::velocity_y);
    const double* vz = particles.data(Field::velocity_z);
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    const double* density = particles.data(Field::density);
    const double* sound_speed = particles.data(Field::sound_speed);
    double* divergence = particles.data(Field::velocity_divergence);
    double* curl = particles.data(Field::velocity_curl);
    double* factor = particles.data(Field::balsara_factor);
    const std::size_t count = active.size();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        double div = 0.0, curl_x = 0.0, curl_y = 0.0, curl_z = 0.0;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const std::uint32_t j = neighbours.indices[k];
            const double dx = box.separation(x[i], x[j], 0);
            const double dy = box.separation(y[i], y[j], 1);
            const double dz = box.separation(z[i], z[j], 2);
            const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r >= 2.0 * h[i]) continue;
            // grad_i W(r_ij, h_i) = dW/dr r_ij / r
            const double gradient = mass[j] * kernel::derivative(r, h[i]) / r;
            const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j], dvz = vz[i] - vz[j];
            div -= gradient * (dvx * dx + dvy * dy + dvz * dz);
            curl_x -= gradient * (dvy * dz - dvz * dy);
            curl_y -= gradient * (dvz * dx - dvx * dz);
            curl_z -= gradient * (dvx * dy - dvy * dx);
        }
        divergence[i] = div / density[i];
        curl[i] = std::sqrt(curl_x * curl_x + curl_y * curl_y + curl_z * curl_z) / density[i];
        const double abs_div = std::abs(divergence[i]);
        factor[i] = abs_div / (abs_div + curl[i] + 1e-4 * sound_speed[i] / h[i]);
    }
}

} // namespace remora
