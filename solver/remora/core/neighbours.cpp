#include "remora/core/neighbours.hpp"

#include "remora/core/neighbour_simd.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace remora {

namespace {

// Enough cells to resolve cell_size, never more than about eight per particle.
int cells_along_axis(double extent, double cell_size, std::size_t particle_count) {
    const double per_axis_cap = std::max(1.0, std::cbrt(8.0 * static_cast<double>(particle_count)));
    return static_cast<int>(std::clamp(std::floor(extent / cell_size), 1.0, per_axis_cap));
}

} // namespace

void CellGrid::build(const Particles& particles, const Box& box, double cell_size) {
    if (!(cell_size > 0.0)) throw std::invalid_argument("cell size must be positive");
    box_ = box;
    const std::array<const std::vector<double>*, 3> coordinates{&particles[Field::position_x],
                                                                &particles[Field::position_y],
                                                                &particles[Field::position_z]};
    const std::size_t count = particles.size();

    max_radius_ = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
        double low = 0.0, extent = box.size[axis];
        if (box.periodic) {
            max_radius_ = std::min(max_radius_, 0.5 * box.size[axis]);
        } else if (count > 0) {
            const auto [lowest, highest] =
                std::minmax_element(coordinates[axis]->begin(), coordinates[axis]->end());
            low = *lowest;
            extent = std::max(*highest - *lowest, cell_size);
        }
        cells_[axis] = cells_along_axis(extent, cell_size, count);
        origin_[axis] = low;
        cell_size_[axis] = extent / cells_[axis];
    }

    auto cell_of_particle = [&](std::size_t i) {
        std::array<int, 3> index{};
        for (int axis = 0; axis < 3; ++axis) {
            const double coordinate = box.wrap((*coordinates[axis])[i], axis);
            index[axis] = std::clamp(
                static_cast<int>(std::floor((coordinate - origin_[axis]) / cell_size_[axis])), 0,
                cells_[axis] - 1);
        }
        return (static_cast<std::size_t>(index[0]) * cells_[1] + index[1]) * cells_[2] + index[2];
    };
    const std::size_t total_cells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
    cell_of_.resize(count);
    cell_start_.assign(total_cells + 1, 0);
    for (std::size_t i = 0; i < count; ++i) {
        cell_of_[i] = static_cast<std::uint32_t>(cell_of_particle(i));
        ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < total_cells; ++c)
        cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(count);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < count; ++i)
        sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

std::array<double, 3> CellGrid::cell_centre(std::size_t cell) const {
    const std::array<std::size_t, 3> index{cell / (static_cast<std::size_t>(cells_[1]) * cells_[2]),
                                           cell / cells_[2] % cells_[1], cell % cells_[2]};
    std::array<double, 3> centre{};
    for (int axis = 0; axis < 3; ++axis)
        centre[axis] = origin_[axis] + (static_cast<double>(index[axis]) + 0.5) * cell_size_[axis];
    return centre;
}

double CellGrid::expected_pairs(std::span<const double> reach) const {
    const double cell_volume = cell_size_[0] * cell_size_[1] * cell_size_[2];
    const double others = std::max(static_cast<double>(cell_of_.size()) - 1.0, 0.0);
    double pairs = 0.0;
    for (std::size_t i = 0; i < cell_of_.size(); ++i) {
        const double number_density =
            static_cast<double>(cell_end(cell_of_[i]) - cell_begin(cell_of_[i])) / cell_volume;
        const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(reach[i], 3);
        pairs += std::min(sphere * number_density, others);
    }
    return pairs;
}

void CellOrderedColumns::fill(const Particles& particles, const CellGrid& grid,
                              const double* reach_column) {
    const std::uint32_t* order = grid.order().data();
    const double* px = particles.data(Field::position_x);
    const double* py = particles.data(Field::position_y);
    const double* pz = particles.data(Field::position_z);
    const std::size_t count = grid.order().size();
    for (std::vector<double>* column : {&x, &y, &z})
        column->resize(count);
    reach.resize(reach_column ? count : 0);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < count; ++k) {
        const std::uint32_t j = order[k];
        x[k] = px[j];
        y[k] = py[j];
        z[k] = pz[j];
        if (reach_column) reach[k] = reach_column[j];
    }
}

