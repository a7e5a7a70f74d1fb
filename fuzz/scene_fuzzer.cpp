// libFuzzer target: a scene document as the solver reads it (text -> JSON -> schema -> Scene ->
// cross-field checks, the path of load_scene). Bad input must end in a parse error or a
// SpecError naming the field; any other exception, or a crash, is a finding (the first:
// a number beyond double's range escaped the JSON reader, corpus/scene/number_overflow.json).
#include "remora/spec/scene_file.hpp"
#include "remora/spec/schema.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const nlohmann::json document = remora::parse_json_text(text, "fuzz input");
        remora::require_valid_scene(document, "fuzz input");
        const remora::Scene scene = document.get<remora::Scene>();
        remora::check_scene(scene, "fuzz input");
    } catch (const remora::SpecError&) {
        return 0;
    }
    return 0;
}
