#include "remora_campaign/canonical.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <type_traits>

namespace remora::campaign {
namespace {

// Key order comes from the container: nlohmann's default object_t is a std::map, which iterates
// in bytewise key order. Fail the build, not the hashes, if that ever changes.
static_assert(
    std::is_same_v<nlohmann::json::object_t, std::map<std::string, nlohmann::json, std::less<>>>,
    "canonical_dump relies on json objects iterating in sorted key order");

template <typename Number> void write_chars(Number number, std::string& out) {
    std::array<char, 64> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), number);
    out.append(buffer.data(), result.ptr);
}

void write_float(double number, std::string& out) {
    if (!std::isfinite(number))
        throw std::invalid_argument("canonical_dump: a NaN or infinity has no JSON spelling");
    // Up to 2^53 every integer is exactly representable, so the conversion loses nothing.
    constexpr double largest_exact_integer = 0x1p53;
    if (std::trunc(number) == number && std::fabs(number) <= largest_exact_integer)
        write_chars(static_cast<std::int64_t>(number), out);
    else
        write_chars(number, out);
}

void write_value(const nlohmann::json& value, std::string& out);

void write_object(const nlohmann::json& object, std::string& out) {
    out.push_back('{');
    bool first = true;
    for (const auto& [key, member] : object.items()) {
        if (!first) out.push_back(',');
        first = false;
        out += nlohmann::json(key).dump();
        out.push_back(':');
        write_value(member, out);
    }
    out.push_back('}');
}

void write_array(const nlohmann::json& array, std::string& out) {
    out.push_back('[');
    for (std::size_t i = 0; i < array.size(); ++i) {
        if (i > 0) out.push_back(',');
        write_value(array[i], out);
    }
    out.push_back(']');
}

void write_value(const nlohmann::json& value, std::string& out) {
    switch (value.type()) {
    case nlohmann::json::value_t::object:
        write_object(value, out);
        break;
    case nlohmann::json::value_t::array:
        write_array(value, out);
        break;
    case nlohmann::json::value_t::number_integer:
        write_chars(value.get<std::int64_t>(), out);
        break;
    case nlohmann::json::value_t::number_unsigned:
        write_chars(value.get<std::uint64_t>(), out);
        break;
    case nlohmann::json::value_t::number_float:
        write_float(value.get<double>(), out);
        break;
    default: // strings, booleans and null have a single spelling already
        out += value.dump();
        break;
    }
}

} // namespace

std::string canonical_dump(const nlohmann::json& value) {
    std::string out;
    write_value(value, out);
    return out;
}

std::string job_id(const nlohmann::json& resolved_scene) {
    return sha256_hex(canonical_dump(resolved_scene));
}

} // namespace remora::campaign
