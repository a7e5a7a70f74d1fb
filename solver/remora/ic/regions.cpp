#include "remora/ic/regions.hpp"

#include "remora/core/kernel.hpp"
#include "remora/spec/schema.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace remora {

namespace {

struct Bounds {
    Vector3 min, max;
};

Bounds bounds_of(const Shape& shape) {
    if (const auto* sphere = std::get_if<SphereShape>(&shape)) {
        Bounds bounds;
        for (int a = 0; a < 3; ++a) {
            bounds.min[a] = sphere->centre[a] - sphere->radius;
            bounds.max[a] = sphere->centre[a] + sphere->radius;
        }
        return bounds;
    }
    const auto& box = std::get<BoxShape>(shape);
    return {box.min, box.max};
}

bool contains(const Shape& shape, const Vector3& point) {
    const auto* sphere = std::get_if<SphereShape>(&shape);
    if (!sphere) return true; // box points are generated inside their box
    double r_squared = 0.0;
    for (int a = 0; a < 3; ++a)
        r_squared += std::pow(point[a] - sphere->centre[a], 2);
    return r_squared < sphere->radius * sphere->radius;
}

double volume_of(const Shape& shape) {
    if (const auto* sphere = std::get_if<SphereShape>(&shape))
        return 4.0 / 3.0 * std::numbers::pi * std::pow(sphere->radius, 3);
    const auto& box = std::get<BoxShape>(shape);
    return (box.max[0] - box.min[0]) * (box.max[1] - box.min[1]) * (box.max[2] - box.min[2]);
}

// The lattice spacing that gives particles of this mass at the region's density.
double lattice_spacing(const Region& region, double particle_mass) {
    return std::cbrt(particle_mass / region.density);
}

// Cells per axis of the lattice over the shape's bounding box: a whole number of cells, at
// least one. As doubles, so that a scene asking for more cells than a long holds is counted
// (and refused for its memory) rather than overflowing.
Vector3 lattice_cells(const Shape& shape, double spacing) {
    const Bounds bounds = bounds_of(shape);
    Vector3 cells{};
    for (int a = 0; a < 3; ++a)
        cells[a] = std::max(1.0, std::round((bounds.max[a] - bounds.min[a]) / spacing));
    return cells;
}

// The particles of a random arrangement: the region's mass over the particle mass.
double random_particle_count(const Region& region, double particle_mass) {
    return std::round(region.density * volume_of(region.shape) / particle_mass);
}

// A cubic lattice of cell-centred points. For a box the spacing is stretched slightly per
// axis so that a whole number of cells fills it; the region's mass then sets each particle's
// mass so that the mean density is exact.
std::vector<Vector3> lattice_points(const Shape& shape, double spacing) {
    const Bounds bounds = bounds_of(shape);
    const Vector3 cell_counts = lattice_cells(shape, spacing);
    std::array<long, 3> cells{};
    Vector3 step{};
    for (int a = 0; a < 3; ++a) {
        cells[a] = static_cast<long>(cell_counts[a]);
        step[a] = (bounds.max[a] - bounds.min[a]) / cell_counts[a];
    }
    std::vector<Vector3> points;
    for (long i = 0; i < cells[0]; ++i)
        for (long j = 0; j < cells[1]; ++j)
            for (long k = 0; k < cells[2]; ++k) {
                const Vector3 point{bounds.min[0] + (static_cast<double>(i) + 0.5) * step[0],
                                    bounds.min[1] + (static_cast<double>(j) + 0.5) * step[1],
                                    bounds.min[2] + (static_cast<double>(k) + 0.5) * step[2]};
                if (contains(shape, point)) points.push_back(point);
            }
    return points;
}

std::vector<Vector3> random_points(const Shape& shape, std::size_t count, std::mt19937_64& random) {
    const Bounds bounds = bounds_of(shape);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Vector3> points;
    while (points.size() < count) {
        Vector3 point{};
        for (int a = 0; a < 3; ++a)
            point[a] = bounds.min[a] + unit(random) * (bounds.max[a] - bounds.min[a]);
        if (contains(shape, point)) points.push_back(point);
    }
    return points;
}

Vector3 velocity_at(const VelocityField& field, const Vector3& point) {
    if (const auto* constant = std::get_if<Vector3>(&field)) return *constant;
    const auto& radial = std::get<RadialVelocity>(field);
    Vector3 offset{};
    double r = 0.0;
    for (int a = 0; a < 3; ++a) {
        offset[a] = point[a] - radial.centre[a];
        r += offset[a] * offset[a];
    }
    r = std::sqrt(r);
    Vector3 velocity{};
    if (r > 0.0)
        for (int a = 0; a < 3; ++a)
            velocity[a] = radial.speed * offset[a] / r;
    return velocity;
}

void append_region(Particles& particles, const Region& region, const Box& box, double gamma,
                   double particle_mass, std::mt19937_64& random, std::size_t region_index) {
    const double volume = volume_of(region.shape);
    std::vector<Vector3> points;
    if (region.arrangement == Arrangement::lattice) {
        points = lattice_points(region.shape, lattice_spacing(region, particle_mass));
    } else {
        const auto count = static_cast<std::size_t>(random_particle_count(region, particle_mass));
        points = random_points(region.shape, count, random);
    }
    if (points.empty())
        throw SpecError("/initial_conditions/regions/" + std::to_string(region_index) +
                        ": the region holds no particle at this particle_mass");
    const double mass = region.density * volume / static_cast<double>(points.size());
    const double internal_energy = region.internal_energy
                                       ? *region.internal_energy
                                       : *region.pressure / ((gamma - 1.0) * region.density);
    for (const Vector3& point : points) {
        const std::size_t slot = particles.append(particles.size() + 1);
        const Vector3 velocity = velocity_at(region.velocity, point);
        particles[Field::position_x][slot] = box.wrap(point[0], 0);
        particles[Field::position_y][slot] = box.wrap(point[1], 1);
        particles[Field::position_z][slot] = box.wrap(point[2], 2);
        particles[Field::velocity_x][slot] = velocity[0];
        particles[Field::velocity_y][slot] = velocity[1];
        particles[Field::velocity_z][slot] = velocity[2];
        particles[Field::mass][slot] = mass;
        particles[Field::internal_energy][slot] = internal_energy;
    }
}

// Spreads the energy over the particles within the radius with cubic-spline weights, so that
// sum_i m_i du_i = E exactly.
void inject_point_energy(Particles& particles, const PointEnergy& point, const Box& box) {
    std::vector<double> weights(particles.size(), 0.0);
    double total_weight = 0.0;
    const double h = 0.5 * point.radius;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double dx = box.separation(particles[Field::position_x][i], point.centre[0], 0);
        const double dy = box.separation(particles[Field::position_y][i], point.centre[1], 1);
        const double dz = box.separation(particles[Field::position_z][i], point.centre[2], 2);
        weights[i] = kernel::shape(std::sqrt(dx * dx + dy * dy + dz * dz) / h);
        total_weight += weights[i];
    }
    if (total_weight <= 0.0)
        throw SpecError("/initial_conditions/point_energy: no particle lies within radius");
    for (std::size_t i = 0; i < particles.size(); ++i)
        particles[Field::internal_energy][i] +=
            point.energy * weights[i] / (total_weight * particles[Field::mass][i]);
}

} // namespace

double region_particle_count(const Region& region, double particle_mass) {
    if (region.arrangement == Arrangement::random)
        return random_particle_count(region, particle_mass);
    const Vector3 cells = lattice_cells(region.shape, lattice_spacing(region, particle_mass));
    const double lattice = cells[0] * cells[1] * cells[2];
    if (std::holds_alternative<BoxShape>(region.shape)) return lattice;
    const Bounds bounds = bounds_of(region.shape);
    const double bounding_volume = (bounds.max[0] - bounds.min[0]) *
                                   (bounds.max[1] - bounds.min[1]) *
                                   (bounds.max[2] - bounds.min[2]);
    return lattice * volume_of(region.shape) / bounding_volume;
}

Particles generate_regions(const RegionsInitialConditions& spec, const Box& box, double gamma,
                           std::uint64_t seed) {
    Particles particles;
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::mass, Field::internal_energy})
        particles.enable(field);
    std::mt19937_64 random(seed);
    for (std::size_t r = 0; r < spec.regions.size(); ++r)
        append_region(particles, spec.regions[r], box, gamma, spec.particle_mass, random, r);
    if (spec.point_energy) inject_point_energy(particles, *spec.point_energy, box);
    return particles;
}

} // namespace remora
