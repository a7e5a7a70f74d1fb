#include "remora/app/memory_estimate.hpp"

#include "remora/ic/clump.hpp"
#include "remora/ic/glass.hpp"
#include "remora/ic/regions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/io/hdf5_file.hpp"
#include "remora/spec/schema.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

namespace remora {

namespace {

namespace fs = std::filesystem;

constexpr double value_bytes = sizeof(double);
constexpr double index_bytes = sizeof(std::uint32_t);
constexpr double offset_bytes = sizeof(std::uint64_t);

// The integrator's and the bookkeeping's bytes per particle beside its fields: the reorder
// scratch (a double and an id), the half-step v and u (4 doubles), the time bins (start, end,
// bin, and the reorder scratch of ticks and bins: 8 + 8 + 1 + 8 + 1) and the active set (an
// index and a flag).
constexpr double integrator_bytes = 16 + 32 + 26 + 5;
// Individual time steps add the step assignment's new bin and wake-up bin (two ints).
constexpr double individual_step_bytes = 8;
// The snapshot writer interleaves a vector dataset (3 doubles) before writing it.
constexpr double snapshot_buffer_bytes = 3 * value_bytes;
// Drag scenes: the remora tracker's longest trap and one count per rule (5 rules,
// measure/remoras.cpp), and the snapshots' temperature change.
constexpr double drag_measurement_bytes = (1 + 5) * value_bytes + value_bytes;
// Clump gravity's member and target index lists.
constexpr double clump_gravity_bytes = 2 * index_bytes;

// Bytes per Verlet pair: its index and distance (4 + 8); the build's per-thread gather buffers,
// an index and a scatter flag (4 + 1) each; select_interacting's per-thread buffers, an index
// and a distance each, resized to every candidate pair plus an eighth (1.125 x 12).
constexpr double verlet_pair_bytes = 12 + 5 + 1.125 * 12;
// Bytes per interacting pair: its index and distance.
constexpr double interacting_pair_bytes = index_bytes + value_bytes;
// Per particle: the Verlet list's offsets, gather thread, gather start, gather offsets and
// cursor (8 + 4 + 8 + 8 + 8); its build positions, reach and deviation (5 doubles); the
// interacting list's offsets.
constexpr double list_particle_bytes = 36 + 5 * value_bytes + offset_bytes;
// The union of gather and scatter neighbourhoods over the gather neighbours alone: h varies
// from particle to particle, so some pairs are in reach only of the larger h. 1.1 puts the
// estimate at 0.96 to 1.14 times the peak resident memory of every run measured for
// tests/unit/test_memory_estimate.cpp (boxes, sod, sedov, noh, a drag scene).
constexpr double union_over_gather = 1.1;

// A cell grid's bytes per particle (cell index and sorted index) and per cell (start and fill).
constexpr double grid_particle_bytes = 2 * index_bytes;
constexpr double grid_cell_bytes = 2 * index_bytes;
// The searches' copies of the positions in cell order (CellOrderedColumns, neighbours.hpp),
// each kept between searches: positions and reach for the list build, positions for the
// smoothing-length search.
constexpr double search_column_bytes = 7 * value_bytes;
// CellGrid never makes more than about 8 cells per particle (neighbours.cpp).
constexpr double most_cells_per_particle = 8.0;

// Periodic gravity (periodic_gravity.cpp): r_s = 1.25 mesh spacings, the short-range cut-off
// 4.5 r_s or the spline's support 2.8 epsilon, whichever is larger.
constexpr double split_scale_per_cell = 1.25;
constexpr double cutoff_per_split_scale = 4.5;
constexpr double spline_support_per_softening = 2.8;

// Particles alike in number density: n = 0 where it is not known.
struct Population {
    double count = 0.0;
    double number_density = 0.0;
};

double total_count(const std::vector<Population>& populations) {
    double count = 0.0;
    for (const Population& population : populations)
        count += population.count;
    return count;
}

// The neighbours within 2h: N_SPH, or more where the floor h_min holds h above the N_SPH-th
// neighbour's distance, (4 pi / 3) (2 h_min)^3 n; never more than the other particles.
double neighbours_within_support(const SphConfig& sph, double number_density, double count) {
    const double floor_neighbours =
        4.0 / 3.0 * std::numbers::pi * std::pow(2.0 * sph.h_min, 3) * number_density;
    return std::clamp(std::max(sph.neighbours, floor_neighbours), 0.0, std::max(count - 1, 0.0));
}

// A cell grid of the particles in that many cells, within CellGrid's cap.
double grid_bytes(double particles, double cells) {
    return particles * grid_particle_bytes +
           std::min(cells, most_cells_per_particle * particles) * grid_cell_bytes;
}

// Two interlaced meshes, each a real array of n^3 nodes and the potential, gradient and Green's
// function over the n^2 (n/2 + 1) modes of the real-to-complex transform (16 + 16 + 8 bytes).
double gravity_mesh_bytes(int mesh) {
    const double n = mesh;
    const double modes = n * n * (std::floor(n / 2) + 1);
    return 2 * (value_bytes * n * n * n + 40 * modes);
}

// A Simulation of the scene holding these particles, at its largest: every field, list and grid
// it allocates.
MemoryEstimate simulation_memory(const Scene& scene, const std::vector<Population>& populations) {
    MemoryEstimate estimate;
    const double count = total_count(populations);
    estimate.particles = count;
    const bool drag = std::holds_alternative<DragInitialConditions>(scene.initial_conditions);
    double per_particle = value_bytes * static_cast<double>(fields_for(scene).size() + 1) +
                          integrator_bytes + snapshot_buffer_bytes;
    if (scene.integrator.time_stepping == TimeStepping::individual)
        per_particle += individual_step_bytes;
    if (drag) per_particle += drag_measurement_bytes;
    estimate.particle_fields = count * per_particle;
    if (scene.gravity.type == GravityType::clump) {
        const auto* ic = std::get_if<DragInitialConditions>(&scene.initial_conditions);
        estimate.particle_fields += clump_gravity_bytes * (ic ? populations.back().count : count);
    }

    const double skin_volume = std::pow(1.0 + scene.sph.neighbour_skin, 3);
    // The first cell search's cells are s = sph.cell_size h on a side (no skin), the most the
    // grid makes: with (4 pi / 3) (2h)^3 n = N neighbours, a population of count particles
    // fills count / (n (s h)^3) = count 8 (4 pi / 3) / (s^3 N) cells.
    const double cells_per_neighbour =
        8.0 * 4.0 / 3.0 * std::numbers::pi / std::pow(scene.sph.cell_size, 3);
    double cells = 0.0;
    for (const Population& population : populations) {
        const double neighbours =
            neighbours_within_support(scene.sph, population.number_density, count);
        const double verlet_pairs =
            std::min(neighbours * skin_volume, std::max(count - 1, 0.0)) * union_over_gather;
        const double interacting_pairs = neighbours * union_over_gather;
        estimate.neighbour_list +=
            population.count * (verlet_pairs * verlet_pair_bytes +
                                interacting_pairs * interacting_pair_bytes + list_particle_bytes);
        if (neighbours > 0.0) cells += population.count * cells_per_neighbour / neighbours;
    }
    estimate.cells = grid_bytes(count, cells) + count * search_column_bytes;
    if (scene.gravity.type == GravityType::periodic) {
        estimate.gravity_mesh = gravity_mesh_bytes(scene.gravity.mesh);
        const double cutoff = std::max(cutoff_per_split_scale * split_scale_per_cell *
                                           scene.box.size[0] / scene.gravity.mesh,
                                       spline_support_per_softening * scene.gravity.softening);
        estimate.cells += grid_bytes(count, scene.box.volume() / std::pow(cutoff, 3));
    }
    return estimate;
}

// The particles of a GADGET/SWIFT-layout file, from the extent of PartType0/Coordinates, as
// its reader takes it; 0 where the file cannot tell, for the reader to report why.
double file_particle_count(const fs::path& file) {
    try {
        const hdf5::File input = hdf5::File::open(file);
        const hdf5::Dataset coordinates = input.open_group("PartType0").open_dataset("Coordinates");
        const std::vector<hsize_t> shape = coordinates.shape();
        if (shape.empty()) return 0.0;
        // A never-written dataset claims any shape: only what the file stores is counted.
        coordinates.require_stored();
        return static_cast<double>(shape[0]);
    } catch (const std::runtime_error&) {
        return 0.0;
    }
}

double sphere_volume(double radius) {
    return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

// The run's particles: the regions' or the file's, or a drag scene's medium and clump (the last
// population, as the drag scene appends it).
std::vector<Population> run_populations(const Scene& scene) {
    if (const auto* regions = std::get_if<RegionsInitialConditions>(&scene.initial_conditions)) {
        std::vector<Population> populations;
        for (const Region& region : regions->regions)
            populations.push_back({region_particle_count(region, regions->particle_mass),
                                   region.density / regions->particle_mass});
        return populations;
    }
    if (const auto* file = std::get_if<FileInitialConditions>(&scene.initial_conditions)) {
        const double count = file_particle_count(file->file);
        return {{count, scene.box.periodic ? count / scene.box.volume() : 0.0}};
    }
    const auto& drag = std::get<DragInitialConditions>(scene.initial_conditions);
    const double medium = drag.medium.file ? file_particle_count(*drag.medium.file)
                                           : static_cast<double>(drag.medium.particles);
    const double clump = drag.clump.file ? file_particle_count(*drag.clump.file)
                                         : static_cast<double>(drag.clump.particles);
    return {{medium, medium / scene.box.volume()},
            {clump, drag.clump.file ? 0.0 : clump / sphere_volume(drag.clump.initial_radius)}};
}

// The drag scene's preparations at their peaks: the glass relaxation (a Simulation of the
// medium in the unit cube, and the positions it returns), then the clump's relaxation while
// the medium's particles (their 10 stored fields and ids) wait.
void add_preparations(const Scene& scene, MemoryEstimate& estimate) {
    const auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions);
    if (!drag) return;
    constexpr double glass_position_bytes = 3 * value_bytes;
    constexpr double stored_medium_bytes = (10 + 1) * value_bytes;
    const double medium = drag->medium.file ? file_particle_count(*drag->medium.file)
                                            : static_cast<double>(drag->medium.particles);
    auto consider = [&](double bytes, const char* name) {
        if (bytes > std::max(estimate.run(), estimate.preparation)) {
            estimate.preparation = bytes;
            estimate.preparation_name = name;
        }
    };
    if (!drag->medium.file)
        consider(simulation_memory(glass_relaxation_scene(scene.sph.neighbours), {{medium, medium}})
                         .run() +
                     medium * glass_position_bytes,
                 "relaxing the glass");
    if (!drag->clump.file) {
        const auto clump = static_cast<double>(drag->clump.particles);
        consider(simulation_memory(clump_relaxation_scene(scene, drag->clump),
                                   {{clump, clump / sphere_volume(drag->clump.initial_radius)}})
                         .run() +
                     medium * stored_medium_bytes,
                 "relaxing the clump");
    }
}

// The value of a "Key:   N kB" line of a /proc file, in bytes.
std::optional<double> proc_kilobytes(const char* file, const std::string& key) {
    std::ifstream stream(file);
    std::string line;
    while (std::getline(stream, line))
        if (line.rfind(key + ":", 0) == 0) {
            double kilobytes = 0.0;
            if (std::istringstream(line.substr(key.size() + 1)) >> kilobytes)
                return kilobytes * 1024.0;
        }
    return std::nullopt;
}

// A cgroup limit file's number; none for "max" (v2) or v1's "unlimited", the page counter's
// largest value, near 2^63.
std::optional<double> cgroup_number(const fs::path& file) {
    std::ifstream stream(file);
    double value = 0.0;
    if (!(stream >> value) || value >= 0x1p62) return std::nullopt;
    return value;
}

// The least headroom (limit less usage) over the cgroup's levels that set a limit, v2 or v1.
std::optional<MemoryLimit> cgroup_headroom() {
    std::ifstream membership("/proc/self/cgroup");
    std::optional<MemoryLimit> least;
    for (std::string line; std::getline(membership, line);) {
        // "0::/path" (v2) or "4:memory:/path" (v1).
        const auto first = line.find(':'), second = line.find(':', first + 1);
        if (first == std::string::npos || second == std::string::npos) continue;
        const std::string controllers = line.substr(first + 1, second - first - 1);
        const bool unified = line.substr(0, first) == "0" && controllers.empty();
        if (!unified && controllers != "memory") continue;
        const fs::path root = unified ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
        const char* limit_file = unified ? "memory.max" : "memory.limit_in_bytes";
        const char* usage_file = unified ? "memory.current" : "memory.usage_in_bytes";
        for (fs::path level = line.substr(second + 1);; level = level.parent_path()) {
            const fs::path directory = root / level.relative_path();
            const auto limit = cgroup_number(directory / limit_file);
            const auto usage = cgroup_number(directory / usage_file);
            if (limit && (!least || *limit - usage.value_or(0.0) < least->bytes))
                least = MemoryLimit{*limit - usage.value_or(0.0),
                                    "the cgroup's " + std::string(limit_file) + " " +
                                        format_bytes(*limit) + " less its usage"};
            if (level == level.root_path() || level.empty()) break;
        }
    }
    return least;
}

} // namespace

MemoryEstimate estimate_memory(const Scene& scene) {
    MemoryEstimate estimate = simulation_memory(scene, run_populations(scene));
    add_preparations(scene, estimate);
    return estimate;
}

std::string format_bytes(double bytes) {
    static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    std::size_t unit = 0;
    while (bytes >= 1024.0 && unit + 1 < std::size(units)) {
        bytes /= 1024.0;
        ++unit;
    }
    char text[48];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
    return text;
}

std::string describe(const MemoryEstimate& estimate) {
    std::string parts = "particles " + format_bytes(estimate.particle_fields) +
                        ", neighbour list " + format_bytes(estimate.neighbour_list) + ", cells " +
                        format_bytes(estimate.cells);
    if (estimate.gravity_mesh > 0.0)
        parts += ", gravity mesh " + format_bytes(estimate.gravity_mesh);
    if (estimate.preparation > estimate.run())
        return format_bytes(estimate.total()) + " (" + estimate.preparation_name + "; the run " +
               format_bytes(estimate.run()) + ": " + parts + ")";
    return format_bytes(estimate.total()) + " (" + parts + ")";
}

MemoryLimit memory_limit(std::optional<double> requested_bytes) {
    std::vector<MemoryLimit> limits;
    if (const auto available = proc_kilobytes("/proc/meminfo", "MemAvailable"))
        limits.push_back({*available, "MemAvailable"});
    if (const auto cgroup = cgroup_headroom()) limits.push_back(*cgroup);
    rlimit address_space{};
    if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY) {
        const auto limit = static_cast<double>(address_space.rlim_cur);
        const double mapped = proc_kilobytes("/proc/self/status", "VmSize").value_or(0.0);
        limits.push_back({limit - mapped, "RLIMIT_AS of " + format_bytes(limit) +
                                              ", as ulimit -v or a campaign's memory_limit_mb "
                                              "sets it, less " +
                                              format_bytes(mapped) + " mapped"});
    }
    if (requested_bytes) limits.push_back({*requested_bytes, "--memory-limit"});
    if (limits.empty()) return {std::numeric_limits<double>::infinity(), "no limit found"};
    return *std::min_element(
        limits.begin(), limits.end(),
        [](const MemoryLimit& a, const MemoryLimit& b) { return a.bytes < b.bytes; });
}

void require_memory(const Scene& scene, const MemoryEstimate& estimate, const MemoryLimit& limit) {
    if (estimate.total() <= limit.bytes) return;
    throw SpecError(scene.source + " needs an estimated " + describe(estimate) + " but " +
                    format_bytes(std::max(limit.bytes, 0.0)) + " is available (" + limit.source +
                    ")");
}

} // namespace remora
