#pragma once
// Neighbour search on a cell-linked list, for periodic and open boxes. Every query returns
// exactly the brute-force answer: all particles within the search radius, one image each.
#include "remora/core/box.hpp"
#include "remora/core/list_reach.hpp"
#include "remora/core/pair_array.hpp"
#include "remora/core/particles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace remora {

class CellGrid {
public:
    // Bins the particles into cells of side about cell_size (never so many that a tiny size
    // exhausts memory).
    void build(const Particles& particles, const Box& box, double cell_size);

    // Particle indices in cell order: reordering particles by it keeps neighbours close in
    // memory.
    const std::vector<std::uint32_t>& order() const { return sorted_; }

    // The largest radius a query may use: half the shortest periodic side (one image per
    // pair), unbounded in an open box.
    double max_radius() const { return max_radius_; }

    // Calls visit(j) for every particle j in the cells that come within radius of (x, y, z).
    // The caller tests the distance.
    template <class Visit>
    void for_each_candidate(double x, double y, double z, double radius, Visit&& visit) const;

    std::size_t cell_count() const { return cell_start_.size() - 1; }
    // The particles binned in one cell, as a range of indices into order().
    std::uint32_t cell_begin(std::size_t cell) const { return cell_start_[cell]; }
    std::uint32_t cell_end(std::size_t cell) const { return cell_start_[cell + 1]; }

    // The centre of a cell's box, and half its sides.
    std::array<double, 3> cell_centre(std::size_t cell) const;
    std::array<double, 3> cell_half_size() const {
        return {0.5 * cell_size_[0], 0.5 * cell_size_[1], 0.5 * cell_size_[2]};
    }
    const Box& box() const { return box_; }

    // About how many pairs lie within R_i of their particle i, summed over the particles:
    // each reach sphere's volume times its cell's number density. It sizes a first build,
    // which has no last build to go by.
    double expected_pairs(std::span<const double> reach) const;

    // Calls visit(other) for every cell whose box comes within radius of this cell's box.
    template <class VisitCell>
    void for_each_cell_near_cell(std::size_t cell, double radius, VisitCell&& visit) const;

private:
    struct AxisRange {
        int first, last; // inclusive, possibly beyond [0, cells) on a periodic axis
    };
    AxisRange range(double coordinate, double radius, int axis) const;
    // Squared distance from the point to the nearest face of a cell along one axis, for an
    // unwrapped cell index of range(); 0 when the range spans the whole periodic axis.
    double gap_squared(double coordinate, int cell, const AxisRange& range, int axis) const;
    template <class VisitCell>
    void for_each_cell(double x, double y, double z, double radius, VisitCell&& visit) const;
    // An index of a range into [0, cells): a range narrower than the axis lies within one
    // period of it (a wider one is the whole axis), so one shift suffices. No modulo: its
    // integer divisions, a few for every cell visited, were 2% of a drag run.
    int wrap_cell(int index, int axis) const {
        return index < 0               ? index + cells_[axis]
               : index >= cells_[axis] ? index - cells_[axis]
                                       : index;
    }

    Box box_;
    std::array<double, 3> origin_{};
    std::array<double, 3> cell_size_{};
    std::array<int, 3> cells_{1, 1, 1};
    double max_radius_ = 0.0;
    std::vector<std::uint32_t> cell_start_; // CSR offsets into sorted_, one per cell plus one
    std::vector<std::uint32_t> sorted_;     // particle indices ordered by cell
    std::vector<std::uint32_t> cell_of_;    // work space of build(), kept between builds
    std::vector<std::uint32_t> fill_;
};

// The particles' positions, and a column beside them (the list reach, or none), copied in the
// grid's cell order before a search, so that a cell's candidates are read contiguously rather
// than gathered by index: each particle is a candidate of dozens of cells (results/bench.md).
struct CellOrderedColumns {
    std::vector<double> x, y, z, reach;
    void fill(const Particles& particles, const CellGrid& grid, const double* reach_column);
};

// The candidates of one cell, copied into contiguous arrays so that the distance loop over
// them vectorises.
// The arrays are kept at the largest size seen and only their first size() entries are the
// cell's: shrinking and regrowing them cell after cell zero-filled a few percent of a run.
struct CandidateBlock {
    std::vector<std::uint32_t> index;
    std::vector<double> x, y, z;
    std::vector<double> reach;            // R_j, read by the list build beside each distance
    std::vector<double> distance_squared; // filled by distances_from()
    std::size_t count = 0;

    std::size_t size() const { return count; }

