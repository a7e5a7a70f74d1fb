// The grid's presets as data (study/presets.json): the shipped file holds the study's Table 1
// (study/campaigns/paper/table1.json), a campaign may name presets of its own, and a presets
// file with a bad field is refused, naming the file and the field.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"
#include "remora_campaign/presets.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace remora::campaign {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_document(const fs::path& file) {
    std::ifstream stream(file);
    return json::parse(stream);
}

// The study's Table 1 as the repository keeps it beside Tables 2 and 3.
json table1() {
    return read_document(fs::path(REMORA_CAMPAIGN_SPECS_DIR) / "paper/table1.json");
}

double table1_temperature(const json& table, const std::string& medium) {
    return table.at("media").at(medium).at("temperature").get<double>();
}

double table1_speed(const json& table, const std::string& clump) {
    return table.at("clumps").at(clump).at("initial_velocity").get<double>();
}

TEST(ShippedPresets, RegimesAndMediaAreTable1s) {
    const json table = table1();
    const Presets presets = load_presets(default_presets_file());
    EXPECT_EQ(presets.regimes.size(), table.at("regimes").size());
    for (const auto& [name, regime] : table.at("regimes").items()) {
        ASSERT_TRUE(presets.regimes.contains(name)) << name;
        EXPECT_EQ(presets.regimes.at(name).medium_temperature_k,
                  table1_temperature(table, regime.at("medium")))
            << name;
        EXPECT_EQ(presets.regimes.at(name).clump_speed_km_s,
                  table1_speed(table, regime.at("clump")))
            << name;
    }
    EXPECT_EQ(presets.medium_temperatures_k.size(), table.at("media").size());
    for (const auto& [name, medium] : table.at("media").items()) {
        ASSERT_TRUE(presets.medium_temperatures_k.contains(name)) << name;
        EXPECT_EQ(presets.medium_temperatures_k.at(name), medium.at("temperature").get<double>());
    }
}

// The jobs the shipped campaigns expand into carry Table 1's media and speeds.
TEST(ShippedPresets, TheStudysJobsHaveTable1sMediaAndSpeeds) {
    const json table = table1();
    const fs::path campaigns(REMORA_CAMPAIGN_SPECS_DIR);
    for (const Job& job : expand_jobs(load_campaign(campaigns / "table2.json"))) {
        const json& regime = table.at("regimes").at(job.coordinates.at("mach").get<std::string>());
        const json& conditions = job.scene.at("initial_conditions");
        EXPECT_EQ(conditions.at("medium").at("temperature"),
                  table1_temperature(table, regime.at("medium")))
            << job.coordinates;
        EXPECT_EQ(conditions.at("clump").at("velocity"),
                  json::array({table1_speed(table, regime.at("clump")), 0.0, 0.0}))
            << job.coordinates;
    }
    for (const Job& job : expand_jobs(load_campaign(campaigns / "mach_scan.json"))) {
        EXPECT_EQ(job.scene.at("initial_conditions").at("medium").at("temperature"),
                  table1_temperature(table, job.coordinates.at("medium")))
            << job.coordinates;
    }
}

class PresetsFile : public ::testing::Test {
protected:
    void SetUp() override {
        directory = fs::temp_directory_path() / ("remora_presets_" + std::to_string(getpid()));
        fs::remove_all(directory);
        fs::create_directories(directory / "derived");
    }
    void TearDown() override { fs::remove_all(directory); }

    fs::path write(const std::string& name, const json& document) const {
        const fs::path file = directory / name;
        std::ofstream(file) << document.dump(2);
        return file;
    }

    // A Mach 1 campaign here, reading the presets file given, if any.
    fs::path write_campaign(const std::string& name, const std::string& presets) const {
        json campaign = {
            {"name", name},
            {"base_scene",
             (fs::path(REMORA_SOURCE_DIR) / "solver/scenes/drag_mach1.json").string()},
            {"axes", {{{"name", "mach"}, {"path", "regime"}, {"values", {"mach_1"}}}}}};
        if (!presets.empty()) campaign["presets"] = presets;
        return write(name + ".json", campaign);
    }

    // The SpecError's message for the shipped presets with one edit, or "" if none is thrown.
    std::string refusal(const std::function<void(json&)>& edit) const {
        json document = read_document(default_presets_file());
        edit(document);
        const fs::path file = write("edited.json", document);
        try {
            load_presets(file);
        } catch (const SpecError& error) {
            return error.what();
        }
        return "";
    }

    fs::path directory;
};

TEST_F(PresetsFile, ABadFieldIsRefusedNamingTheFileAndTheField) {
    const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
        {[](json& document) { document["regimes"]["mach_2"]["clump_speed_km_s"] = "fast"; },
         "/regimes/mach_2/clump_speed_km_s"},
        {[](json& document) { document["media"]["hot"]["temperature_k"] = -1e7; },
         "/media/hot/temperature_k"},
        {[](json& document) { document["media"]["hot"]["temperature"] = 1e7; }, "/media/hot"},
        {[](json& document) { document["mach_number"]["scaled_times"][0] = "integrator/t_end"; },
         "/mach_number/scaled_times/0"},
        {[](json& document) { document["settings"]["fast"]["values"]["courant"] = 0.6; },
         "/settings/fast/values"},
        {[](json& document) { document.erase("media"); }, "media"}};
    const std::string file = (directory / "edited.json").string();
    for (const auto& [edit, field] : cases) {
        const std::string message = refusal(edit);
        EXPECT_NE(message.find(file), std::string::npos) << message;
        EXPECT_NE(message.find(field), std::string::npos) << field << ": " << message;
    }
}

TEST_F(PresetsFile, ACampaignsMissingPresetsFileIsNamed) {
    const fs::path campaign = write_campaign("orphan", "nowhere.json");
    try {
        load_campaign(campaign);
        FAIL() << "expected a SpecError";
    } catch (const SpecError& error) {
        EXPECT_NE(std::string(error.what()).find((directory / "nowhere.json").string()),
                  std::string::npos)
            << error.what();
    }
}

// A campaign's own presets change its scenes, and so its jobs, where they differ from the
// study's; a spec that extends it inherits them, relative to the file that named them.
TEST_F(PresetsFile, ACampaignsOwnPresetsChangeARegimesTemperature) {
    json custom = read_document(default_presets_file());
    custom["regimes"]["mach_1"]["medium_temperature_k"] = 2e7;
    write("custom.json", custom);
    const Job study = expand_jobs(load_campaign(write_campaign("study", ""))).at(0);
    const Job own = expand_jobs(load_campaign(write_campaign("own", "custom.json"))).at(0);
    const json::json_pointer temperature("/initial_conditions/medium/temperature");
    EXPECT_EQ(study.scene.at(temperature), 1e7);
    EXPECT_EQ(own.scene.at(temperature), 2e7);
    json expected = study.scene;
    expected[temperature] = 2e7;
    EXPECT_EQ(own.scene, expected);
    EXPECT_NE(own.id, study.id);

    const fs::path twin =
        write("derived/twin.json", {{"name", "twin"}, {"extends", "../own.json"}});
    EXPECT_EQ(expand_jobs(load_campaign(twin)).at(0).id, own.id);
}

} // namespace
} // namespace remora::campaign
