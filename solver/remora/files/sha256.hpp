#pragma once
// SHA-256 (FIPS 180-4), shared by the solver (the manifest of a run directory) and the campaign
// manager (job ids, and checking that manifest). Hand-written so that neither needs a crypto
// library; the test vectors are in tests/campaign/test_canonical.cpp.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace remora {

// Fed in pieces of any size, so that a snapshot of gigabytes is hashed without being read whole.
class Sha256 {
public:
    Sha256& update(std::string_view data);
    // 64 lowercase hex digits. The hash is finished: update must not be called again.
    std::string hex_digest();

private:
    std::array<std::uint32_t, 8> state_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                        0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::string pending_; // the bytes of an unfinished block
    std::uint64_t length_ = 0;
};

// SHA-256 of the bytes of data, as 64 lowercase hex digits.
std::string sha256_hex(std::string_view data);

// SHA-256 of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& file);

} // namespace remora
