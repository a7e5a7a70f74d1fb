#pragma once
// Where the build targets AVX-512 (F, VL and BW), a few loops over scattered data run in eight
// lanes beside their one-by-one forms, with the same bits: the neighbour search's
// (neighbour_simd.hpp), the rank selection's counting pass and its ranks of a small band
// (sph/rank_selection.cpp) and the force loop's pack (sph/neighbour_pack.hpp).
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

// minimum_image (box.hpp) in eight lanes, with its bits: a masked subtraction leaves a lane
// as its "- 0.0" does.
inline __m512d minimum_image_avx512(__m512d d, __m512d length, __m512d threshold) {
    d = _mm512_mask_sub_pd(d, _mm512_cmp_pd_mask(d, threshold, _CMP_GT_OQ), d, length);
    const __m512d negative_threshold = _mm512_sub_pd(_mm512_setzero_pd(), threshold);
    return _mm512_mask_add_pd(d, _mm512_cmp_pd_mask(d, negative_threshold, _CMP_LT_OQ), d, length);
}

// Four doubles from each of eight places, row(k)[0..3] (32-byte aligned), transposed so that
// lane k of column[c] is row(k)[c]. Each row is one aligned 32-byte load: where eight gathers cost
// a scattered load per value, this costs one per row (results/bench.md).
struct Columns4 {
    __m512d column[4];
};
template <class Row> [[gnu::always_inline]] inline Columns4 transpose_rows(const Row& row) {
    auto two = [&](int k) {
        return _mm512_mask_broadcast_f64x4(
            _mm512_maskz_broadcast_f64x4(0x0F, _mm256_load_pd(row(k))), 0xF0,
            _mm256_load_pd(row(k + 1)));
    };
    // ab = [a0 a1 a2 a3 b0 b1 b2 b3], cd likewise; unpacklo(ab, cd) = [a0 c0 a2 c2 b0 d0 b2 d2].
    const __m512d ab = two(0), cd = two(2), ef = two(4), gh = two(6);
    const __m512d even_abcd = _mm512_maskz_unpacklo_pd(0xFF, ab, cd);
    const __m512d odd_abcd = _mm512_maskz_unpackhi_pd(0xFF, ab, cd);
    const __m512d even_efgh = _mm512_maskz_unpacklo_pd(0xFF, ef, gh);
    const __m512d odd_efgh = _mm512_maskz_unpackhi_pd(0xFF, ef, gh);
    const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13);
    const __m512i second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
    return {{_mm512_permutex2var_pd(even_abcd, first, even_efgh),
             _mm512_permutex2var_pd(odd_abcd, first, odd_efgh),
             _mm512_permutex2var_pd(even_abcd, second, even_efgh),
             _mm512_permutex2var_pd(odd_abcd, second, odd_efgh)}};
}

} // namespace remora
#endif
