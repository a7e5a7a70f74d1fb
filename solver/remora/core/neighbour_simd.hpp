#pragma once
// The neighbour search's three loops, each in a one-by-one form and, where the build targets
// AVX-512, in eight lanes:
// - the gather keeps the particles of a nearby cell (their positions read in cell order,
//   CellOrderedColumns in neighbours.hpp) that lie within the search radius of a cell's box;
// - the list build keeps, of one particle's candidates, those within its support, with their
//   distances, and apart those of them that lie outside the candidate's own support;
// - the list's distance pass measures a particle's distances to its listed neighbours, from
//   position records (PositionRecord), each one load, transposed into lanes.
// A loop that keeps its items one at a time is a chain of dependent stores, and GCC neither
// gathers under this machine's tuning nor vectorises a square root that may set errno; the
// lanes load, compress and take eight roots at once. Both forms give the same items in the
// same order with the same bits (tests/unit/test_neighbour_simd.cpp).
#include "remora/core/box.hpp"
#include "remora/core/simd.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace remora {

// The particles order[begin, end) of one cell, their positions and a column beside them read
// at x[k] and so on, in cell order (CellOrderedColumns): each particle's list reach R_j in the
// list build, null (not copied) in the smoothing-length search.
struct CellParticles {
    const std::uint32_t* order;
    std::uint32_t begin, end;
    const double *x, *y, *z, *reach;
};

// The box that candidates are kept near: per axis its centre, half side, the periodic length
// and minimum_image's threshold (infinite in open space).
struct NearBox {
    double centre[3], half_size[3], length[3], threshold[3];
    double radius_squared; // kept when the squared distance to the box is below it
};

struct GatheredCandidates {
    std::uint32_t* index;
    double *x, *y, *z, *reach;
};

// The distance from the box along one axis: minimum_image's arithmetic, then
// max(|offset| - half side, 0).
inline double gap_to_box(double coordinate, const NearBox& box, int axis) {
    const double offset =
        minimum_image(coordinate - box.centre[axis], box.length[axis], box.threshold[axis]);
    return std::max(std::abs(offset) - box.half_size[axis], 0.0);
}

// Appends to out the cell's particles within the radius of the box; returns how many. out
// has room for all of the cell's particles.
inline std::size_t gather_near_box_one_by_one(const CellParticles& in, const NearBox& box,
                                              const GatheredCandidates& out) {
    std::size_t slot = 0;
    for (std::uint32_t k = in.begin; k < in.end; ++k) {
        out.index[slot] = in.order[k];
        out.x[slot] = in.x[k];
        out.y[slot] = in.y[k];
        out.z[slot] = in.z[k];
        if (in.reach) out.reach[slot] = in.reach[k];
        const double gx = gap_to_box(in.x[k], box, 0), gy = gap_to_box(in.y[k], box, 1),
                     gz = gap_to_box(in.z[k], box, 2);
        slot += gx * gx + gy * gy + gz * gz < box.radius_squared ? 1 : 0;
    }
    return slot;
}

#ifdef REMORA_AVX512
// gap_to_box in eight lanes, with the same bits: max(0, v) returns v for v = -0 or NaN, as
// std::max(v, 0) does.
inline __m512d gap_to_box_avx512(__m512d coordinate, const NearBox& box, int axis) {
    const __m512d offset =
        minimum_image_avx512(_mm512_sub_pd(coordinate, _mm512_set1_pd(box.centre[axis])),
                             _mm512_set1_pd(box.length[axis]), _mm512_set1_pd(box.threshold[axis]));
    // The maskz form: the plain one leaves lanes undefined, which GCC warns of.
    return _mm512_maskz_max_pd(
        0xFF, _mm512_setzero_pd(),
        _mm512_sub_pd(_mm512_abs_pd(offset), _mm512_set1_pd(box.half_size[axis])));
}

