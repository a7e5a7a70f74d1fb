#pragma once
// The force loop's pack: a particle's neighbours' data copied from their records into
// contiguous columns, over which the pair function runs in SIMD lanes (hydro_forces.cpp). The
// pack reads one scattered record per neighbour; where the build targets AVX-512 it reads each
// as three rows of four and transposes them, with the one-by-one loop's bits
// (tests/unit/test_neighbour_pack.cpp).
#include "remora/core/box.hpp"
#include "remora/core/simd.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace remora {

// The columns come in whole blocks of this many neighbours, the last one padded: the pair
// function runs over blocks without a scalar tail (a fifth of the force loop at 48 neighbours,
// results/bench.md). A block fills one AVX-512 register of doubles.
inline constexpr std::size_t pack_block = 8;

// count rounded up to whole blocks.
constexpr std::size_t whole_blocks(std::size_t count) {
    return (count + pack_block - 1) / pack_block * pack_block;
}

// One particle's neighbours, packed into contiguous columns, and what each exerts on it.
struct PackedNeighbours {
    std::vector<double> dx, dy, dz, dvx, dvy, dvz, distance;
    std::vector<double> mass, h, density, pressure, sound_speed, viscosity_factor;
    std::vector<double> ax, ay, az, du, abs_mu;
    // What the pack fills, and what the pair function writes.
    std::array<std::vector<double>*, 13> inputs() {
        return {&dx,
                &dy,
                &dz,
                &dvx,
                &dvy,
                &dvz,
                &distance,
                &mass,
                &h,
                &density,
                &pressure,
                &sound_speed,
                &viscosity_factor};
    }
    std::array<std::vector<double>*, 5> outputs() { return {&ax, &ay, &az, &du, &abs_mu}; }
    // Room for size neighbours in whole blocks.
    void reserve(std::size_t size) {
        const std::size_t blocks = whole_blocks(size);
        if (dx.size() >= blocks) return;
        for (std::vector<double>* column : inputs())
            column->resize(blocks + blocks / 2);
        for (std::vector<double>* column : outputs())
            column->resize(blocks + blocks / 2);
    }
};

// One particle as the packed loop reads it, in one record: a neighbour's data then sit on one
// or two cache lines rather than on one line in each of twelve arrays. Aligned to 32 bytes, so
// that the lanes load it as three rows of four.
struct alignas(32) ParticleRecord {
    double x, y, z, vx, vy, vz, mass, h, density, pressure, sound_speed, viscosity_factor;
};

// i's neighbours, their listed distances beside them.
struct NeighbourRows {
    std::span<const std::uint32_t> indices;
    const double* distances;
};

// Copies i's neighbours' data into the columns: their separations (Box::separation's bits,
// without its branches), distances and relative velocities, and what the pair function reads
// of them. The last block's entries beyond the count copy its first neighbour: finite data for
// the pair function, never summed. Returns the count in whole blocks.
inline std::size_t pack_neighbours_one_by_one(std::span<const ParticleRecord> records,
                                              const Box& box, std::size_t i,
                                              const NeighbourRows& rows, PackedNeighbours& p) {
    const std::span<const std::uint32_t> neighbours = rows.indices;
    const double lx = box.size[0], ly = box.size[1], lz = box.size[2];
    const std::array<double, 3> half = box.image_thresholds();
    const double hx = half[0], hy = half[1], hz = half[2];
    const ParticleRecord& self = records[i];
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
        const ParticleRecord& other = records[neighbours[k]];
        p.dx[k] = minimum_image(self.x - other.x, lx, hx);
        p.dy[k] = minimum_image(self.y - other.y, ly, hy);
        p.dz[k] = minimum_image(self.z - other.z, lz, hz);
        p.dvx[k] = self.vx - other.vx;
        p.dvy[k] = self.vy - other.vy;
        p.dvz[k] = self.vz - other.vz;
        p.distance[k] = rows.distances[k];
        p.mass[k] = other.mass;
        p.h[k] = other.h;
        p.density[k] = other.density;
        p.pressure[k] = other.pressure;
        p.sound_speed[k] = other.sound_speed;
        p.viscosity_factor[k] = other.viscosity_factor;
    }
    const std::size_t padded = whole_blocks(neighbours.size());
    for (std::vector<double>* column : p.inputs())
        for (std::size_t k = neighbours.size(); k < padded; ++k)
            (*column)[k] = (*column)[padded - pack_block];
    return padded;
}

