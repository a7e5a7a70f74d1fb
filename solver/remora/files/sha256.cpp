#include "remora/files/sha256.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace remora {
namespace {

using Word = std::uint32_t;
constexpr std::size_t block_bytes = 64;

// FIPS 180-4, section 4.2.2: the first 32 bits of the fractional parts of the cube roots of
// the first 64 primes.
constexpr std::array<Word, 64> round_constants = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

Word load_big_endian(const unsigned char* bytes) {
    return (Word{bytes[0]} << 24) | (Word{bytes[1]} << 16) | (Word{bytes[2]} << 8) | Word{bytes[3]};
}

std::array<Word, 64> message_schedule(const unsigned char* block) {
    std::array<Word, 64> schedule{};
    for (std::size_t t = 0; t < 16; ++t)
        schedule[t] = load_big_endian(block + 4 * t);
    for (std::size_t t = 16; t < 64; ++t) {
        const Word back15 = schedule[t - 15];
        const Word back2 = schedule[t - 2];
        const Word sigma0 = std::rotr(back15, 7) ^ std::rotr(back15, 18) ^ (back15 >> 3);
        const Word sigma1 = std::rotr(back2, 17) ^ std::rotr(back2, 19) ^ (back2 >> 10);
        schedule[t] = schedule[t - 16] + sigma0 + schedule[t - 7] + sigma1;
    }
    return schedule;
}

// Section 6.2.2, steps 2 to 4, for one 512-bit block.
void compress(std::array<Word, 8>& state, const unsigned char* block) {
    const std::array<Word, 64> schedule = message_schedule(block);
    auto [a, b, c, d, e, f, g, h] = state;
    for (std::size_t t = 0; t < 64; ++t) {
        const Word big_sigma1 = std::rotr(e, 6) ^ std::rotr(e, 11) ^ std::rotr(e, 25);
        const Word choose = (e & f) ^ (~e & g);
        const Word temporary1 = h + big_sigma1 + choose + round_constants[t] + schedule[t];
        const Word big_sigma0 = std::rotr(a, 2) ^ std::rotr(a, 13) ^ std::rotr(a, 22);
        const Word majority = (a & b) ^ (a & c) ^ (b & c);
        h = g;
        g = f;
        f = e;
        e = d + temporary1;
        d = c;
        c = b;
        b = a;
        a = temporary1 + big_sigma0 + majority;
    }
    const std::array<Word, 8> worked = {a, b, c, d, e, f, g, h};
    for (std::size_t i = 0; i < state.size(); ++i)
        state[i] += worked[i];
}

// Compresses every whole block of data; returns how many bytes that took.
std::size_t compress_blocks(std::array<Word, 8>& state, std::string_view data) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    std::size_t offset = 0;
    for (; offset + block_bytes <= data.size(); offset += block_bytes)
        compress(state, bytes + offset);
    return offset;
}

} // namespace

Sha256& Sha256::update(std::string_view data) {
    length_ += data.size();
    if (!pending_.empty()) {
        const std::size_t taken = std::min(block_bytes - pending_.size(), data.size());
        pending_.append(data.substr(0, taken));
        data.remove_prefix(taken);
        if (pending_.size() < block_bytes) return *this;
        compress_blocks(state_, pending_);
        pending_.clear();
    }
    pending_.assign(data.substr(compress_blocks(state_, data)));
    return *this;
}

// Section 5.1.1: the bytes left over, then 0x80, zeros, and the message length in bits as a
// big-endian 64-bit number; one or two blocks long.
std::string Sha256::hex_digest() {
    std::string tail = std::move(pending_);
    tail.push_back(static_cast<char>(0x80));
    while (tail.size() % block_bytes != block_bytes - 8)
        tail.push_back('\0');
    const std::uint64_t bit_length = length_ * 8;
    for (int shift = 56; shift >= 0; shift -= 8)
        tail.push_back(static_cast<char>((bit_length >> shift) & 0xff));
    compress_blocks(state_, tail);
    static constexpr std::string_view digits = "0123456789abcdef";
    std::string hex;
    for (const Word word : state_)
        for (int shift = 28; shift >= 0; shift -= 4)
            hex.push_back(digits[(word >> shift) & 0xf]);
    return hex;
}

std::string sha256_hex(std::string_view data) {
    return Sha256().update(data).hex_digest();
}

std::string sha256_file_hex(const std::filesystem::path& file) {
    std::ifstream stream(file, std::ios::binary);
    if (!stream)
        throw std::runtime_error("cannot read " + file.string() + ": " + std::strerror(errno));
    Sha256 hash;
    // 64 KiB reads reach the disk's speed; a larger buffer only costs its zeroing on every call,
    // which dominated the ingest of small run directories.
    std::vector<char> buffer(1 << 16);
    while (stream.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) ||
           stream.gcount() > 0)
        hash.update(std::string_view(buffer.data(), static_cast<std::size_t>(stream.gcount())));
    if (stream.bad()) throw std::runtime_error("cannot read " + file.string());
    return hash.hex_digest();
}

} // namespace remora
