// The step loop: reusing Verlet lists changes a run only by the rounding of another summation
// order, and once its buffers are sized a step allocates nothing.
#include "remora/integrate/simulation.hpp"
#include "support/same_bits.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> allocations{0};
}

// Every allocation of this test executable is counted; nothing else changes. Not under
// AddressSanitizer, which replaces operator new itself (and reports a mismatch when code
// allocates through one and frees through the other). Not inlined: GCC would then see free()
// of a pointer from operator new at each inlined call and warn (-Wmismatched-new-delete).
#ifndef __SANITIZE_ADDRESS__
#define REMORA_COUNTS_ALLOCATIONS
[[gnu::noinline]] void* operator new(std::size_t size) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
    throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* memory) noexcept {
    std::free(memory);
}
[[gnu::noinline]] void operator delete(void* memory, std::size_t) noexcept {
    std::free(memory);
}
#endif

namespace remora {
namespace {

using remora::testing::same_bits;

// h converged to round-off, so that both runs find the same h whatever their starting points
// (at the default 1e-6 on the count, the two solves stop one Newton step apart now and then,
// and the runs then differ by that tolerance: 7e-10 of the box after 40 steps).
Simulation random_box(double skin, double cell_size = SphConfig{}.cell_size) {
    Scene scene = testing::periodic_box_scene();
    scene.sph.neighbour_skin = skin;
    scene.sph.cell_size = cell_size;
    scene.sph.h_tolerance = 1e-12;
    return Simulation(scene, testing::random_hot_particles(scene, 2000, 0.3, 5));
}

// The largest distance between the same particle (by id) in the two runs, in the periodic
// unit box: each run keeps its particles in its own cell order.
double largest_displacement(const Simulation& first, const Simulation& second) {
    const Particles& a = first.particles();
    const Particles& b = second.particles();
    std::vector<std::size_t> slot_of_id(a.size() + 1);
    for (std::size_t k = 0; k < b.size(); ++k)
        slot_of_id[b.ids()[k]] = k;
    double largest = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::size_t j = slot_of_id[a.ids()[i]];
        for (const Field field : {Field::position_x, Field::position_y, Field::position_z}) {
            const double d = std::abs(a[field][i] - b[field][j]);
            largest = std::max(largest, std::min(d, 1.0 - d));
        }
    }
    return largest;
}

// 40 steps of a random box with supersonic noise, with the list reused (skin 0.2: 12 cell
// searches) and with a cell search at every step (skin 0). Only the summation order differs:
// the positions agreed to 4.4e-16 of the box when measured (2026-12-12). The bound, 1e-13,
// leaves room for rounding's growth; a missed pair changes a particle's force by that pair's
// whole share.
TEST(StepLoop, ReusedListsMatchACellSearchEveryStep) {
    Simulation reused = random_box(0.2), searched = random_box(0.0);
    for (int step = 0; step < 40; ++step) {
        const double dt = searched.next_timestep().dt;
        reused.step(dt);
        searched.step(dt);
    }
    EXPECT_GT(searched.neighbour_list_builds(), 40);
    EXPECT_LT(reused.neighbour_list_builds(), 20);
    EXPECT_LT(largest_displacement(reused, searched), 1e-13);
}

// The cell side (sph.cell_size) is a cost setting: cells of 1 and 3 mean h, with the list kept
// over steps, find the same pairs in another order. The positions agreed to 3.3e-16 of the box
// when measured (2026-12-18); the bound is the one above, for the same reasons.
TEST(StepLoop, CellSizeChangesOnlyTheSummationOrder) {
    Simulation small_cells = random_box(0.2, 1.0), large_cells = random_box(0.2, 3.0);
    for (int step = 0; step < 40; ++step) {
        const double dt = large_cells.next_timestep().dt;
        small_cells.step(dt);
        large_cells.step(dt);
    }
    EXPECT_EQ(small_cells.pair_interactions(), large_cells.pair_interactions());
    EXPECT_LT(largest_displacement(small_cells, large_cells), 1e-13);
}

// The random box with a second phase: the slab 0.55 <= x < 0.75 streams through the rest at
// about Mach 1.5, so that the list checks measure two groups. In cell order the slab starts in
// the second half of the particles: the second of two threads measures it.
Simulation random_box_with_a_stream() {
    Scene scene = testing::periodic_box_scene();
    scene.sph.h_tolerance = 1e-12;
    Particles particles = testing::random_hot_particles(scene, 2000, 0.3, 5);
    particles.enable(Field::phase);
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles[Field::position_x][i] >= 0.55 && particles[Field::position_x][i] < 0.75) {
            particles[Field::phase][i] = 1.0;
            particles[Field::velocity_x][i] += 2.0;
        }
    return Simulation(scene, std::move(particles));
}

// The thread count changes no bit: every particle's sums run over its own list in list order,
// on one thread, and the list checks take extremes, counts and sums in particle order
// (verlet_list.cpp), whichever thread measured what. 40 steps on one thread and on two, list
// rebuilds among them: every field, bit for bit.
TEST(StepLoop, ThreadCountChangesNoBit) {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    Simulation one = random_box_with_a_stream();
    omp_set_num_threads(2);
    Simulation two = random_box_with_a_stream();
    for (int step = 0; step < 40; ++step) {
        omp_set_num_threads(1);
        const double dt = one.next_timestep().dt;
        one.step(dt);
        omp_set_num_threads(2);
        ASSERT_TRUE(same_bits(two.next_timestep().dt, dt)) << "step " << step;
        two.step(dt);
    }
    omp_set_num_threads(threads);
    EXPECT_GT(one.neighbour_list_builds(), 2);
    EXPECT_EQ(one.neighbour_list_builds(), two.neighbour_list_builds());
    const Particles& a = one.particles();
    const Particles& b = two.particles();
    ASSERT_EQ(a.ids(), b.ids());
    for (const Field field : a.enabled_fields())
        for (std::size_t i = 0; i < a.size(); ++i)
            ASSERT_TRUE(same_bits(a[field][i], b[field][i]))
                << "field " << static_cast<int>(field) << ", particle " << i;
}

// On one thread: cells go to threads dynamically, so with two a thread may meet its first
// large cell late and grow its buffer then, once; one thread makes the sizing deterministic.
TEST(StepLoop, AllocatesNothingOnceSized) {
#ifndef REMORA_COUNTS_ALLOCATIONS
    GTEST_SKIP() << "AddressSanitizer build: operator new is the sanitizer's, not counted here";
#endif
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    Simulation simulation = random_box(0.2);
    for (int step = 0; step < 10; ++step) // sizes every buffer, rebuilds included
        simulation.step(simulation.next_timestep().dt);
    const long builds_before = simulation.neighbour_list_builds();
    const long before = allocations.load();
    for (int step = 0; step < 20; ++step)
        simulation.step(0.5 * simulation.next_timestep().dt);
    EXPECT_EQ(allocations.load() - before, 0);
    EXPECT_GT(simulation.neighbour_list_builds(), builds_before); // rebuilds were among them
    omp_set_num_threads(threads);
}

} // namespace
} // namespace remora
