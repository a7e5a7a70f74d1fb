// Grid expansion: the order of points, zip, the study's presets (study/presets.json), and errors
// that name the axis.
#include "remora_campaign/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace {

using nlohmann::json;
using remora::campaign::Axis;
using remora::campaign::expand;
using remora::campaign::GridPoint;
using remora::campaign::Presets;

// The study's presets (study/presets.json), read once: these tests check the grid's semantics
// and, through them, that the shipped presets hold the study's numbers.
const Presets& study_presets() {
    static const Presets presets =
        remora::campaign::load_presets(remora::campaign::default_presets_file());
    return presets;
}

// A resolved drag scene as remora::to_json writes it (solver/scenes/drag_mach1.json with every
// default filled in), written out so these tests need no solver sources.
json resolved_drag_scene() {
    return json::parse(R"({
      "name": "drag_mach1", "units": "astro", "seed": 1,
      "box": {"size": [2.0, 2.0, 2.0], "periodic": true},
      "eos": {"gamma": 1.6666666666666667},
      "sph": {"neighbours": 58.0, "h_min": 0.0375, "h_tolerance": 1e-6, "h_max_iterations": 64,
              "density_form": "gather", "symmetrisation": "arithmetic"},
      "viscosity": {"type": "monaghan", "alpha": 1.0, "beta": 2.0, "eta2": 0.01,
                    "balsara": false},
      "integrator": {"courant": 0.3, "acceleration_factor": 0.3, "energy_factor": 0.3,
                     "dt_min": 1e-12, "t_end": 3.0},
      "gravity": {"type": "clump", "softening": 0.075, "law": "spline", "repulsion_a": 0.2,
                  "repulsion_n": 2.0, "mesh": 64},
      "clump_mode": "free", "collisionless_clump": false,
      "measurement": {"transient": 0.2, "early_duration": 0.5, "local_window": 0.5,
                      "remora_speed_fraction": 0.25},
      "initial_conditions": {
        "type": "drag", "mean_molecular_weight": 0.6,
        "medium": {"particles": 13000, "overdensity": 10.0, "temperature": 1e7,
                   "glass": {"seed": 1, "density_scatter": 0.01, "max_steps": 2000}},
        "clump": {"particles": 100, "particle_mass": 1.7e9, "temperature": 1e4,
                  "initial_radius": 0.075, "position": [0.2, 1.0, 1.0],
                  "velocity": [500.0, 0.0, 0.0], "seed": 1, "relaxation_time": 3.0}
      },
      "output": {"snapshot_times": [0.0, 1.0, 2.0, 3.0], "final_snapshot": true}
    })");
}

const json::json_pointer medium_particles("/initial_conditions/medium/particles");
const json::json_pointer medium_overdensity("/initial_conditions/medium/overdensity");
const json::json_pointer medium_temperature("/initial_conditions/medium/temperature");
const json::json_pointer clump_velocity("/initial_conditions/clump/velocity");

Axis symmetrisation_axis() {
    return {"symmetrisation", "/sph/symmetrisation", {"arithmetic", "geometric", "harmonic"}};
}

Axis particles_axis() {
    return {"particles", "/initial_conditions/medium/particles", {1000, 2000, 3000}};
}

