#pragma once
// A job's identity: the resolved scene written in one canonical text, then hashed. Two scenes
// that mean the same thing must give the same job id however their JSON was formatted.
#include "remora/files/sha256.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace remora::campaign {

// SHA-256 of the bytes of data, as 64 lowercase hex digits (remora/files/sha256.hpp).
using remora::sha256_hex;

// The canonical text of a JSON value:
// - object keys sorted bytewise at every level, no whitespace anywhere;
// - strings, booleans and null as nlohmann writes them (UTF-8, minimal escaping);
// - a number that is mathematically an integer with |x| <= 2^53 is written as an integer
//   ("2", never "2.0"; -0 becomes "0"), whether it was parsed as an integer or a float;
// - integers stored as integers beyond 2^53 are written exactly as integers (seeds are uint64);
// - any other float is written in the shortest form that parses back to the same double
//   (std::to_chars), so "0.1", "1e-1" and "0.10" all give "0.1".
// Throws std::invalid_argument for a NaN or an infinity, which have no JSON spelling.
std::string canonical_dump(const nlohmann::json& value);

// sha256_hex(canonical_dump(resolved_scene)).
std::string job_id(const nlohmann::json& resolved_scene);

} // namespace remora::campaign
