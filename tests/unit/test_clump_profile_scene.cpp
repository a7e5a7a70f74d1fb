// The scene side of the diffuse_core clump (initial_conditions.clump.profile) and of Eq. 14's
// length (gravity.repulsion_scale): read and written like their neighbours, compact and 1 by
// default, refused where the profile makes no sense, and the scale reaching the run's law.
#include "remora/gravity/gravity_module.hpp"
#include "remora/gravity/softening.hpp"
#include "remora/spec/scene.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/schema.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace remora {
namespace {

Scene drag_scene() {
    return load_scene(REMORA_SOURCE_DIR "/solver/scenes/drag_constant_velocity.json");
}

Scene diffuse_core_scene() {
    Scene scene = drag_scene();
    std::get<DragInitialConditions>(scene.initial_conditions).clump.profile =
        ClumpProfile::diffuse_core;
    scene.gravity.law = SofteningLaw::repulsive;
    scene.gravity.repulsion_scale = 0.315;
    return scene;
}

ClumpConfig& clump_of(Scene& scene) {
    return std::get<DragInitialConditions>(scene.initial_conditions).clump;
}

TEST(ClumpProfileScene, DefaultsAreTheStudysCompactClumpAndLaw) {
    const nlohmann::json resolved = drag_scene();
    EXPECT_EQ(resolved.at(nlohmann::json::json_pointer("/initial_conditions/clump/profile")),
              "compact");
    EXPECT_EQ(resolved.at(nlohmann::json::json_pointer("/gravity/repulsion_scale")), 1.0);
    require_valid(resolved, "scene", "resolved drag scene");
}

TEST(ClumpProfileScene, RoundTripsThroughTheResolvedScene) {
    const nlohmann::json resolved = diffuse_core_scene();
    require_valid(resolved, "scene", "resolved diffuse_core scene");
    EXPECT_EQ(resolved.at(nlohmann::json::json_pointer("/initial_conditions/clump/profile")),
              "diffuse_core");
    Scene read = resolved.get<Scene>();
    EXPECT_EQ(clump_of(read).profile, ClumpProfile::diffuse_core);
    EXPECT_EQ(read.gravity.repulsion_scale, 0.315);
    EXPECT_EQ(nlohmann::json(read), resolved);
    EXPECT_NO_THROW(check_scene(read, "diffuse_core scene"));
}

TEST(ClumpProfileScene, TheSchemaRefusesUnknownProfilesAndNonPositiveScales) {
    nlohmann::json resolved = diffuse_core_scene();
    resolved["initial_conditions"]["clump"]["profile"] = "hollow";
    EXPECT_THROW(require_valid(resolved, "scene", "bad profile"), SpecError);
    resolved = diffuse_core_scene();
    resolved["gravity"]["repulsion_scale"] = 0.0;
    EXPECT_THROW(require_valid(resolved, "scene", "bad scale"), SpecError);
}

// The message names the scene, the field (pointer) and why.
std::string refusal(const Scene& scene) {
    try {
        check_scene(scene, "bad.json");
    } catch (const SpecError& error) {
        return error.what();
    }
    return "";
}

TEST(ClumpProfileScene, IsRefusedWhereItMakesNoSense) {
    Scene from_file = diffuse_core_scene();
    clump_of(from_file).file = "clump.hdf5";
    EXPECT_NE(refusal(from_file).find("bad.json: at /initial_conditions/clump/profile: "),
              std::string::npos)
        << refusal(from_file);
    EXPECT_NE(refusal(from_file).find("taken as it is"), std::string::npos);

    Scene alone = diffuse_core_scene();
    clump_of(alone).particles = 1;
    EXPECT_NE(refusal(alone).find("at /initial_conditions/clump/particles: "), std::string::npos)
        << refusal(alone);

    for (const GravityType type : {GravityType::none, GravityType::periodic}) {
        Scene other_gravity = diffuse_core_scene();
        other_gravity.gravity.type = type;
        EXPECT_NE(refusal(other_gravity).find("at /gravity/type: "), std::string::npos)
            << refusal(other_gravity);
    }

    Scene spline = diffuse_core_scene();
    spline.gravity.law = SofteningLaw::spline;
    EXPECT_NE(refusal(spline).find("at /gravity/law: "), std::string::npos) << refusal(spline);
    EXPECT_NE(refusal(spline).find("pulls the spread core back"), std::string::npos);
}

// Two particles under the run's gravity module: the Eq. 14 law at repulsion_scale x softening,
// the spline law at the softening whatever the scale.
TEST(ClumpProfileScene, TheRunsLawTakesTheScaledLength) {
    for (const SofteningLaw law : {SofteningLaw::repulsive, SofteningLaw::spline}) {
        Scene scene;
        scene.box = Box{{1.0, 1.0, 1.0}, false};
        scene.gravity.type = GravityType::clump;
        scene.gravity.softening = 0.1;
        scene.gravity.law = law;
        scene.gravity.repulsion_scale = 0.4;
        Particles particles(2);
        for (const Field field :
             {Field::position_x, Field::position_y, Field::position_z, Field::mass,
              Field::acceleration_x, Field::acceleration_y, Field::acceleration_z})
            particles.enable(field);
        const double separation = 0.05;
        particles[Field::position_x][1] = separation;
        particles[Field::mass][0] = particles[Field::mass][1] = 1.0;
        gravity::GravityModule::create(scene)->add_accelerations(particles, ActiveSet::all(2));
        // G = 1 in code units; particle 0 is pulled towards +x by g > 0.
        const double expected =
            law == SofteningLaw::repulsive
                ? gravity::RepulsiveCore{0.04, {0.2, 2.0}}.force_factor(separation) * separation
                : gravity::SplineSoftening{0.1}.force_factor(separation) * separation;
        EXPECT_DOUBLE_EQ(particles[Field::acceleration_x][0], expected);
    }
}

} // namespace
} // namespace remora
