#pragma once
// What every gravity solver reads and writes of the particles.
#include "remora/core/particles.hpp"

namespace remora::gravity {

struct GravityArrays {
    const double *x, *y, *z, *mass;
    double *ax, *ay, *az; // added into, never overwritten

    static GravityArrays of(Particles& particles) {
        return {particles.data(Field::position_x),     particles.data(Field::position_y),
                particles.data(Field::position_z),     particles.data(Field::mass),
                particles.data(Field::acceleration_x), particles.data(Field::acceleration_y),
                particles.data(Field::acceleration_z)};
    }
};

} // namespace remora::gravity