// The message of the std::invalid_argument that action throws, or "" if it throws none.
std::string invalid_argument_message(const std::function<void()>& action) {
    try {
        action();
    } catch (const std::invalid_argument& error) {
        return error.what();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

TEST(Expand, CrossProductRunsTheFirstAxisSlowest) {
    const std::vector<GridPoint> points = expand(study_presets(), resolved_drag_scene(),
                                                 {symmetrisation_axis(), particles_axis()}, false);
    ASSERT_EQ(points.size(), 9u);
    const Axis symmetrisation = symmetrisation_axis();
    const Axis particles = particles_axis();
    for (std::size_t k = 0; k < points.size(); ++k) {
        const json& expected_symmetrisation = symmetrisation.values[k / 3];
        const json& expected_particles = particles.values[k % 3];
        EXPECT_EQ(points[k].coordinates, json({{"symmetrisation", expected_symmetrisation},
                                               {"particles", expected_particles}}));
        EXPECT_EQ(points[k].scene["sph"]["symmetrisation"], expected_symmetrisation);
        EXPECT_EQ(points[k].scene[medium_particles], expected_particles);
    }
}

TEST(Expand, CrossProductLeavesOtherFieldsAlone) {
    const json base = resolved_drag_scene();
    json expected = base;
    expected["sph"]["symmetrisation"] = "harmonic";
    expected[medium_particles] = 3000;
    EXPECT_EQ(expand(study_presets(), base, {symmetrisation_axis(), particles_axis()}).back().scene,
              expected);
}

TEST(Expand, NoAxesGiveTheBaseScene) {
    const std::vector<GridPoint> points = expand(study_presets(), resolved_drag_scene(), {});
    ASSERT_EQ(points.size(), 1u);
    EXPECT_EQ(points[0].scene, resolved_drag_scene());
    EXPECT_EQ(points[0].coordinates, json::object());
}

TEST(Expand, ZipPairsTheIthValues) {
    const std::vector<GridPoint> points = expand(study_presets(), resolved_drag_scene(),
                                                 {symmetrisation_axis(), particles_axis()}, true);
    ASSERT_EQ(points.size(), 3u);
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(points[i].scene["sph"]["symmetrisation"], symmetrisation_axis().values[i]);
        EXPECT_EQ(points[i].scene[medium_particles], particles_axis().values[i]);
    }
}

TEST(Expand, ZipOfUnequalLengthsThrowsNamingTheAxes) {
    Axis short_axis = particles_axis();
    short_axis.values.pop_back();
    const std::string message = invalid_argument_message([&] {
        expand(study_presets(), resolved_drag_scene(), {symmetrisation_axis(), short_axis}, true);
    });
    EXPECT_TRUE(contains(message, "symmetrisation has 3")) << message;
    EXPECT_TRUE(contains(message, "particles has 2")) << message;
}

TEST(Expand, RegimePresetSetsTemperatureAndVelocity) {
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(),
               {{"regime", "regime", {"mach_1/3", "mach_1", "mach_2"}}});
    ASSERT_EQ(points.size(), 3u);
    const double temperatures[] = {1e8, 1e7, 1e7};
    const double speeds[] = {500.0, 500.0, 1000.0};
    for (std::size_t i = 0; i < points.size(); ++i) {
        json expected = resolved_drag_scene();
        expected[medium_temperature] = temperatures[i];
        expected[clump_velocity] = {speeds[i], 0.0, 0.0};
        EXPECT_EQ(points[i].scene, expected) << points[i].coordinates;
    }
}

TEST(Expand, MediumPresetSetsTheTemperature) {
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(), {{"medium", "medium", {"hot", "very_hot"}}});
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[0].scene[medium_temperature], 1e7);
    EXPECT_EQ(points[1].scene[medium_temperature], 1e8);
    EXPECT_TRUE(contains(
        invalid_argument_message([] {
            expand(study_presets(), resolved_drag_scene(), {{"medium", "medium", {"warm"}}});
        }),
        "warm"));
}

// The sound speed sqrt(gamma k T / (mu m_p)) from CGS constants, in km/s: about 480 km/s at
// 1e7 K and 1510 km/s at 1e8 K for mu = 0.6 (brief, "The scene").
double sound_speed_km_s(double temperature) {
    return std::sqrt(5.0 / 3.0 * 1.380649e-16 * temperature / (0.6 * 1.67262192e-24)) / 1e5;
}

TEST(Expand, MachNumberPresetSetsTheSpeedAndKeepsTheDistances) {
    const json base = resolved_drag_scene();
    const std::vector<GridPoint> points =
        expand(study_presets(), base,
               {{"medium", "medium", {"very_hot"}}, {"mach", "mach_number", {0.5, 2.0}}});
    ASSERT_EQ(points.size(), 2u);
    const json::json_pointer t_end("/integrator/t_end"), transient("/measurement/transient");
    for (const GridPoint& point : points) {
        const double mach = point.coordinates["mach"];
        const double speed = point.scene[clump_velocity][0];
        EXPECT_NEAR(speed, mach * sound_speed_km_s(1e8), 1e-6 * speed);
        EXPECT_EQ(point.scene[clump_velocity][1], 0.0);
        // Every point travels the base scene's distances: time x speed is kept.
        EXPECT_NEAR(point.scene[t_end].get<double>() * speed, 3.0 * 500.0, 1e-9);
        EXPECT_NEAR(point.scene[transient].get<double>() * speed, 0.2 * 500.0, 1e-9);
        EXPECT_NEAR(point.scene["/output/snapshot_times/3"_json_pointer].get<double>() * speed,
                    3.0 * 500.0, 1e-9);
    }
    EXPECT_TRUE(contains(
        invalid_argument_message([] {
            expand(study_presets(), resolved_drag_scene(), {{"mach", "mach_number", {-1}}});
        }),
        "-1"));
}