    // Every particle within radius of the cell's box (minimum image), in cell order, with its
    // entry of the columns' reach where they have one.
    void gather(const CellOrderedColumns& columns, const CellGrid& grid, std::size_t cell,
                double radius);
    // distance_squared[k] = |x_i - x_k|^2 (minimum image) for every candidate k.
    void distances_from(const Box& box, double xi, double yi, double zi);
};

// Runs visit(i, block) for every particle i, in parallel over cells; block holds the
// candidates within radius_of_cell(cell) of i's cell, with distances from i filled in, and
// their entries of reach_column where it is not null.
template <class RadiusOfCell, class Visit>
void for_each_particle_with_candidates(const Particles& particles, const Box& box,
                                       const CellGrid& grid, const double* reach_column,
                                       RadiusOfCell&& radius_of_cell, Visit&& visit);

// One thread's growing buffer, on a cache line of its own: neighbouring threads appending to
// adjacent vectors would otherwise write the same line at every push_back.
template <class T> struct alignas(64) ThreadBuffer { PairArray<T> items; };
// One thread's counter, likewise.
struct alignas(64) ThreadCount {
    std::size_t value = 0;
};

// Pairs within max(R_i, R_j) (R = 2h: the interacting pairs; ListReach below): the union of gather
// and scatter neighbourhoods, which contains the support of every symmetrisation. Self-pairs are
// excluded. Each particle's gather neighbours come first in cell order, then its scatter-only
// neighbours in index order, so runs are reproducible bit for bit whatever the thread count.
struct NeighbourList {
    std::vector<std::uint64_t> offsets; // size() + 1 entries
    PairArray<std::uint32_t> indices;
    PairArray<double> distances; // |r_ij| of each pair, minimum image

    // Work space of the build, kept so that rebuilding allocates nothing once sized: each
    // thread's gather pairs, and apart those of them where i lies outside R_j, and
    // where each particle's are.
    std::vector<ThreadBuffer<std::uint32_t>> thread_indices, thread_scatter_indices;
    std::vector<ThreadBuffer<double>> thread_distances, thread_scatter_distances;
    std::vector<ThreadCount> thread_used, thread_scatter_used; // entries written by this build
    std::vector<std::uint32_t> gather_thread;
    std::vector<std::uint64_t> gather_start, scatter_start;
    std::vector<std::uint64_t> gather_offsets;
    std::vector<std::uint32_t> scatter_count;
    std::vector<std::uint64_t> cursor;
    std::vector<double> reach; // R_i, when the build computes it from a ListReach