#ifdef REMORA_AVX512
// pack_neighbours_one_by_one in eight lanes, with its bits: each neighbour's record is read as
// three rows of four and transposed into the columns, where the loop above loads and stores
// every value on its own; the padding too, each lane beyond the count reading the block's
// first neighbour.
inline std::size_t pack_neighbours_avx512(std::span<const ParticleRecord> records, const Box& box,
                                          std::size_t i, const NeighbourRows& rows,
                                          PackedNeighbours& p) {
    const std::span<const std::uint32_t> neighbours = rows.indices;
    const std::array<double, 3> half = box.image_thresholds();
    const ParticleRecord& self = records[i];
    const __m512d x = _mm512_set1_pd(self.x), y = _mm512_set1_pd(self.y),
                  z = _mm512_set1_pd(self.z), vx = _mm512_set1_pd(self.vx),
                  vy = _mm512_set1_pd(self.vy), vz = _mm512_set1_pd(self.vz);
    const __m512d lx = _mm512_set1_pd(box.size[0]), ly = _mm512_set1_pd(box.size[1]),
                  lz = _mm512_set1_pd(box.size[2]);
    const __m512d hx = _mm512_set1_pd(half[0]), hy = _mm512_set1_pd(half[1]),
                  hz = _mm512_set1_pd(half[2]);
    // The columns' addresses held apart, so that a store cannot seem to move them.
    double *dx = p.dx.data(), *dy = p.dy.data(), *dz = p.dz.data(), *dvx = p.dvx.data(),
           *dvy = p.dvy.data(), *dvz = p.dvz.data(), *distance = p.distance.data(),
           *mass = p.mass.data(), *h = p.h.data(), *density = p.density.data(),
           *pressure = p.pressure.data(), *sound_speed = p.sound_speed.data(),
           *viscosity_factor = p.viscosity_factor.data();
    const std::uint32_t* index = neighbours.data();
    const ParticleRecord* record = records.data();
    const std::size_t count = neighbours.size();
    for (std::size_t k = 0; k < count; k += 8) {
        // Lanes beyond the count read the block's first neighbour.
        const std::size_t lanes = count - k < 8 ? count - k : 8;
        const auto valid = static_cast<__mmask8>((1u << lanes) - 1u);
        auto row = [&](std::size_t offset) {
            return [&, offset](std::size_t lane) {
                return &record[index[k + (lane < lanes ? lane : 0)]].x + offset;
            };
        };
        const Columns4 first = transpose_rows(row(0)), second = transpose_rows(row(4)),
                       third = transpose_rows(row(8));
        auto store = [&](double* column, __m512d value) { _mm512_storeu_pd(column + k, value); };
        store(dx, minimum_image_avx512(_mm512_sub_pd(x, first.column[0]), lx, hx));
        store(dy, minimum_image_avx512(_mm512_sub_pd(y, first.column[1]), ly, hy));
        store(dz, minimum_image_avx512(_mm512_sub_pd(z, first.column[2]), lz, hz));
        store(dvx, _mm512_sub_pd(vx, first.column[3]));
        store(dvy, _mm512_sub_pd(vy, second.column[0]));
        store(dvz, _mm512_sub_pd(vz, second.column[1]));
        store(distance,
              _mm512_mask_loadu_pd(_mm512_set1_pd(rows.distances[k]), valid, rows.distances + k));
        store(mass, second.column[2]);
        store(h, second.column[3]);
        store(density, third.column[0]);
        store(pressure, third.column[1]);
        store(sound_speed, third.column[2]);
        store(viscosity_factor, third.column[3]);
    }
    return whole_blocks(count);
}
#endif

// The pack, in whole blocks; returns how many entries they hold.
inline std::size_t pack_neighbours(std::span<const ParticleRecord> records, const Box& box,
                                   std::size_t i, const NeighbourRows& rows, PackedNeighbours& p) {
#ifdef REMORA_AVX512
    return pack_neighbours_avx512(records, box, i, rows, p);
#else
    return pack_neighbours_one_by_one(records, box, i, rows, p);
#endif
}

} // namespace remora