inline std::size_t gather_near_box_avx512(const CellParticles& in, const NearBox& box,
                                          const GatheredCandidates& out) {
    const __m512d radius_squared = _mm512_set1_pd(box.radius_squared);
    std::size_t slot = 0;
    for (std::uint32_t k = in.begin; k < in.end; k += 8) {
        const std::uint32_t lanes = in.end - k < 8 ? in.end - k : 8;
        const auto valid = static_cast<__mmask8>((1u << lanes) - 1u);
        const __m256i j = _mm256_maskz_loadu_epi32(valid, in.order + k);
        const __m512d x = _mm512_maskz_loadu_pd(valid, in.x + k);
        const __m512d y = _mm512_maskz_loadu_pd(valid, in.y + k);
        const __m512d z = _mm512_maskz_loadu_pd(valid, in.z + k);
        const __m512d gx = gap_to_box_avx512(x, box, 0), gy = gap_to_box_avx512(y, box, 1),
                      gz = gap_to_box_avx512(z, box, 2);
        const __m512d gap_squared = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(gx, gx), _mm512_mul_pd(gy, gy)), _mm512_mul_pd(gz, gz));
        const auto keep = static_cast<__mmask8>(
            valid & _mm512_cmp_pd_mask(gap_squared, radius_squared, _CMP_LT_OQ));
        compress_store(out.index + slot, keep, j);
        compress_store(out.x + slot, keep, x);
        compress_store(out.y + slot, keep, y);
        compress_store(out.z + slot, keep, z);
        if (in.reach)
            compress_store(out.reach + slot, keep, _mm512_maskz_loadu_pd(keep, in.reach + k));
        slot += static_cast<unsigned>(__builtin_popcount(keep));
    }
    return slot;
}

#endif

// The gather's filter: the AVX-512 form where the build targets it, else the loop.
inline std::size_t gather_near_box(const CellParticles& in, const NearBox& box,
                                   const GatheredCandidates& out) {
#ifdef REMORA_AVX512
    return gather_near_box_avx512(in, box, out);
#else
    return gather_near_box_one_by_one(in, box, out);
#endif
}

struct CandidateColumns {
    const std::uint32_t* index;
    const double* distance_squared;
    const double* reach; // R_j
    std::size_t count;
};

struct KeptPairs {
    std::uint32_t* index;
    double* distance; // |r|: the same bits as distances_from_particle gives, since the
                      // candidates' squares are Box::separation's
    // The kept pairs that lie outside the candidate's own reach, r^2 >= R_j^2, again: i is
    // only a scatter neighbour of those j, and the union adds it to their lists.
    std::uint32_t* scatter_index;
    double* scatter_distance;
};

struct KeptCounts {
    std::size_t kept = 0, scatter = 0;
};

// Keeps candidate k when r_k^2 < support_squared and it is not self, and apart those with
// r_k >= R_k. out has room for every candidate in both streams.
inline KeptCounts keep_candidates_one_by_one(const CandidateColumns& in, std::uint32_t self,
                                             double support_squared, const KeptPairs& out) {
    KeptCounts counts;
    for (std::size_t k = 0; k < in.count; ++k) {
        const std::uint32_t j = in.index[k];
        const double r_squared = in.distance_squared[k];
        // Every candidate is written and only the kept ones are advanced past: no branch.
        const std::size_t kept = (r_squared < support_squared) & (j != self);
        out.index[counts.kept] = j;
        out.distance[counts.kept] = r_squared;
        out.scatter_index[counts.scatter] = j;
        out.scatter_distance[counts.scatter] = r_squared;
        counts.kept += kept;
        counts.scatter += kept & (r_squared >= in.reach[k] * in.reach[k]);
    }
    // The square roots of the kept pairs only.
    for (std::size_t k = 0; k < counts.kept; ++k)
        out.distance[k] = std::sqrt(out.distance[k]);
    for (std::size_t k = 0; k < counts.scatter; ++k)
        out.scatter_distance[k] = std::sqrt(out.scatter_distance[k]);
    return counts;
}

#ifdef REMORA_AVX512
inline KeptCounts keep_candidates_avx512(const CandidateColumns& in, std::uint32_t self,
                                         double support_squared, const KeptPairs& out) {
    const __m512d support = _mm512_set1_pd(support_squared);
    const __m256i self_index = _mm256_set1_epi32(static_cast<int>(self));
    KeptCounts counts;
    for (std::size_t k = 0; k < in.count; k += 8) {
        // The last block's lanes beyond the count are neither read nor kept.
        const std::size_t lanes = in.count - k < 8 ? in.count - k : 8;
        const auto valid = static_cast<__mmask8>((1u << lanes) - 1u);
        const __m512d r_squared = _mm512_maskz_loadu_pd(valid, in.distance_squared + k);
        const __m512d candidate_reach = _mm512_maskz_loadu_pd(valid, in.reach + k);
        const __m256i j = _mm256_maskz_loadu_epi32(valid, in.index + k);
        const auto keep =
            static_cast<__mmask8>(valid & _mm512_cmp_pd_mask(r_squared, support, _CMP_LT_OQ) &
                                  _mm256_cmpneq_epi32_mask(j, self_index));
        const __mmask8 scatter = _mm512_mask_cmp_pd_mask(
            keep, r_squared, _mm512_mul_pd(candidate_reach, candidate_reach), _CMP_GE_OQ);
        // Eight square roots in one instruction cost less than the kept ones one by one (the
        // maskz form, whose other lanes are zero rather than undefined, as GCC warns).
        const __m512d distance = _mm512_maskz_sqrt_pd(keep, r_squared);
        compress_store(out.distance + counts.kept, keep, distance);
        compress_store(out.index + counts.kept, keep, j);
        compress_store(out.scatter_distance + counts.scatter, scatter, distance);
        compress_store(out.scatter_index + counts.scatter, scatter, j);
        counts.kept += static_cast<unsigned>(__builtin_popcount(keep));
        counts.scatter += static_cast<unsigned>(__builtin_popcount(scatter));
    }
    return counts;
}
#endif

