#pragma once
// The simulation volume: a periodic box [0, L) in each dimension, or open space.
#include <array>
#include <cmath>
#include <limits>

namespace remora {

// Box::separation's minimum image of a difference d along an axis of length L (half = L/2),
// branch-free so that pair loops over it need not branch: d - 0 is d, and once d > L/2 the
// exact d - L stays above -L/2, so at most one shift applies. half = infinity shifts nothing.
inline double minimum_image(double d, double length, double half) {
    d -= d > half ? length : 0.0;
    d += d < -half ? length : 0.0;
    return d;
}

struct Box {
    std::array<double, 3> size{1.0, 1.0, 1.0};
    bool periodic = true;

    // Minimum-image separation along one axis, for coordinates already in [0, L). Since
    // fl(x - y) = -fl(y - x), separation(a, b) == -separation(b, a) bit for bit: pair forces
    // stay antisymmetric.
    double separation(double a, double b, int axis) const {
        const double d = a - b;
        if (!periodic) return d;
        const double half = 0.5 * size[axis];
        if (d > half) return d - size[axis];
        if (d < -half) return d + size[axis];
        return d;
    }

    // minimum_image's thresholds: half of each side, and infinity in open space, where no
    // image shifts a difference.
    std::array<double, 3> image_thresholds() const {
        constexpr double none = std::numeric_limits<double>::infinity();
        return periodic ? std::array<double, 3>{0.5 * size[0], 0.5 * size[1], 0.5 * size[2]}
                        : std::array<double, 3>{none, none, none};
    }

    // Maps a coordinate back into [0, L).
    double wrap(double x, int axis) const {
        if (!periodic) return x;
        const double length = size[axis];
        x -= length * std::floor(x / length);
        return x >= length ? x - length : x;
    }

    double volume() const { return size[0] * size[1] * size[2]; }
};

} // namespace remora
