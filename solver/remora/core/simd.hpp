#pragma once
// Where the build targets AVX-512 (F, VL and BW), a few loops over scattered data run in eight
// lanes beside their one-by-one forms, with the same bits: the neighbour search's
// (neighbour_simd.hpp) and the rank selection's counting pass (sph/rank_selection.cpp).
// REMORA_AVX512 says that the lanes are compiled in.
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
#include <immintrin.h>
#define REMORA_AVX512 1

namespace remora {

// Stores the kept lanes of v contiguously at out. Compressed in a register, then stored under
// a mask: a compressing store to memory is microcoded on AMD's Zen 4, and slower than the
// scalar loop it replaces.
inline void compress_store(double* out, __mmask8 keep, __m512d v) {
    const auto kept = static_cast<unsigned>(__builtin_popcount(keep));
    _mm512_mask_storeu_pd(out, static_cast<__mmask8>((1u << kept) - 1u),
                          _mm512_maskz_compress_pd(keep, v));
}
inline void compress_store(std::uint32_t* out, __mmask8 keep, __m256i v) {
    const auto kept = static_cast<unsigned>(__builtin_popcount(keep));
    _mm256_mask_storeu_epi32(out, static_cast<__mmask8>((1u << kept) - 1u),
                             _mm256_maskz_compress_epi32(keep, v));
}

} // namespace remora
#endif
