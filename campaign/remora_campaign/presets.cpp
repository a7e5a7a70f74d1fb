#include "remora_campaign/presets.hpp"

#include "remora/spec/schema.hpp"

namespace remora::campaign {

std::filesystem::path default_presets_file() {
    return REMORA_STUDY_PRESETS_FILE;
}

// The schema checks every field, the pointers' syntax included, so what it passes reads
// without further checks; whether a pointer is in the scene is the grid's to say, per axis.
Presets load_presets(const std::filesystem::path& file) {
    const nlohmann::json document = read_json_file(file, "presets");
    require_valid(document, "presets", file.string());
    Presets presets;
    for (const auto& [name, regime] : document.at("regimes").items())
        presets.regimes[name] = {regime.at("medium_temperature_k").get<double>(),
                                 regime.at("clump_speed_km_s").get<double>()};
    for (const auto& [name, medium] : document.at("media").items())
        presets.medium_temperatures_k[name] = medium.at("temperature_k").get<double>();
    presets.mach_scaled_times =
        document.at("mach_number").at("scaled_times").get<std::vector<std::string>>();
    for (const auto& [name, settings] : document.at("settings").items())
        presets.settings[name] = settings.at("values");
    return presets;
}

} // namespace remora::campaign
