#pragma once
// The grid's named presets as data (schemas/presets.schema.json; the study's are
// study/presets.json): what each regime, medium and settings name writes into a scene, and
// which times a mach_number axis rescales. Read once per campaign and handed to expand().
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace remora::campaign {

struct Regime {
    double medium_temperature_k;
    double clump_speed_km_s;
};

struct Presets {
    std::map<std::string, Regime, std::less<>> regimes;
    std::map<std::string, double, std::less<>> medium_temperatures_k;
    std::vector<std::string> mach_scaled_times;                  // JSON pointers into the scene
    std::map<std::string, nlohmann::json, std::less<>> settings; // name -> {pointer: value}
};

// The study's presets file, study/presets.json in the source tree.
std::filesystem::path default_presets_file();

// Throws remora::SpecError naming the file, the field and the reason.
Presets load_presets(const std::filesystem::path& file);

} // namespace remora::campaign
