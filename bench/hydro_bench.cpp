// make bench: the cost of one whole hydro step (smoothing lengths, neighbour list, density,
// equation of state and forces, plus the leapfrog) on a uniform periodic box, in ns per
// particle-update and pair interactions per second. The box is a lattice (rho = P = 1) stirred
// by random velocities of rms Mach 0.1, advanced by its own Courant step: particles move, and
// Verlet lists are rebuilt as often as the motion needs. A skin of 0 makes every step a cell
// search, for comparison. hydro_step_cell_size times the neighbour search's cell side, and
// verlet_list_build one rebuild of the list.
#include "remora/core/verlet_list.hpp"
#include "remora/ic/regions.hpp"
#include "remora/integrate/simulation.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <numeric>
#include <random>

namespace {

remora::Scene uniform_box_scene(long particle_count, double neighbours, double skin,
                                double cell_size) {
    remora::Scene scene;
    scene.sph.neighbour_skin = skin;
    scene.sph.cell_size = cell_size;
    scene.name = "uniform_box";
    scene.box.size = {1.0, 1.0, 1.0};
    scene.sph.neighbours = neighbours;
    remora::Region region;
    region.shape = remora::BoxShape{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
    region.arrangement = remora::Arrangement::lattice;
    region.density = 1.0;
    region.pressure = 1.0;
    scene.initial_conditions =
        remora::RegionsInitialConditions{1.0 / static_cast<double>(particle_count), {region}, {}};
    return scene;
}

// Steps the stirred box of the scene's particle count and reports the per-update counters.
void time_steps(benchmark::State& state, long particle_count, const remora::Scene& scene) {
    const auto& spec = std::get<remora::RegionsInitialConditions>(scene.initial_conditions);
    remora::Particles particles = remora::generate_regions(spec, scene.box, 5.0 / 3.0, 7);
    std::mt19937_64 random(11);
    const double sound_speed = std::sqrt(5.0 / 3.0);
    std::normal_distribution<double> velocity(0.0, 0.1 * sound_speed / std::sqrt(3.0));
    for (const auto field :
         {remora::Field::velocity_x, remora::Field::velocity_y, remora::Field::velocity_z})
        for (double& component : particles[field])
            component = velocity(random);
    remora::Simulation simulation(scene, std::move(particles));
    const auto pairs_before = simulation.pair_interactions();
    const long builds_before = simulation.neighbour_list_builds();
    for (auto _ : state)
        simulation.step(simulation.next_timestep().dt);
    const double updates = static_cast<double>(state.iterations()) * particle_count;
    const double pairs = static_cast<double>(simulation.pair_interactions() - pairs_before);
    state.counters["ns_per_update"] = benchmark::Counter(
        updates * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["pairs_per_s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
    state.counters["neighbours_per_particle"] = pairs / updates;
    state.counters["builds_per_step"] =
        static_cast<double>(simulation.neighbour_list_builds() - builds_before) /
        static_cast<double>(state.iterations());
}

void hydro_step(benchmark::State& state) {
    omp_set_num_threads(static_cast<int>(state.range(2)));
    const double skin = 0.01 * static_cast<double>(state.range(3));
    const double default_cell_size = remora::SphConfig{}.cell_size;
    time_steps(state, state.range(0),
               uniform_box_scene(state.range(0), static_cast<double>(state.range(1)), skin,
                                 default_cell_size));
}

void hydro_step_cell_size(benchmark::State& state) {
    omp_set_num_threads(1);
    const double skin = 0.01 * static_cast<double>(state.range(1));
    const double cell_size = 0.01 * static_cast<double>(state.range(2));
    time_steps(state, state.range(0), uniform_box_scene(state.range(0), 48.0, skin, cell_size));
}

// One rebuild of the Verlet list (the cell grid and the list's cell search), on the stirred box
// after one step, at 48 neighbours and the default skin: what a drag run pays at each of the
// steps where its list ends.
void verlet_list_build(benchmark::State& state) {
    omp_set_num_threads(static_cast<int>(state.range(1)));
    const long particle_count = state.range(0);
    const remora::Scene scene = uniform_box_scene(
        particle_count, 48.0, remora::SphConfig{}.neighbour_skin, remora::SphConfig{}.cell_size);
    const auto& spec = std::get<remora::RegionsInitialConditions>(scene.initial_conditions);
    remora::Simulation simulation(scene, remora::generate_regions(spec, scene.box, 5.0 / 3.0, 7));
    const remora::Particles& particles = simulation.particles();
    const auto& h = particles[remora::Field::smoothing_length];
    const double mean_h = std::accumulate(h.begin(), h.end(), 0.0) / static_cast<double>(h.size());
    const double skin = scene.sph.neighbour_skin;
    remora::CellGrid grid;
    remora::VerletList list;
    for (auto _ : state) {
        grid.build(particles, scene.box, scene.sph.cell_size * (1.0 + skin) * mean_h);
        list.build(particles, scene.box, grid, skin);
    }
    state.counters["ns_per_particle"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * particle_count * 1e-9,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["pairs_per_particle"] =
        static_cast<double>(list.pairs().indices.size()) / static_cast<double>(particle_count);
}

// N (24^3 and 40^3, whole lattices), N_SPH, threads, skin in percent. The same 30 steps from
// the same start for every thread count, so that they do the same work. UseRealTime: with
// OpenMP the CPU time of the main thread misleads.
BENCHMARK(hydro_step)
    ->ArgsProduct({{13824, 64000}, {48, 58}, {1, 2}, {0, 20}})
    ->ArgNames({"N", "N_SPH", "threads", "skin_percent"})
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The cell side (sph.cell_size, in percent of the mean h) at 40^3 particles, 48 neighbours and
// one thread, with a cell search every step (skin 0) and with the default list (skin 0.2).
BENCHMARK(verlet_list_build)
    ->ArgsProduct({{64000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(hydro_step_cell_size)
    ->ArgsProduct({{64000}, {0, 20}, {100, 150, 200, 300}})
    ->ArgNames({"N", "skin_percent", "cell_size_percent"})
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

} // namespace

BENCHMARK_MAIN();
