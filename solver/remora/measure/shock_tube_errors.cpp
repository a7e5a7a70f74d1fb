#include "remora/measure/shock_tube_errors.hpp"

#include "remora/analytic/riemann.hpp"
#include "remora/spec/ideal_gas.hpp"

#include <cmath>
#include <stdexcept>

namespace remora::measure {

ShockTubeErrors shock_tube_errors(const Particles& particles, const ShockTubeConfig& config,
                                  double gamma, double time) {
    if (!(time > 0.0)) throw std::invalid_argument("shock tube errors need a time after t = 0");
    const analytic::RiemannSolution exact({config.left.density, 0.0, config.left.pressure},
                                          {config.right.density, 0.0, config.right.pressure},
                                          gamma);
    const auto& x = particles[Field::position_x];
    const auto& density = particles[Field::density];
    const auto& velocity = particles[Field::velocity_x];
    const auto& internal_energy = particles[Field::internal_energy];
    ShockTubeErrors errors;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (x[i] < config.window[0] || x[i] > config.window[1]) continue;
        const analytic::GasState state = exact.sample((x[i] - config.interface) / time);
        errors.density += std::abs(density[i] - state.density);
        errors.velocity += std::abs(velocity[i] - state.velocity);
        errors.pressure +=
            std::abs(ideal_gas_pressure(gamma, density[i], internal_energy[i]) - state.pressure);
        ++errors.particles;
    }
    if (errors.particles == 0)
        throw std::invalid_argument("no particle lies in the shock tube's window");
    const auto count = static_cast<double>(errors.particles);
    errors.density /= count;
    errors.velocity /= count;
    errors.pressure /= count;
    return errors;
}

} // namespace remora::measure
