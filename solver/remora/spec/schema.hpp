#pragma once
// JSON Schema validation of every document that enters a binary. The schemas are embedded
// from schemas/*.schema.json at build time, so the binaries work from any directory.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace remora {

// The embedded schema text, by name ("scene", "result", ...). Throws std::out_of_range.
std::string_view embedded_schema(std::string_view name);

struct SchemaViolation {
    std::string pointer; // JSON pointer into the document, "" for the root
    std::string reason;
};

// Returns every violation of the named schema; empty when the document is valid.
std::vector<SchemaViolation> validate(const nlohmann::json& document, std::string_view schema_name);

// A document that cannot be used: carries the message for the user (file, pointer, reason).
class SpecError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads and parses a JSON document; what names it in errors ("scene", "campaign").
// Throws SpecError for a file that cannot be read or is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

// Parses JSON text; throws SpecError naming source when it is not JSON or holds a number
// beyond the range of a double.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

// Throws SpecError naming the source and the first violations when the document is invalid.
void require_valid(const nlohmann::json& document, std::string_view schema_name,
                   const std::string& source);

} // namespace remora
