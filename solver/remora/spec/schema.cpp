#include "remora/spec/schema.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <utility>

namespace remora {

namespace generated {
extern const std::pair<std::string_view, std::string_view> schemas[];
extern const unsigned schema_count;
} // namespace generated

std::string_view embedded_schema(std::string_view name) {
    for (unsigned i = 0; i < generated::schema_count; ++i)
        if (generated::schemas[i].first == name) return generated::schemas[i].second;
    throw std::out_of_range("no embedded schema named '" + std::string(name) + "'");
}

namespace {

// Parsed schemas are built once per process.
const valijson::Schema& parsed_schema(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<valijson::Schema>, std::less<>> cache;
    const std::lock_guard lock(mutex);
    if (auto found = cache.find(name); found != cache.end()) return *found->second;
    const auto document = nlohmann::json::parse(embedded_schema(name));
    auto schema = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    parser.populateSchema(adapter, *schema);
    return *cache.emplace(std::string(name), std::move(schema)).first->second;
}

// valijson reports a location as {"<root>", "[box]", "[size]", "[0]"}; users read pointers.
std::string json_pointer(const std::vector<std::string>& context) {
    std::string pointer;
    for (const auto& element : context) {
        if (element.size() < 2 || element.front() != '[' || element.back() != ']') continue;
        std::string token = element.substr(1, element.size() - 2);
        if (token.size() >= 2 && token.front() == '"' && token.back() == '"')
            token = token.substr(1, token.size() - 2);
        pointer += "/" + token;
    }
    return pointer;
}

} // namespace

std::vector<SchemaViolation> validate(const nlohmann::json& document,
                                      std::string_view schema_name) {
    valijson::Validator validator(valijson::Validator::kStrongTypes);
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(document);
    std::vector<SchemaViolation> violations;
    if (validator.validate(parsed_schema(schema_name), adapter, &results)) return violations;
    valijson::ValidationResults::Error error;
    while (results.popError(error))
        violations.push_back({json_pointer(error.context), error.description});
    return violations;
}

nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what) {
    std::ifstream stream(file);
    if (!stream) throw SpecError(file.string() + ": cannot open the " + what + " file");
    std::ostringstream text;
    text << stream.rdbuf();
    return parse_json_text(text.str(), file.string());
}

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
        // A syntax error, or a number beyond double's range (out_of_range.406, found by
        // fuzz/scene_fuzzer), which the parser reports as another kind of exception.
        throw SpecError(source + ": malformed JSON: " + error.what());
    }
}

void require_valid(const nlohmann::json& document, std::string_view schema_name,
                   const std::string& source) {
    auto violations = validate(document, schema_name);
    if (violations.empty()) return;
    // The deepest violation is the most specific; valijson lists enclosing ones too.
    auto depth = [](const SchemaViolation& v) {
        return std::count(v.pointer.begin(), v.pointer.end(), '/');
    };
    std::stable_sort(violations.begin(), violations.end(),
                     [&](const auto& a, const auto& b) { return depth(a) > depth(b); });
    std::ostringstream message;
    message << source << ": does not match the " << schema_name << " schema";
    std::size_t shown = 0;
    for (const auto& violation : violations) {
        if (shown++ == 8) break;
        message << "\n  at " << (violation.pointer.empty() ? "/" : violation.pointer) << ": "
                << violation.reason;
    }
    throw SpecError(message.str());
}

} // namespace remora
