#include "remora/sph/density.hpp"

#include "remora/core/kernel.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <algorithm>
#include <cmath>

namespace remora {

namespace {

// rho_i = sum_j m_j K_ij, self included, over the list's recorded distances and the neighbours
// keep(i, j) admits.
template <class Form, class Keep>
void sum_density_over(Particles& particles, const NeighbourList& neighbours,
                      const ActiveSet& active, Keep keep) {
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    double* density = particles.data(Field::density);
    double* neighbour_count = particles.data(Field::neighbour_count);
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        double sum = mass[i] * Form::kernel(0.0, h[i], h[i]);
        double within_support = 0.0;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const std::uint32_t j = neighbours.indices[k];
            const double r = neighbours.distances[k];
            within_support += r < 2.0 * h[i] ? 1.0 : 0.0;
            if (keep(i, j)) sum += mass[j] * Form::kernel(r, h[i], h[j]);
        }
        density[i] = sum;
        neighbour_count[i] = within_support;
    }
}

// rho_i = sum_j m_j W̄(r_ij) over every neighbour.
template <class Form>
void sum_density(Particles& particles, const NeighbourList& neighbours, const ActiveSet& active) {
    sum_density_over<Form>(particles, neighbours, active,
                           [](std::size_t, std::uint32_t) { return true; });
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
#pragma omp parallel for schedule(static)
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

// The Pearce et al. (1999) sum: a hot particle leaves cold neighbours out.
template <class Form>
void sum_decoupled_density(Particles& particles, const NeighbourList& neighbours,
                           const PhaseDecoupling& decoupling, const ActiveSet& active) {
    const double* u = particles.data(Field::internal_energy);
    sum_density_over<Form>(particles, neighbours, active, [&](std::size_t i, std::uint32_t j) {
        return !(u[i] > decoupling.hot_energy && u[j] < decoupling.cold_energy);
    });
}

// q_i = sum_j m_j u_j K_ij, self included, with the density's kernel.
template <class Form>
void sum_energy_density(Particles& particles, const NeighbourList& neighbours,
                        const ActiveSet& active) {
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    const double* u = particles.data(Field::internal_energy);
    double* energy_density = particles.data(Field::energy_density);
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        double sum = mass[i] * u[i] * Form::kernel(0.0, h[i], h[i]);
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const std::uint32_t j = neighbours.indices[k];
            sum += mass[j] * u[j] * Form::kernel(neighbours.distances[k], h[i], h[j]);
        }
        energy_density[i] = sum;
    }
}

// Calls visit(Form{}) with the density's kernel policy.
template <class Visit> void with_density_kernel(const SphConfig& sph, Visit&& visit) {
    if (sph.density_form == DensityForm::gather)
        visit(GatherKernel{});
    else
        with_symmetrisation(sph.symmetrisation, visit);
}

} // namespace

void compute_density(Particles& particles, const NeighbourList& neighbours, const SphConfig& sph,
                     const ActiveSet& active, const std::optional<PhaseDecoupling>& decoupling) {
    if (decoupling) {
        with_density_kernel(sph, [&](auto policy) {
            sum_decoupled_density<decltype(policy)>(particles, neighbours, *decoupling, active);
        });
        return;
    }
    compute_density(particles, neighbours, sph, active);
}

void compute_energy_density(Particles& particles, const NeighbourList& neighbours,
                            const SphConfig& sph, const ActiveSet& active) {
    with_density_kernel(sph, [&](auto policy) {
        sum_energy_density<decltype(policy)>(particles, neighbours, active);
    });
}

