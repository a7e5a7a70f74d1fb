#include "remora/sph/equation_of_state.hpp"

namespace remora {

void apply_equation_of_state(Particles& particles, const EosConfig& eos) {
    const double* density = particles.data(Field::density);
    const double* internal_energy = particles.data(Field::internal_energy);
    double* pressure = particles.data(Field::pressure);
    double* sound_speed = particles.data(Field::sound_speed);
    const std::size_t count = particles.size();
#pragma omp parallel for simd
    for (std::size_t i = 0; i < count; ++i) {
        pressure[i] = ideal_gas_pressure(eos.gamma, density[i], internal_energy[i]);
        sound_speed[i] = ideal_gas_sound_speed(eos.gamma, internal_energy[i]);
    }
}

} // namespace remora
