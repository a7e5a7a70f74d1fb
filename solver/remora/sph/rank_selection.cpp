#include "remora/sph/rank_selection.hpp"

#include "remora/core/simd.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace remora {

namespace {

// The selection over every counted distance, when the band misses the rank.
std::optional<double> select_among_all(std::span<const double> distances,
                                       std::span<const double> weights, std::size_t rank,
                                       std::vector<double>& counted) {
    counted.clear();
    for (std::size_t k = 0; k < distances.size(); ++k)
        if (weights.empty() || weights[k] > 0.0) counted.push_back(distances[k]);
    if (counted.size() < rank) return std::nullopt;
    const auto nth = counted.begin() + static_cast<std::ptrdiff_t>(rank - 1);
    std::nth_element(counted.begin(), nth, counted.end());
    return *nth;
}

// The band's ranks: each value's rank among them counted, ties broken by place, and the value of
// the rank wanted taken, with no branch on the data. The band holds about four values (the drag
// scenes' mean), where an insertion sort had branched on every comparison of values in no
// order, and taken 4% of the stirred box's step more (results/bench.md).
#ifdef REMORA_AVX512
// Up to eight values, all ranked at once in eight lanes: a fixed eight rounds, each lane's
// value against one other's. The lanes beyond the band hold +infinity, which is below nothing
// and ranks after every lane. GCC's own vectorisation of the loop below spent more on its
// prologue and tails, at so few values, than on the ranks (results/bench.md).
double nth_of_eight(std::span<const double> band, std::size_t position) {
    const auto valid = static_cast<__mmask8>((1u << band.size()) - 1u);
    const __m512d values = _mm512_mask_loadu_pd(
        _mm512_set1_pd(std::numeric_limits<double>::infinity()), valid, band.data());
    const __m512i one = _mm512_set1_epi64(1);
    __m512i rank = _mm512_setzero_si512();
    for (unsigned b = 0; b < 8; ++b) {
        const __m512d other = _mm512_maskz_permutexvar_pd(0xFF, _mm512_set1_epi64(b), values);
        // The lanes a that value b ranks below: smaller, or equal and before a.
        const auto after_b = static_cast<__mmask8>(0xFEu << b);
        const __mmask8 below = _mm512_cmp_pd_mask(other, values, _CMP_LT_OQ) |
                               _mm512_mask_cmp_pd_mask(after_b, other, values, _CMP_EQ_OQ);
        rank = _mm512_mask_add_epi64(rank, below, rank, one);
    }
    const __mmask8 wanted = _mm512_mask_cmpeq_epi64_mask(
        valid, rank, _mm512_set1_epi64(static_cast<long long>(position)));
    // No lane when the values are not ordered (a NaN), as the loop below then finds none.
    return wanted != 0 ? band[static_cast<std::size_t>(__builtin_ctz(wanted))] : 0.0;
}
#endif

// The (position + 1)-th smallest of the band: the same value as std::nth_element's.
double nth_of_band(std::span<double> band, std::size_t position) {
    constexpr std::size_t small_band = 16;
#ifdef REMORA_AVX512
    if (band.size() <= 8) return nth_of_eight(band, position);
#endif
    if (band.size() > small_band) {
        const auto nth = band.begin() + static_cast<std::ptrdiff_t>(position);
        std::nth_element(band.begin(), nth, band.end());
        return *nth;
    }
    const double* __restrict value = band.data();
    double found = 0.0;
    for (std::size_t a = 0; a < band.size(); ++a) {
        std::size_t rank = 0;
        for (std::size_t b = 0; b < band.size(); ++b)
            rank += (value[b] < value[a]) | ((value[b] == value[a]) & (b < a));
        found = rank == position ? value[a] : found;
    }
    return found;
}

struct BandCount {
    std::size_t below = 0, inside = 0, counted = 0;
};

// The counting pass: how many counted distances lie below [low, high), how many in it (copied
// to band in list order) and how many are counted.
BandCount count_band(std::span<const double> distances, std::span<const double> weights, double low,
                     double high, double* __restrict band) {
    const double* __restrict r = distances.data();
    const double* __restrict weight = weights.data();
    const std::size_t size = distances.size();
    std::size_t below_low = 0, in_band = 0, counted = 0;
#ifdef REMORA_AVX512
    // Eight distances a step: the same counts, and the band in the same order.
    const __m512d low_lanes = _mm512_set1_pd(low), high_lanes = _mm512_set1_pd(high);
    for (std::size_t k = 0; k < size; k += 8) {
        const auto valid = static_cast<__mmask8>((1u << (size - k < 8 ? size - k : 8)) - 1u);
        const __m512d distance = _mm512_maskz_loadu_pd(valid, r + k);
        const __mmask8 counts =
            weights.empty()
                ? valid
                : _mm512_mask_cmp_pd_mask(valid, _mm512_maskz_loadu_pd(valid, weight + k),
                                          _mm512_setzero_pd(), _CMP_GT_OQ);
        const __mmask8 inside = _mm512_mask_cmp_pd_mask(
            _mm512_mask_cmp_pd_mask(counts, distance, low_lanes, _CMP_GE_OQ), distance, high_lanes,
            _CMP_LT_OQ);
        compress_store(band + in_band, inside, distance);
        in_band += static_cast<unsigned>(__builtin_popcount(inside));
        below_low += static_cast<unsigned>(
            __builtin_popcount(_mm512_mask_cmp_pd_mask(counts, distance, low_lanes, _CMP_LT_OQ)));
        counted += static_cast<unsigned>(__builtin_popcount(counts));
    }
#else
    // One branch-free pass: each distance is written to the band and kept only when it lies in
    // [low, high), so that no branch depends on the data.
    for (std::size_t k = 0; k < size; ++k) {
        const std::size_t counts = weights.empty() || weight[k] > 0.0 ? 1 : 0;
        band[in_band] = r[k];
        in_band += counts & (r[k] >= low) & (r[k] < high);
        below_low += counts & (r[k] < low);
        counted += counts;
    }
#endif
    return {below_low, in_band, counted};
}

} // namespace

std::optional<double> nth_smallest(std::span<const double> distances,
                                   std::span<const double> weights, std::size_t rank,
                                   double guess) {
    thread_local std::vector<double> scratch; // reused, never shrunk
    if (rank == 0) return std::nullopt;
    if (scratch.size() < distances.size()) scratch.resize(distances.size() + distances.size() / 2);
    for (const double half_width : {rank_band, wide_rank_band}) {
        const BandCount count = count_band(distances, weights, guess * (1.0 - half_width),
                                           guess * (1.0 + half_width), scratch.data());
        if (count.counted < rank) return std::nullopt;
        // The rank-th smallest overall is the (rank - below)-th smallest in the band.
        if (count.below < rank && rank <= count.below + count.inside)
            return nth_of_band({scratch.data(), count.inside}, rank - count.below - 1);
    }
    return select_among_all(distances, weights, rank, scratch);
}

} // namespace remora