void compute_grad_h_factors(Particles& particles, const NeighbourList& neighbours,
                            const SphConfig& sph, const ActiveSet& active) {
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    double* factor = particles.data(Field::grad_h_factor);
    const bool by_mass = sph.smoothing_length_rule == SmoothingLengthRule::mass;
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        // A particle at the floor keeps its h whatever the density does: f_i = 1.
        if (h[i] <= sph.h_min) {
            factor[i] = 1.0;
            continue;
        }
        // With sigma_i = sum_j w_j W(r_ij, h_i) (w_j = m_j under the mass rule, 1 under the
        // count rule), h_i/(3 sigma_i) d sigma_i/dh_i = -1 - S_i/(3 sigma_i) where
        // S_i = sum_j w_j r_ij dW/dr, so f_i = -3 sigma_i / S_i.
        double sigma = (by_mass ? mass[i] : 1.0) * kernel::value(0.0, h[i]), slope = 0.0;
        for (std::uint64_t k = neighbours.offsets[i]; k < neighbours.offsets[i + 1]; ++k) {
            const double r = neighbours.distances[k];
            const double weight = by_mass ? mass[neighbours.indices[k]] : 1.0;
            sigma += weight * kernel::value(r, h[i]);
            slope += weight * r * kernel::derivative(r, h[i]);
        }
        factor[i] = slope < 0.0 ? -3.0 * sigma / slope : 1.0;
    }
}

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

void update_viscosity_alpha(Particles& particles, const ViscosityConfig& viscosity, double time,
                            const ActiveSet& active) {
    const double* h = particles.data(Field::smoothing_length);
    const double* sound_speed = particles.data(Field::sound_speed);
    const double* divergence = particles.data(Field::velocity_divergence);
    double* previous = particles.data(Field::previous_divergence);
    double* updated = particles.data(Field::alpha_update_time);
    double* alpha = particles.data(Field::viscosity_alpha);
    const double alpha_max = viscosity.alpha;
    const AlphaEvolutionConfig& evolution = viscosity.alpha_evolution;
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < count; ++n) {
        const std::size_t i = active[n];
        const double elapsed = time - updated[i];
        // The first evaluation has no earlier divergence: d(div v)/dt is taken as 0 there.
        const double rate = elapsed > 0.0 ? (divergence[i] - previous[i]) / elapsed : 0.0;
        const double source = divergence[i] < 0.0 ? std::max(-rate, 0.0) : 0.0;
        const double support_squared = 4.0 * h[i] * h[i];
        const double c = sound_speed[i];
        const double local =
            std::max(alpha_max * support_squared * source / (support_squared * source + c * c),
                     evolution.minimum);
        if (alpha[i] < local || elapsed <= 0.0)
            alpha[i] = std::max(alpha[i], local);
        else
            alpha[i] = local + (alpha[i] - local) * std::exp(-elapsed * evolution.decay * c / h[i]);
        previous[i] = divergence[i];
        updated[i] = time;
    }
}

void compute_velocity_derivatives(Particles& particles, const Box& box,
                                  const NeighbourList& neighbours, const ActiveSet& active) {
    const double* x = particles.data(Field::position_x);
    const double* y = particles.data(Field::position_y);
    const double* z = particles.data(Field::position_z);
    const double* vx = particles.data(Field::velocity_x);
    const double* vy = particles.data(Field::velocity_y);
    const double* vz = particles.data(Field::velocity_z);
    const double* mass = particles.data(Field::mass);
    const double* h = particles.data(Field::smoothing_length);
    const double* density = particles.data(Field::density);
    double* divergence = particles.data(Field::velocity_divergence);
    double* curl = particles.data(Field::velocity_curl);
    const std::size_t count = active.size();
#pragma omp parallel for schedule(static)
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
    }
}

void compute_balsara_factor(Particles& particles, const ActiveSet& active) {
    const double* h = particles.data(Field::smoothing_length);
    const double* sound_speed = particles.data(Field::sound_speed);
    const double* divergence = particles.data(Field::velocity_divergence);
    const double* curl = particles.data(Field::velocity_curl);
    double* factor = particles.data(Field::balsara_factor);
    for (std::size_t n = 0; n < active.size(); ++n) {
        const std::size_t i = active[n];
        const double abs_div = std::abs(divergence[i]);
        factor[i] = abs_div / (abs_div + curl[i] + 1e-4 * sound_speed[i] / h[i]);
    }
}

} // namespace remora