// The build's filter: the AVX-512 form where the build targets it, else the loop.
inline KeptCounts keep_candidates(const CandidateColumns& in, std::uint32_t self,
                                  double support_squared, const KeptPairs& out) {
#ifdef REMORA_AVX512
    return keep_candidates_avx512(in, self, support_squared, out);
#else
    return keep_candidates_one_by_one(in, self, support_squared, out);
#endif
}

// A particle's position as the list's distance pass reads it: one aligned 32-byte load a
// neighbour, where three columns cost three gathers (results/bench.md).
struct alignas(32) PositionRecord {
    double x, y, z, unused;
};

// out[k] = |x_i - x_j| (minimum image) for j = neighbour[k], k < count: Box::separation's
// arithmetic, bit for bit, without its branches.
inline void distances_from_particle_one_by_one(const PositionRecord* __restrict position,
                                               std::size_t i,
                                               const std::uint32_t* __restrict neighbour,
                                               std::size_t count, const Box& box,
                                               double* __restrict out) {
    const PositionRecord self = position[i];
    const double lx = box.size[0], ly = box.size[1], lz = box.size[2];
    const std::array<double, 3> half = box.image_thresholds();
    const double hx = half[0], hy = half[1], hz = half[2];
    for (std::size_t k = 0; k < count; ++k) {
        const PositionRecord& other = position[neighbour[k]];
        const double dx = minimum_image(self.x - other.x, lx, hx);
        const double dy = minimum_image(self.y - other.y, ly, hy);
        const double dz = minimum_image(self.z - other.z, lz, hz);
        out[k] = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
}

#ifdef REMORA_AVX512
inline void distances_from_particle_avx512(const PositionRecord* position, std::size_t i,
                                           const std::uint32_t* neighbour, std::size_t count,
                                           const Box& box, double* out) {
    const std::array<double, 3> half = box.image_thresholds();
    const __m512d xi = _mm512_set1_pd(position[i].x), yi = _mm512_set1_pd(position[i].y),
                  zi = _mm512_set1_pd(position[i].z);
    const __m512d lx = _mm512_set1_pd(box.size[0]), ly = _mm512_set1_pd(box.size[1]),
                  lz = _mm512_set1_pd(box.size[2]);
    const __m512d hx = _mm512_set1_pd(half[0]), hy = _mm512_set1_pd(half[1]),
                  hz = _mm512_set1_pd(half[2]);
    for (std::size_t k = 0; k < count; k += 8) {
        const std::size_t lanes = count - k < 8 ? count - k : 8;
        const auto valid = static_cast<__mmask8>((1u << lanes) - 1u);
        // Lanes beyond the count read the first neighbour's record and are never stored.
        const Columns4 other = transpose_rows([&](std::size_t lane) {
            return &position[neighbour[k + (lane < lanes ? lane : 0)]].x;
        });
        const __m512d dx = minimum_image_avx512(_mm512_sub_pd(xi, other.column[0]), lx, hx);
        const __m512d dy = minimum_image_avx512(_mm512_sub_pd(yi, other.column[1]), ly, hy);
        const __m512d dz = minimum_image_avx512(_mm512_sub_pd(zi, other.column[2]), lz, hz);
        const __m512d r_squared = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
        _mm512_mask_storeu_pd(out + k, valid, _mm512_maskz_sqrt_pd(valid, r_squared));
    }
}
#endif

// The list's distance pass: the AVX-512 form where the build targets it, else the loop.
inline void distances_from_particle(const PositionRecord* position, std::size_t i,
                                    const std::uint32_t* neighbour, std::size_t count,
                                    const Box& box, double* out) {
#ifdef REMORA_AVX512
    distances_from_particle_avx512(position, i, neighbour, count, box, out);
#else
    distances_from_particle_one_by_one(position, i, neighbour, count, box, out);
#endif
}

} // namespace remora
