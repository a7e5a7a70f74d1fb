#include "support/scenes.hpp"

#include "remora/spec/scene_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

namespace remora::testing {

Scene periodic_box_scene(double pressure) {
    Scene scene;
    scene.name = "test_box";
    scene.box.size = {1.0, 1.0, 1.0};
    Region region;
    region.shape = BoxShape{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
    region.density = 1.0;
    region.pressure = pressure;
    scene.initial_conditions = RegionsInitialConditions{1e-3, {region}, {}};
    scene.integrator.max_steps = 1;
    return scene;
}

Scene user_drag_scene() {
    setenv("REMORA_GLASS_CACHE",
           (std::filesystem::temp_directory_path() / "remora-test-glass").c_str(), 1);
    Scene scene = load_scene(REMORA_SOURCE_DIR "/solver/scenes/drag_mach1.json");
    auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    drag.medium.particles = 2000;
    drag.clump.relaxation_time = 0.5;
    scene.output.snapshot_times.clear();
    return scene;
}

Particles random_hot_particles(const Scene& scene, std::size_t count, double velocity_scale,
                               std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, velocity_scale / std::sqrt(3.0));
    Particles particles(count);
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::mass, Field::internal_energy})
        particles.enable(field);
    const double mean_mass = scene.box.volume() / static_cast<double>(count);
    for (std::size_t i = 0; i < count; ++i) {
        particles.ids()[i] = i + 1;
        particles[Field::position_x][i] = unit(random) * scene.box.size[0];
        particles[Field::position_y][i] = unit(random) * scene.box.size[1];
        particles[Field::position_z][i] = unit(random) * scene.box.size[2];
        particles[Field::velocity_x][i] = normal(random);
        particles[Field::velocity_y][i] = normal(random);
        particles[Field::velocity_z][i] = normal(random);
        particles[Field::mass][i] = mean_mass * (0.5 + unit(random));
        particles[Field::internal_energy][i] = 0.5 + unit(random);
    }
    return particles;
}

double minimum_image_distance(const Particles& particles, const Box& box, std::size_t i,
                              std::size_t j) {
    double squared = 0.0;
    const Field coordinates[] = {Field::position_x, Field::position_y, Field::position_z};
    for (int axis = 0; axis < 3; ++axis) {
        const double d =
            box.separation(particles[coordinates[axis]][i], particles[coordinates[axis]][j], axis);
        squared += d * d;
    }
    return std::sqrt(squared);
}

} // namespace remora::testing
