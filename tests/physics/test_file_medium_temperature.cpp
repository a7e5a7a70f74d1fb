// A drag scene's medium from a file takes the scene's medium.temperature, as a file clump takes
// clump.temperature, so that its particles agree with the sound speed and Mach number the
// measurements take from the spec; the result's initial_conditions record says so and keeps
// the file's own temperature.
#include "remora/app/run.hpp"
#include "remora/ic/export_initial_conditions.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"

#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace remora {
namespace {

namespace fs = std::filesystem;

using testing::user_drag_scene;

fs::path scratch(const std::string& name, const std::string& extension = "") {
    return fs::temp_directory_path() /
           ("remora_" + name + "_" + std::to_string(getpid()) + extension);
}

// The study's "very hot" medium (1e8 K) written to a file, for a scene whose spec says "hot"
// (1e7 K).
constexpr double file_temperature = 1e8;
constexpr double spec_temperature = 1e7;

class FileMediumTemperature : public ::testing::Test {
protected:
    void SetUp() override {
        Scene very_hot = user_drag_scene();
        std::get<DragInitialConditions>(very_hot.initial_conditions).medium.temperature =
            file_temperature;
        medium_file = scratch("very_hot_medium", ".hdf5");
        export_initial_conditions(very_hot, medium_file);
        scene = user_drag_scene();
        auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
        drag.medium.temperature = spec_temperature;
        drag.medium.file = medium_file;
    }
    void TearDown() override { fs::remove(medium_file); }

    fs::path medium_file;
    Scene scene;
};

TEST_F(FileMediumTemperature, TheParticlesTakeTheSpecsTemperature) {
    const Scene internal = units::to_internal_units(scene);
    nlohmann::json report;
    const Particles particles = assemble_initial_conditions(internal, &report);
    const auto& drag = std::get<DragInitialConditions>(internal.initial_conditions);
    const double expected = units::internal_energy_from_temperature(
        spec_temperature, drag.mean_molecular_weight, internal.eos.gamma);
    std::size_t medium = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles[Field::phase][i] != 0.0) continue;
        ++medium;
        EXPECT_DOUBLE_EQ(particles[Field::internal_energy][i], expected) << "particle " << i;
    }
    EXPECT_GT(medium, 1900u);
    EXPECT_EQ(report.at("medium_temperature_source"), "file_overridden");
    // The file's energies, in internal units through its Units group, back to kelvin.
    EXPECT_NEAR(report.at("medium_file_temperature_k").get<double>(), file_temperature,
                1e-12 * file_temperature);
}

// The record end to end: a run of one step writes result.json, which the solver validates
// against schemas/result.schema.json before writing it.
TEST_F(FileMediumTemperature, TheResultRecordSaysWhichTemperatureTheMediumHas) {
    scene.integrator.max_steps = 1;
    scene.output.final_snapshot = false;
    const fs::path out = scratch("file_medium_run");
    RunOptions options;
    options.out = out;
    options.quiet = true;
    options.overwrite = true;
    run_scene(scene, options);
    std::ifstream written(out / "result.json");
    const nlohmann::json result = nlohmann::json::parse(written);
    fs::remove_all(out);
    const nlohmann::json& made = result.at("initial_conditions");
    EXPECT_EQ(made.at("medium_temperature_source"), "file_overridden");
    EXPECT_NEAR(made.at("medium_file_temperature_k").get<double>(), file_temperature,
                1e-12 * file_temperature);
}

TEST(GlassMediumTemperature, IsTheSpecsAndHasNoFileTemperature) {
    const Scene internal = units::to_internal_units(user_drag_scene());
    nlohmann::json report;
    assemble_initial_conditions(internal, &report);
    EXPECT_EQ(report.at("medium_temperature_source"), "spec");
    EXPECT_TRUE(report.at("medium_file_temperature_k").is_null());
}

} // namespace
} // namespace remora
