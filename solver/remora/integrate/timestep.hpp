#pragma once
// Each particle's time step limit (brief, "Integration"): the smallest of
//   Courant:       C h / (c + 1.2 (alpha c + beta max_j |mu_ij|))
//   acceleration:  C_a sqrt(h / |a|)
//   cooling rate:  C_u u / |du/dt|   when du/dt < 0, so that u stays positive.
// A global step is the smallest over particles; individual steps (time_bins.hpp) give each
// particle its own.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <cstddef>
#include <string>

namespace remora {

class TimestepCriteria {
public:
    enum Criterion { courant, acceleration, energy };
    struct Limit {
        double dt;
        Criterion criterion;
    };

    TimestepCriteria(const Particles& particles, const IntegratorConfig& integrator,
                     const ViscosityConfig& viscosity);
    Limit of(std::size_t i) const;
    static const char* name(Criterion criterion);

private:
    const double *h_, *c_, *max_mu_, *ax_, *ay_, *az_, *u_, *du_;
    IntegratorConfig integrator_;
    ViscosityConfig viscosity_;
};

struct TimestepLimit {
    double dt;            // the smallest over particles
    std::size_t particle; // index of the limiting particle
    std::string criterion;
    double longest; // the largest over particles
};

TimestepLimit compute_timestep(const Particles& particles, const IntegratorConfig& integrator,
                               const ViscosityConfig& viscosity);

} // namespace remora
