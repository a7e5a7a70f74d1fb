// A campaign spec that "extends" another: the other's fields with its own in their place, the
// overrides merged with its own last, inherited paths relative to the file that wrote them; a
// missing base and a cycle refused, naming the files.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using remora::campaign::load_campaign;

class ExtendedSpec : public ::testing::Test {
protected:
    void SetUp() override {
        directory = fs::temp_directory_path() / ("remora_extends_" + std::to_string(getpid()));
        fs::remove_all(directory);
        fs::create_directories(directory / "derived");
        // The base names its scene relative to itself; the derived spec lives elsewhere.
        write("base.json",
              {{"name", "base"},
               {"base_scene", (fs::path(REMORA_SOURCE_DIR) / "solver/scenes/drag_mach1.json")
                                  .lexically_relative(directory)
                                  .string()},
               {"overrides",
                {{"/integrator/t_end", 1.5},
                 {"/output/snapshot_times", {0.0, 1.5}},
                 {"/sph/neighbours", 40}}},
               {"axes", {{{"name", "seed"}, {"path", "seed"}, {"values", {1, 2}}}}},
               {"jobs", 3}});
    }
    void TearDown() override { fs::remove_all(directory); }

    fs::path write(const std::string& name, const nlohmann::json& document) const {
        const fs::path file = directory / name;
        std::ofstream(file) << document.dump(2);
        return file;
    }

    fs::path directory;
};

TEST_F(ExtendedSpec, TakesTheBaseWithItsOwnFieldsAndOverridesLast) {
    const fs::path file = write(
        "derived/twin.json",
        {{"name", "twin"}, {"extends", "../base.json"}, {"overrides", {{"/sph/neighbours", 64}}}});
    const auto spec = load_campaign(file);
    EXPECT_EQ(spec.name, "twin");
    EXPECT_EQ(spec.jobs, 3);
    ASSERT_EQ(spec.axes.size(), 1u);
    EXPECT_EQ(spec.axes[0].name, "seed");
    EXPECT_EQ(spec.base_scene["sph"]["neighbours"], 64);    // its own override last
    EXPECT_EQ(spec.base_scene["integrator"]["t_end"], 1.5); // the base's kept
    EXPECT_EQ(spec.base_scene["name"], "drag_mach1");       // the base's scene path resolved
    EXPECT_EQ(remora::campaign::expand_jobs(spec).size(), 2u);
}

TEST_F(ExtendedSpec, MissingBaseIsNamed) {
    const fs::path file = write("orphan.json", {{"name", "orphan"}, {"extends", "nowhere.json"}});
    try {
        load_campaign(file);
        FAIL() << "expected a SpecError";
    } catch (const remora::SpecError& error) {
        EXPECT_NE(std::string(error.what()).find("nowhere.json"), std::string::npos)
            << error.what();
    }
}

TEST_F(ExtendedSpec, CycleIsRefused) {
    write("a.json", {{"name", "a"}, {"extends", "b.json"}});
    const fs::path file = write("b.json", {{"name", "b"}, {"extends", "a.json"}});
    try {
        load_campaign(file);
        FAIL() << "expected a SpecError";
    } catch (const remora::SpecError& error) {
        EXPECT_NE(std::string(error.what()).find("at /extends"), std::string::npos) << error.what();
    }
}

} // namespace
