// libFuzzer target: a campaign spec as the manager reads it (file -> schema -> base scene with
// overrides -> axes -> every grid point's scene validated), written to a file two levels below
// the repository root so that the shipped specs' "../../solver/scenes/..." base scenes
// resolve. Bad input must end in a SpecError or std::invalid_argument naming the problem; any
// other exception, or a crash, is a finding.
#include "remora/spec/schema.hpp"
#include "remora_campaign/campaign_spec.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file = [] {
        const std::filesystem::path directory = REMORA_FUZZ_WORK_DIR;
        std::filesystem::create_directories(directory);
        return directory / "spec.json";
    }();
    {
        std::ofstream stream(file, std::ios::binary | std::ios::trunc);
        stream.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        const remora::campaign::CampaignSpec spec = remora::campaign::load_campaign(file);
        remora::campaign::expand_jobs(spec);
    } catch (const remora::SpecError&) {
        return 0;
    } catch (const std::invalid_argument&) {
        return 0;
    }
    return 0;
}
