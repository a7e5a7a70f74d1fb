#pragma once
// Reading a scene from disk: parse, validate against the schema, fill defaults, check what a
// schema cannot express. Every failure is a SpecError naming the file, the field and the reason.
#include "remora/spec/scene.hpp"

#include <filesystem>

namespace remora {

Scene load_scene(const std::filesystem::path& file);

// The schema check of a scene document, with renamed values refused by their new names.
// Throws SpecError.
void require_valid_scene(const nlohmann::json& document, const std::string& source);

// The checks beyond the schema (ranges that depend on other fields). Throws SpecError.
void check_scene(const Scene& scene, const std::string& source);

} // namespace remora