// The named values come from the presets alone: other regimes, and only the times listed.
TEST(Expand, PresetsGiveTheRegimesAndTheScaledTimes) {
    Presets presets;
    presets.regimes = {{"warm_crawl", {2e6, 250.0}}};
    presets.medium_temperatures_k = {{"warm", 2e6}};
    presets.mach_scaled_times = {"/integrator/t_end"};
    const GridPoint regime =
        expand(presets, resolved_drag_scene(), {{"regime", "regime", {"warm_crawl"}}}).at(0);
    EXPECT_EQ(regime.scene[medium_temperature], 2e6);
    EXPECT_EQ(regime.scene[clump_velocity], json::array({250.0, 0.0, 0.0}));
    const GridPoint mach = expand(presets, resolved_drag_scene(),
                                  {{"medium", "medium", {"warm"}}, {"mach", "mach_number", {1.0}}})
                               .at(0);
    const double speed = mach.scene[clump_velocity][0];
    EXPECT_NEAR(mach.scene["/integrator/t_end"_json_pointer].get<double>() * speed, 3.0 * 500.0,
                1e-9);
    EXPECT_EQ(mach.scene["/measurement/transient"_json_pointer], 0.2);
    EXPECT_EQ(mach.scene["/output/snapshot_times"_json_pointer], json::array({0.0, 1.0, 2.0, 3.0}));
    const std::string message = invalid_argument_message([&] {
        expand(presets, resolved_drag_scene(), {{"regime", "regime", {"mach_1"}}});
    });
    EXPECT_TRUE(contains(message, "mach_1")) << message;
    EXPECT_TRUE(contains(message, "known: warm_crawl")) << message;
    presets.mach_scaled_times = {"/name"};
    EXPECT_TRUE(
        contains(invalid_argument_message([&] {
                     expand(presets, resolved_drag_scene(), {{"mach", "mach_number", {1.0}}});
                 }),
                 "/name"));
}

TEST(Expand, UnknownRegimeThrows) {
    const std::string message = invalid_argument_message([] {
        expand(study_presets(), resolved_drag_scene(), {{"regime", "regime", {"mach_3"}}});
    });
    EXPECT_TRUE(contains(message, "mach_3")) << message;
}

TEST(Expand, NHotFactorScalesParticlesAtFixedOverdensity) {
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(), {{"n_hot", "n_hot_factor", {1, 2, 5}}});
    const long particles[] = {13000, 26000, 65000};
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(points[i].scene[medium_particles], particles[i]);
        EXPECT_EQ(points[i].scene[medium_overdensity], 10.0);
        EXPECT_TRUE(points[i].scene[medium_particles].is_number_integer());
    }
}

TEST(Expand, RhoHotFactorScalesParticlesAndOverdensity) {
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(), {{"rho_hot", "rho_hot_factor", {1, 2, 5}}});
    const long particles[] = {13000, 26000, 65000};
    const double overdensities[] = {10.0, 20.0, 50.0};
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(points[i].scene[medium_particles], particles[i]);
        EXPECT_EQ(points[i].scene[medium_overdensity], overdensities[i]);
    }
}

TEST(Expand, ClumpParticlesKeepTheClumpMassAndScaleItsLengthsWithTheSpacing) {
    const std::vector<GridPoint> points = expand(study_presets(), resolved_drag_scene(),
                                                 {{"clump", "clump_particles", {100, 800, 6400}}});
    const json& base = resolved_drag_scene();
    const double base_mass = base["/initial_conditions/clump/particle_mass"_json_pointer];
    const double base_h_min = base["/sph/h_min"_json_pointer];
    const double base_softening = base["/gravity/softening"_json_pointer];
    const double counts[] = {100, 800, 6400};
    const double spacing[] = {1.0, 0.5, 0.25}; // (100 / N)^(1/3)
    for (std::size_t i = 0; i < points.size(); ++i) {
        const json& scene = points[i].scene;
        const double mass = scene["/initial_conditions/clump/particle_mass"_json_pointer];
        EXPECT_EQ(scene["/initial_conditions/clump/particles"_json_pointer], counts[i]);
        EXPECT_DOUBLE_EQ(mass * counts[i], base_mass * 100.0);
        EXPECT_DOUBLE_EQ(scene["/sph/h_min"_json_pointer].get<double>(), base_h_min * spacing[i]);
        EXPECT_DOUBLE_EQ(scene["/gravity/softening"_json_pointer].get<double>(),
                         base_softening * spacing[i]);
        EXPECT_EQ(scene["/initial_conditions/clump/initial_radius"_json_pointer],
                  base["/initial_conditions/clump/initial_radius"_json_pointer]);
    }
    for (const json& bad : {json(0), json(2.5), json("800")})
        EXPECT_THROW(
            expand(study_presets(), resolved_drag_scene(), {{"clump", "clump_particles", {bad}}}),
            std::invalid_argument);
}

