// The same scene in two codes (issue 9): `solver ic export` writes a scene's assembled initial
// conditions, and a drag scene takes its medium and its clump from such files. A scene built
// from its own export must run as the scene does (to round-off: the file is in kpc, the solver
// in Mpc); a clump from elsewhere is placed, moved and heated as the scene says.
#include "remora/ic/export_initial_conditions.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/measure/clump_tracker.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"

#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <unistd.h>
#include <unordered_map>

namespace remora {
namespace {

namespace fs = std::filesystem;

using testing::user_drag_scene;

fs::path scratch_file(const char* name) {
    return fs::temp_directory_path() /
           (std::string("remora_") + name + "_" + std::to_string(getpid()) + ".hdf5");
}

// The largest difference of a field between a and b, particle by particle (by id: the solver
// keeps particles in cell order, which a position an ulp away may change), relative to each
// value or, with by_largest, to the field's largest magnitude (a velocity component near zero
// has no relative precision of its own).
double largest_relative_difference(const Particles& a, const Particles& b, Field field,
                                   bool by_largest = false) {
    std::unordered_map<std::uint64_t, std::size_t> index_in_b;
    for (std::size_t j = 0; j < b.size(); ++j)
        index_in_b.emplace(b.ids()[j], j);
    double largest_value = 0.0;
    for (const double value : a[field])
        largest_value = std::max(largest_value, std::abs(value));
    double largest = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double x = a[field][i], y = b[field][index_in_b.at(a.ids()[i])];
        const double scale = by_largest ? largest_value : std::max(std::abs(x), std::abs(y));
        if (scale > 0.0) largest = std::max(largest, std::abs(x - y) / scale);
    }
    return largest;
}

TEST(CrossCodeInitialConditions, ASceneFromItsOwnExportRunsTheSame) {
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

    const Scene scene = units::to_internal_units(original);
    const Scene scene_from_files = units::to_internal_units(from_files);
    Particles assembled = assemble_initial_conditions(scene);
    Particles read_back = assemble_initial_conditions(scene_from_files);
    fs::remove(medium_file);
    fs::remove(clump_file);
    ASSERT_EQ(assembled.size(), written);
    ASSERT_EQ(read_back.size(), written);
    ASSERT_EQ(assembled.ids(), read_back.ids());
    // The file is in kpc, the solver in Mpc: x * 1000 * 0.001 is x to within an ulp (2.2e-16
    // relative at most; the bound is 2 ulp), and velocities, masses and energies are not
    // converted at all.
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z})
        EXPECT_LE(largest_relative_difference(assembled, read_back, field), 4e-16)
            << field_name(field);
    for (const Field field : {Field::velocity_x, Field::velocity_y, Field::velocity_z, Field::mass,
                              Field::internal_energy, Field::phase})
        EXPECT_EQ(assembled[field], read_back[field]) << field_name(field);

    Simulation a(scene, std::move(assembled));
    Simulation b(scene_from_files, std::move(read_back));
    // Both take a's steps; b's own may differ in its last bits.
    for (int step = 0; step < 10; ++step) {
        const double dt = a.next_timestep().dt;
        EXPECT_NEAR(b.next_timestep().dt, dt, 1e-12 * dt) << "step " << step;
        a.step(dt);
        b.step(dt);
    }
    // Ten steps amplify those ulps but little. Measured (GCC 12, Release, any thread count):
    // at most 1.2e-14 relative to each value (internal energy; positions 2.3e-15, densities
    // 8.2e-15, smoothing lengths 2.4e-15), and for velocities, whose components near zero have
    // no relative precision of their own, 3.7e-15 of the largest component. The tolerances
    // are those maxima with a margin of about 10.
    const Particles& pa = a.particles();
    const Particles& pb = b.particles();
    EXPECT_EQ(largest_relative_difference(pa, pb, Field::phase), 0.0);
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z,
                              Field::internal_energy, Field::density, Field::smoothing_length})
        EXPECT_LE(largest_relative_difference(pa, pb, field), 1e-13) << field_name(field);
    for (const Field field : {Field::velocity_x, Field::velocity_y, Field::velocity_z})
        EXPECT_LE(largest_relative_difference(pa, pb, field, true), 4e-14) << field_name(field);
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
