// The same scene in two codes (issue 9): `solver ic export` writes a scene's assembled initial
// conditions, and a drag scene takes its medium and its clump from such files. A scene built
// from its own export must run identically; a clump from elsewhere is placed, moved and heated
// as the scene says.
#include "remora/ic/export_initial_conditions.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/simulation.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/units.hpp"

#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace remora {
namespace {

namespace fs = std::filesystem;

using testing::user_drag_scene;

fs::path scratch_file(const char* name) {
    return fs::temp_directory_path() /
           (std::string("remora_") + name + "_" + std::to_string(getpid()) + ".hdf5");
}

Simulation start(const Scene& user_scene) {
    const Scene scene = units::to_internal_units(user_scene);
    return Simulation(scene, assemble_initial_conditions(scene));
}

TEST(CrossCodeInitialConditions, ASceneFromItsOwnExportRunsIdentically) {
    const Scene original = user_drag_scene();
    // Two files, as from two codes: each part is read from its own (both hold both phases).
    const fs::path medium_file = scratch_file("export_medium");
    const fs::path clump_file = scratch_file("export_clump_part");
    const std::size_t written = export_initial_conditions(original, medium_file);
    fs::copy_file(medium_file, clump_file, fs::copy_options::overwrite_existing);
    Scene from_files = original;
    auto& drag = std::get<DragInitialConditions>(from_files.initial_conditions);
    drag.medium.file = medium_file;
    drag.clump.file = clump_file;

    Simulation a = start(original);
    Simulation b = start(from_files);
    fs::remove(medium_file);
    fs::remove(clump_file);
    ASSERT_EQ(a.particles().size(), written);
    ASSERT_EQ(b.particles().size(), written);
    for (int step = 0; step < 10; ++step) {
        const double dt = a.next_timestep().dt;
        ASSERT_EQ(b.next_timestep().dt, dt) << "step " << step;
        a.step(dt);
        b.step(dt);
    }
    // Bit for bit: the file holds the very values the scene assembled and solved.
    const Particles& pa = a.particles();
    const Particles& pb = b.particles();
    ASSERT_EQ(pa.ids(), pb.ids());
    for (const Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
          Field::velocity_y, Field::velocity_z, Field::internal_energy, Field::density,
          Field::smoothing_length, Field::phase})
        EXPECT_EQ(pa[field], pb[field]) << field_name(field);
}

TEST(CrossCodeInitialConditions, AClumpFromElsewhereIsPlacedMovedAndHeatedAsTheSceneSays) {
    // A clump at rest in the middle of another scene's box, at another temperature.
    Scene elsewhere = user_drag_scene();
    auto& source = std::get<DragInitialConditions>(elsewhere.initial_conditions).clump;
    source.position = {1.3, 0.7, 1.1};
    source.velocity = {0.0, 0.0, 0.0};
    source.temperature = 3e4;
    const fs::path file = scratch_file("export_clump");
    export_initial_conditions(elsewhere, file);

    Scene scene = user_drag_scene();
    auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    drag.clump.file = file;
    const Scene internal = units::to_internal_units(scene);
    const Particles particles = assemble_initial_conditions(internal);
    fs::remove(file);
    const auto& clump = std::get<DragInitialConditions>(internal.initial_conditions).clump;
    const double expected_energy = units::internal_energy_from_temperature(
        clump.temperature, drag.mean_molecular_weight, internal.eos.gamma);
    std::size_t members = 0;
    double mass = 0.0;
    Vector3 weighted{};
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles[Field::phase][i] != 1.0) continue;
        ++members;
        mass += particles[Field::mass][i];
        weighted[0] += particles[Field::mass][i] * particles[Field::position_x][i];
        weighted[1] += particles[Field::mass][i] * particles[Field::position_y][i];
        weighted[2] += particles[Field::mass][i] * particles[Field::position_z][i];
        EXPECT_EQ(particles[Field::velocity_x][i], clump.velocity[0]);
        EXPECT_EQ(particles[Field::velocity_y][i], clump.velocity[1]);
        EXPECT_NEAR(particles[Field::internal_energy][i], expected_energy, 1e-12 * expected_energy);
    }
    EXPECT_EQ(members, static_cast<std::size_t>(clump.particles));
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(weighted[a] / mass, clump.position[a], 1e-12) << "axis " << a;
}

} // namespace
} // namespace remora