TEST(Expand, FactorsMustBePositive) {
    EXPECT_THROW(expand(study_presets(), resolved_drag_scene(), {{"n_hot", "n_hot_factor", {0}}}),
                 std::invalid_argument);
    EXPECT_THROW(
        expand(study_presets(), resolved_drag_scene(), {{"rho_hot", "rho_hot_factor", {"2"}}}),
        std::invalid_argument);
}

TEST(Expand, SeedPresetSetsEverySeed) {
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(), {{"seed", "seed", {7}}});
    json expected = resolved_drag_scene();
    expected["seed"] = 7;
    expected["/initial_conditions/medium/glass/seed"_json_pointer] = 7;
    expected["/initial_conditions/clump/seed"_json_pointer] = 7;
    ASSERT_EQ(points.size(), 1u);
    EXPECT_EQ(points[0].scene, expected);
    EXPECT_THROW(expand(study_presets(), resolved_drag_scene(), {{"seed", "seed", {-1}}}),
                 std::invalid_argument);
}

TEST(Expand, PresetPointSetsSeveralFieldsTogether) {
    const Axis medium{"medium",
                      "/initial_conditions/medium",
                      {json{{"/particles", 26000}, {"/overdensity", 20.0}},
                       json{{"/particles", 65000}, {"/glass/seed", 3}}}};
    const std::vector<GridPoint> points = expand(study_presets(), resolved_drag_scene(), {medium});
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[0].scene[medium_particles], 26000);
    EXPECT_EQ(points[0].scene[medium_overdensity], 20.0);
    EXPECT_EQ(points[1].scene[medium_particles], 65000);
    EXPECT_EQ(points[1].scene["/initial_conditions/medium/glass/seed"_json_pointer], 3);
    EXPECT_EQ(points[1].coordinates["medium"], medium.values[1]);
}

TEST(Expand, SettingsPresetAppliesNamedGroupsAndPointerObjects) {
    const Axis settings{
        "settings", "settings", {"paper", "reference", "fast", json{{"/sph/neighbours", 40}}}};
    const std::vector<GridPoint> points =
        expand(study_presets(), resolved_drag_scene(), {settings});
    ASSERT_EQ(points.size(), 4u);
    EXPECT_EQ(points[0].scene, resolved_drag_scene()); // the study's own settings
    EXPECT_EQ(points[1].scene["/integrator/courant"_json_pointer], 0.15);
    EXPECT_EQ(points[1].scene["/sph/h_tolerance"_json_pointer], 1e-8);
    EXPECT_EQ(points[1].scene["/gravity/type"_json_pointer], "periodic");
    EXPECT_EQ(points[2].scene["/integrator/courant"_json_pointer], 0.6);
    EXPECT_EQ(points[2].scene["/gravity/type"_json_pointer], "clump");
    EXPECT_EQ(points[3].scene["/sph/neighbours"_json_pointer], 40);
    const std::string message = invalid_argument_message([] {
        expand(study_presets(), resolved_drag_scene(), {{"settings", "settings", {"no_such_preset"}}});
    });
    EXPECT_TRUE(contains(message, "no_such_preset")) << message;
    EXPECT_THROW(expand(study_presets(), resolved_drag_scene(), {{"settings", "settings", {3}}}),
                 std::invalid_argument);
}

TEST(Expand, MissingPointerThrowsNamingAxisAndPointer) {
    const std::string message = invalid_argument_message([] {
        expand(study_presets(), resolved_drag_scene(),
               {{"symmetrisation", "/sph/symetrisation", {"geometric"}}});
    });
    EXPECT_TRUE(contains(message, "symmetrisation")) << message;
    EXPECT_TRUE(contains(message, "/sph/symetrisation")) << message;
}

TEST(Expand, MissingPointerInPresetPointThrows) {
    const std::string message = invalid_argument_message([] {
        expand(study_presets(), resolved_drag_scene(),
               {{"medium", "/initial_conditions/medium", {json{{"/particle", 1}}}}});
    });
    EXPECT_TRUE(contains(message, "/initial_conditions/medium/particle")) << message;
}

TEST(Expand, PathThatIsNeitherPresetNorPointerThrows) {
    const std::string message = invalid_argument_message([] {
        expand(study_presets(), resolved_drag_scene(), {{"mach", "mach_factor", {1}}});
    });
    EXPECT_TRUE(contains(message, "mach_factor")) << message;
}

TEST(Expand, EmptyOrRepeatedAxesThrow) {
    EXPECT_THROW(expand(study_presets(), resolved_drag_scene(), {{"empty", "/seed", {}}}),
                 std::invalid_argument);
    EXPECT_THROW(
        expand(study_presets(), resolved_drag_scene(), {particles_axis(), particles_axis()}),
        std::invalid_argument);
}

} // namespace
