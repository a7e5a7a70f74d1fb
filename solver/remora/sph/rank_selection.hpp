#pragma once
// The study's smoothing-length rule needs, for every particle at every step, the N_SPH-th
// smallest of its neighbours' distances. A full selection (std::nth_element) over the Verlet
// list's 100-200 candidates was a third of a drag run's time. The answer moves little in a
// step, so one counting pass places it against a narrow band around the last step's value, and
// the selection runs over the band's few candidates only. The value found is the same element a
// full selection finds, bit for bit: only the work changes.
#include <cstddef>
#include <optional>
#include <span>

namespace remora {

// Half-width of the band, relative to the guess. In the drag scenes the N_SPH-th distance moves
// by well under this in a step; the band then holds about 6 N_SPH times this many candidates.
inline constexpr double rank_band = 0.01;
// Where the band misses, a second of this half-width before a selection over every distance.
// In the Mach 1 drag cell the first band missed on 1.2% of the solves, four times in five with
// the answer below it, where h had fallen by more than 1% in a step; those full selections
// were 2% of the run.
inline constexpr double wide_rank_band = 0.1;

// The rank-th smallest (1-based) of the distances whose weight is positive (of every distance
// when weights is empty), or nullopt when fewer than rank are counted. guess is where the answer
// is expected (the last step's 2h); any guess gives the same answer, a good one only sooner.
std::optional<double> nth_smallest(std::span<const double> distances,
                                   std::span<const double> weights, std::size_t rank, double guess);

} // namespace remora