void CandidateBlock::gather(const CellOrderedColumns& columns, const CellGrid& grid,
                            std::size_t cell, double radius) {
    const auto& order = grid.order();
    const double* reach_column = columns.reach.empty() ? nullptr : columns.reach.data();
    std::size_t total = 0;
    grid.for_each_cell_near_cell(cell, radius, [&](std::size_t other) {
        total += grid.cell_end(other) - grid.cell_begin(other);
    });
    if (index.size() < total) {
        for (std::vector<double>* column : {&x, &y, &z, &reach, &distance_squared})
            column->resize(total);
        index.resize(total);
    }
    // The cells near the cell cover about 2.6 times the volume within radius of its box
    // (cells of 1.8 h, radius 2.4 h): a candidate further from the box than radius is
    // dropped here, once for the cell, rather than for each of its particles. The margin
    // keeps every candidate that rounding could put within radius of a particle of the cell.
    const Box& box = grid.box();
    const std::array<double, 3> centre = grid.cell_centre(cell);
    const std::array<double, 3> half_size = grid.cell_half_size();
    const std::array<double, 3> thresholds = box.image_thresholds();
    NearBox near{};
    near.radius_squared = radius * radius * (1.0 + 1e-12);
    for (int axis = 0; axis < 3; ++axis) {
        near.centre[axis] = centre[axis];
        near.half_size[axis] = half_size[axis];
        near.length[axis] = box.size[axis];
        near.threshold[axis] = thresholds[axis];
    }
    std::size_t slot = 0;
    grid.for_each_cell_near_cell(cell, radius, [&](std::size_t other) {
        slot +=
            gather_near_box({order.data(), grid.cell_begin(other), grid.cell_end(other),
                             columns.x.data(), columns.y.data(), columns.z.data(), reach_column},
                            near,
                            {index.data() + slot, x.data() + slot, y.data() + slot, z.data() + slot,
                             reach.data() + slot});
    });
    count = slot;
}

void CandidateBlock::distances_from(const Box& box, double xi, double yi, double zi) {
    const double* __restrict cx = x.data();
    const double* __restrict cy = y.data();
    const double* __restrict cz = z.data();
    double* __restrict out = distance_squared.data();
    // Branch-free minimum image, so that the loop vectorises.
    const double lx = box.size[0], ly = box.size[1], lz = box.size[2];
    // Plain variables, not a structured binding: Clang cannot capture those in an OpenMP
    // region.
    const std::array<double, 3> half = box.image_thresholds();
    const double hx = half[0], hy = half[1], hz = half[2];
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
        const double dx = minimum_image(xi - cx[k], lx, hx);
        const double dy = minimum_image(yi - cy[k], ly, hy);
        const double dz = minimum_image(zi - cz[k], lz, hz);
        out[k] = dx * dx + dy * dy + dz * dz;
    }
}

void build_neighbour_list(const Particles& particles, const Box& box, const CellGrid& grid,
                          NeighbourList& list, const ListReach& reach) {
    const double* h = particles.data(Field::smoothing_length);
    list.reach.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
        list.reach[i] = reach.of(h[i]);
    build_neighbour_list(particles, box, grid, list, list.reach);
}