    std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
    std::size_t count(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

// Builds the list of the pairs within max(R_i, R_j) from the current positions, for the
// reach R_i of each particle; the grid must have been built from the same particles.
void build_neighbour_list(const Particles& particles, const Box& box, const CellGrid& grid,
                          NeighbourList& list, std::span<const double> reach);
// The same with R_i = reach.of(h_i): by default 2 h_i, the interacting pairs.
void build_neighbour_list(const Particles& particles, const Box& box, const CellGrid& grid,
                          NeighbourList& list, const ListReach& reach = {});

// Drops the pairs whose two particles differ in phase (the collisionless-clump control), in
// place and keeping the order.
void remove_cross_phase_pairs(const Particles& particles, NeighbourList& list);

// ---------------------------------------------------------------------------------------------

inline CellGrid::AxisRange CellGrid::range(double coordinate, double radius, int axis) const {
    const double offset = coordinate - origin_[axis];
    int first = static_cast<int>(std::floor((offset - radius) / cell_size_[axis]));
    int last = static_cast<int>(std::floor((offset + radius) / cell_size_[axis]));
    if (box_.periodic) {
        if (last - first + 1 >= cells_[axis]) return {0, cells_[axis] - 1}; // each cell once
        return {first, last};
    }
    return {std::max(first, 0), std::min(last, cells_[axis] - 1)};
}

inline double CellGrid::gap_squared(double coordinate, int cell, const AxisRange& range,
                                    int axis) const {
    if (box_.periodic && range.last - range.first + 1 >= cells_[axis]) return 0.0;
    const double low = origin_[axis] + cell * cell_size_[axis];
    const double gap = std::max({0.0, low - coordinate, coordinate - (low + cell_size_[axis])});
    return gap * gap;
}

// Visits the cells overlapping the cube, passing each cell's flat index and the squared
// distance from the point to its nearest corner.
template <class VisitCell>
void CellGrid::for_each_cell(double x, double y, double z, double radius, VisitCell&& visit) const {
    const AxisRange rx = range(x, radius, 0), ry = range(y, radius, 1), rz = range(z, radius, 2);
    for (int cx = rx.first; cx <= rx.last; ++cx) {
        const std::size_t plane = static_cast<std::size_t>(wrap_cell(cx, 0)) * cells_[1];
        const double gap_x = gap_squared(x, cx, rx, 0);
        for (int cy = ry.first; cy <= ry.last; ++cy) {
            const std::size_t row = (plane + wrap_cell(cy, 1)) * cells_[2];
            const double gap_xy = gap_x + gap_squared(y, cy, ry, 1);
            for (int cz = rz.first; cz <= rz.last; ++cz)
                visit(row + wrap_cell(cz, 2), gap_xy + gap_squared(z, cz, rz, 2));
        }
    }
}

template <class Visit>
void CellGrid::for_each_candidate(double x, double y, double z, double radius,
                                  Visit&& visit) const {
    const double radius_squared = radius * radius;
    for_each_cell(x, y, z, radius, [&](std::size_t cell, double gap_squared) {
        if (gap_squared >= radius_squared) return;
        for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k)
            visit(sorted_[k]);
    });
}

template <class VisitCell>
void CellGrid::for_each_cell_near_cell(std::size_t cell, double radius, VisitCell&& visit) const {
    const std::array<int, 3> index{
        static_cast<int>(cell / (static_cast<std::size_t>(cells_[1]) * cells_[2])),
        static_cast<int>(cell / cells_[2] % cells_[1]), static_cast<int>(cell % cells_[2])};
    std::array<AxisRange, 3> ranges{};
    std::array<bool, 3> whole{};
    for (int axis = 0; axis < 3; ++axis) {
        const int reach = static_cast<int>(std::ceil(radius / cell_size_[axis]));
        ranges[axis] = {index[axis] - reach, index[axis] + reach};
        whole[axis] = box_.periodic && 2 * reach + 1 >= cells_[axis];
        if (whole[axis])
            ranges[axis] = {0, cells_[axis] - 1};
        else if (!box_.periodic)
            ranges[axis] = {std::max(ranges[axis].first, 0),
                            std::min(ranges[axis].last, cells_[axis] - 1)};
    }
    // Squared gap between this cell's box and another's along one axis.
    auto gap_squared_along = [&](int other, int axis) {
        if (whole[axis]) return 0.0;
        const double gap = std::max(0, std::abs(other - index[axis]) - 1) * cell_size_[axis];
        return gap * gap;
    };
    const double radius_squared = radius * radius;
    for (int cx = ranges[0].first; cx <= ranges[0].last; ++cx) {
        const double gap_x = gap_squared_along(cx, 0);
        if (gap_x >= radius_squared) continue;
        const std::size_t plane = static_cast<std::size_t>(wrap_cell(cx, 0)) * cells_[1];
        for (int cy = ranges[1].first; cy <= ranges[1].last; ++cy) {
            const double gap_xy = gap_x + gap_squared_along(cy, 1);
            if (gap_xy >= radius_squared) continue;
            const std::size_t row = (plane + wrap_cell(cy, 1)) * cells_[2];
            for (int cz = ranges[2].first; cz <= ranges[2].last; ++cz)
                if (gap_xy + gap_squared_along(cz, 2) < radius_squared)
                    visit(row + wrap_cell(cz, 2));
        }
    }
}

template <class RadiusOfCell, class Visit>
void for_each_particle_with_candidates(const Particles& particles, const Box& box,
                                       const CellGrid& grid, const double* reach_column,
                                       RadiusOfCell&& radius_of_cell, Visit&& visit) {
    const auto& order = grid.order();
    const double* x = particles.data(Field::position_x);
    const double* y = particles.data(Field::position_y);
    const double* z = particles.data(Field::position_z);
    const std::size_t cells = grid.cell_count();
    // This thread's, reused; the OpenMP threads read it through the reference.
    thread_local CellOrderedColumns storage;
    storage.fill(particles, grid, reach_column);
    const CellOrderedColumns& columns = storage;
#pragma omp parallel
    {
        // One per thread, kept between searches, so that a search allocates nothing once its
        // buffers have grown to the largest cell's candidates.
        thread_local CandidateBlock block;
#pragma omp for schedule(dynamic, 16)
        for (std::size_t cell = 0; cell < cells; ++cell) {
            if (grid.cell_begin(cell) == grid.cell_end(cell)) continue;
            block.gather(columns, grid, cell, radius_of_cell(cell));
            for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k) {
                const std::uint32_t i = order[k];
                block.distances_from(box, x[i], y[i], z[i]);
                visit(i, block);
            }
        }
    }
}

} // namespace remora