void build_neighbour_list(const Particles& particles, const Box& box, const CellGrid& grid,
                          NeighbourList& list, std::span<const double> reach) {
    const auto& order = grid.order();
    const std::size_t count = particles.size();
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    for (auto* buffers : {&list.thread_indices, &list.thread_scatter_indices})
        buffers->resize(threads);
    for (auto* buffers : {&list.thread_distances, &list.thread_scatter_distances})
        buffers->resize(threads);
    // Room in every thread's buffer for all of the last build's pairs: cells go to threads
    // dynamically, so any thread may take any share, and a share that outgrew its buffer
    // would allocate inside the step loop. Grown by half as much again, so that it is rare.
    // Reserved, not resized, so that the pages a thread never fills are never touched. The
    // buffers keep their size from build to build (thread_used counts what this build has
    // written), so that each entry is zero-filled once, not once per particle. A first build
    // goes by the grid's estimate: grown from nothing, the buffers had been copied a dozen
    // times over, and a first build took three times as long as a later one (results/bench.md).
    const std::size_t room = list.indices.empty()
                                 ? static_cast<std::size_t>(grid.expected_pairs(reach))
                                 : list.indices.size();
    list.thread_used.assign(threads, {});
    list.thread_scatter_used.assign(threads, {});
    for (std::size_t t = 0; t < threads; ++t) {
        reserve_for_rewrite(list.thread_indices[t].items, room + room / 2);
        reserve_for_rewrite(list.thread_distances[t].items, room + room / 2);
    }
    list.gather_thread.resize(count);
    list.gather_start.resize(count);
    list.scatter_start.resize(count);
    list.scatter_count.resize(count);
    list.gather_offsets.assign(count + 1, 0);

    // Gather pairs, r < R_i, and apart those with r >= R_j too (i is then only a scatter
    // neighbour of j), into per-thread buffers in one pass.
    auto radius_of_cell = [&](std::size_t cell) {
        double largest = 0.0;
        for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k)
            largest = std::max(largest, reach[order[k]]);
        return largest;
    };
    for_each_particle_with_candidates(
        particles, box, grid, reach.data(), radius_of_cell,
        [&](std::uint32_t i, const CandidateBlock& block) {
            const auto thread = static_cast<std::size_t>(omp_get_thread_num());
            auto& indices = list.thread_indices[thread].items;
            auto& distances = list.thread_distances[thread].items;
            auto& scatter_indices = list.thread_scatter_indices[thread].items;
            auto& scatter_distances = list.thread_scatter_distances[thread].items;
            std::size_t& used = list.thread_used[thread].value;
            std::size_t& scatter_used = list.thread_scatter_used[thread].value;
            const std::size_t candidates = block.size();
            if (indices.size() < used + candidates) {
                indices.resize(used + candidates);
                distances.resize(used + candidates);
            }
            if (scatter_indices.size() < scatter_used + candidates) {
                scatter_indices.resize(scatter_used + candidates);
                scatter_distances.resize(scatter_used + candidates);
            }
            const KeptCounts kept = keep_candidates(
                {block.index.data(), block.distance_squared.data(), block.reach.data(), candidates},
                i, reach[i] * reach[i],
                {indices.data() + used, distances.data() + used,
                 scatter_indices.data() + scatter_used, scatter_distances.data() + scatter_used});
            list.gather_thread[i] = static_cast<std::uint32_t>(thread);
            list.gather_start[i] = used;
            list.gather_offsets[i + 1] = kept.kept;
            list.scatter_start[i] = scatter_used;
            list.scatter_count[i] = static_cast<std::uint32_t>(kept.scatter);
            used += kept.kept;
            scatter_used += kept.scatter;
        });
    for (std::size_t i = 0; i < count; ++i)
        list.gather_offsets[i + 1] += list.gather_offsets[i];

    // The union: each particle's gather neighbours, then those that reach it only from their
    // own larger h, appended in index order (a serial pass, for reproducibility).
    list.offsets.assign(count + 1, 0);
    for (std::size_t i = 0; i < count; ++i) {
        list.offsets[i + 1] += list.gather_offsets[i + 1] - list.gather_offsets[i];
        const std::uint32_t* scatter_index =
            list.thread_scatter_indices[list.gather_thread[i]].items.data() + list.scatter_start[i];
        for (std::uint32_t s = 0; s < list.scatter_count[i]; ++s)
            ++list.offsets[scatter_index[s] + 1];
    }
    for (std::size_t i = 0; i < count; ++i)
        list.offsets[i + 1] += list.offsets[i];
    resize_for_rewrite(list.indices, list.offsets[count]);
    resize_for_rewrite(list.distances, list.offsets[count]);
    list.cursor.resize(count);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < count; ++i) {
        const auto& indices = list.thread_indices[list.gather_thread[i]].items;
        const auto& distances = list.thread_distances[list.gather_thread[i]].items;
        const std::uint64_t gathered = list.gather_offsets[i + 1] - list.gather_offsets[i];
        const auto from = static_cast<std::ptrdiff_t>(list.gather_start[i]);
        const auto to = static_cast<std::ptrdiff_t>(list.offsets[i]);
        std::copy_n(indices.begin() + from, gathered, list.indices.begin() + to);
        std::copy_n(distances.begin() + from, gathered, list.distances.begin() + to);
        list.cursor[i] = list.offsets[i] + gathered;
    }
    // |r_ji| = |r_ij| bit for bit (the minimum image is odd), so a scatter pair takes the
    // distance its gather side measured.
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t thread = list.gather_thread[i];
        const std::uint32_t* scatter_index =
            list.thread_scatter_indices[thread].items.data() + list.scatter_start[i];
        const double* scatter_distance =
            list.thread_scatter_distances[thread].items.data() + list.scatter_start[i];
        for (std::uint32_t s = 0; s < list.scatter_count[i]; ++s) {
            const std::uint64_t slot = list.cursor[scatter_index[s]]++;
            list.indices[slot] = static_cast<std::uint32_t>(i);
            list.distances[slot] = scatter_distance[s];
        }
    }
}

void remove_cross_phase_pairs(const Particles& particles, NeighbourList& list) {
    const auto& phase = particles[Field::phase];
    std::uint64_t kept = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::uint64_t begin = list.offsets[i], end = list.offsets[i + 1];
        list.offsets[i] = kept;
        for (std::uint64_t k = begin; k < end; ++k)
            if (phase[list.indices[k]] == phase[i]) {
                list.indices[kept] = list.indices[k];
                list.distances[kept++] = list.distances[k];
            }
    }
    list.offsets[list.size()] = kept;
    list.indices.resize(kept);
    list.distances.resize(kept);
}

} // namespace remora
