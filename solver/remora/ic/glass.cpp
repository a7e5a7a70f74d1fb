#include "remora/ic/glass.hpp"

#include "remora/files/sha256.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/io/initial_conditions_file.hpp"
#include "remora/io/progress.hpp"
#include "remora/io/snapshot.hpp"
#include "remora/measure/diagnostics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <unistd.h>

namespace remora {

namespace fs = std::filesystem;

namespace {

// Bump when the relaxation algorithm changes, so that old cached glasses are not reused.
constexpr int glass_algorithm_version = 1;

// Damping per step of the relaxation: strong enough to stop sound waves ringing, weak enough
// to let particles move a few spacings.
constexpr double velocity_damping = 0.9;

Particles random_particles(long count, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Particles particles(static_cast<std::size_t>(count));
    for (const Field field : hydro_fields())
        particles.enable(field);
    for (long i = 0; i < count; ++i) {
        particles.ids()[i] = static_cast<std::uint64_t>(i + 1);
        particles[Field::position_x][i] = unit(random);
        particles[Field::position_y][i] = unit(random);
        particles[Field::position_z][i] = unit(random);
        particles[Field::mass][i] = 1.0 / static_cast<double>(count);
        particles[Field::internal_energy][i] = 1.0;
    }
    return particles;
}

GlassQuality measure_quality(const Particles& particles, long steps) {
    const auto& density = particles[Field::density];
    const auto& neighbours = particles[Field::neighbour_count];
    const double count = static_cast<double>(particles.size());
    double mean = 0.0, mean_neighbours = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        mean += density[i] / count;
        mean_neighbours += neighbours[i] / count;
    }
    double scatter = 0.0, spread = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        scatter += std::pow(density[i] / mean - 1.0, 2) / count;
        spread += std::pow(neighbours[i] - mean_neighbours, 2) / count;
    }
    return {std::sqrt(scatter), mean_neighbours, std::sqrt(spread), steps};
}

// A cached glass's quality, measured at its first reading and kept beside it, so that later
// runs need not build a simulation to measure it again (0.09-0.12 s of a 13 000-particle drag
// run's 0.22 s set-up, results/bench.md). The record names the glass file's SHA-256: a record
// for other bytes is not used.
fs::path quality_record_file(const fs::path& glass_file) {
    return glass_file.string() + ".quality.json";
}

std::optional<GlassQuality> read_quality_record(const fs::path& glass_file,
                                                const std::string& glass_sha256) {
    std::ifstream in(quality_record_file(glass_file));
    if (!in) return std::nullopt;
    const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
    const auto number = [&](const char* name) {
        return record.is_object() && record.contains(name) && record[name].is_number();
    };
    if (!number("density_scatter") || !number("neighbour_mean") || !number("neighbour_spread") ||
        record.value("glass_sha256", std::string{}) != glass_sha256)
        return std::nullopt;
    GlassQuality quality;
    quality.density_scatter = record["density_scatter"].get<double>();
    quality.neighbour_mean = record["neighbour_mean"].get<double>();
    quality.neighbour_spread = record["neighbour_spread"].get<double>();
    return quality;
}

// Written to a unique temporary file and renamed into place. A cache the run may not write to
// keeps no record; the quality is then measured at every reading, as before.
void write_quality_record(const fs::path& glass_file, const std::string& glass_sha256,
                          const GlassQuality& quality) {
    const nlohmann::json record = {{"glass_sha256", glass_sha256},
                                   {"density_scatter", quality.density_scatter},
                                   {"neighbour_mean", quality.neighbour_mean},
                                   {"neighbour_spread", quality.neighbour_spread}};
    const fs::path target = quality_record_file(glass_file);
    const fs::path unique = target.string() + "." + std::to_string(getpid()) + ".partial";
    {
        std::ofstream out(unique);
        out << record.dump() << "\n";
        if (!out.flush()) {
            std::error_code ignored;
            fs::remove(unique, ignored);
            return;
        }
    }
    std::error_code failed;
    fs::rename(unique, target, failed);
    if (failed) fs::remove(unique, failed);
}

std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t hash = 1469598103934665603ULL;
    for (const unsigned char c : text)
        hash = (hash ^ c) * 1099511628211ULL;
    return hash;
}

} // namespace

// The glass is a preparation: relaxed under the smooth, kernel-weighted h rule whatever rule
// the scene then runs, so that scenes under either rule start from the same glass.
Scene glass_relaxation_scene(double neighbours) {
    Scene scene;
    scene.name = "glass";
    scene.box = Box{{1.0, 1.0, 1.0}, true};
    scene.sph.neighbours = neighbours;
    scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count;
    scene.integrator.max_steps = 1;
    return scene;
}

Glass make_glass(long particles, const GlassConfig& config, double neighbours, bool show_progress) {
    ProgressSettings progress_settings;
    progress_settings.enabled = show_progress;
    progress_settings.label = "glass: relaxation";
    progress_settings.max_steps = config.max_steps;
    ProgressReporter progress(progress_settings);
    Simulation simulation(glass_relaxation_scene(neighbours),
                          random_particles(particles, config.seed));
    GlassQuality quality = measure_quality(simulation.particles(), 0);
    char scatter_text[64];
    while (quality.density_scatter > config.density_scatter && quality.steps < config.max_steps) {
        simulation.step(simulation.next_timestep().dt);
        // Isothermal, so that pressure follows density; damped, so that the particles settle.
        Particles& state = simulation.particles_between_steps();
        for (std::size_t i = 0; i < state.size(); ++i) {
            state[Field::internal_energy][i] = 1.0;
            for (const Field v : {Field::velocity_x, Field::velocity_y, Field::velocity_z})
                state[v][i] *= velocity_damping;
        }
        quality = measure_quality(simulation.particles(), quality.steps + 1);
        std::snprintf(scatter_text, sizeof scatter_text, "density scatter %.3g (target %.3g)",
                      quality.density_scatter, config.density_scatter);
        progress.update(quality.steps, scatter_text);
    }
    progress.finish(quality.steps);
    Glass glass;
    glass.quality = quality;
    const Particles& state = simulation.particles();
    glass.positions.reserve(state.size());
    for (std::size_t i = 0; i < state.size(); ++i)
        glass.positions.push_back({state[Field::position_x][i], state[Field::position_y][i],
                                   state[Field::position_z][i]});
    return glass;
}

fs::path glass_cache_file(const fs::path& directory, long particles, const GlassConfig& config,
                          double neighbours) {
    std::ostringstream key;
    key.precision(17);
    key << "v" << glass_algorithm_version << ";N=" << particles << ";seed=" << config.seed
        << ";method=sph_relaxation;damping=" << velocity_damping << ";N_SPH=" << neighbours
        << ";scatter=" << config.density_scatter << ";max_steps=" << config.max_steps;
    char name[96];
    std::snprintf(name, sizeof name, "glass_N%ld_seed%llu_%016llx.hdf5", particles,
                  static_cast<unsigned long long>(config.seed),
                  static_cast<unsigned long long>(fnv1a(key.str())));
    return directory / name;
}

fs::path default_glass_cache() {
    if (const char* explicit_directory = std::getenv("REMORA_GLASS_CACHE"))
        return explicit_directory;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME")) return fs::path(xdg) / "remora/glass";
    if (const char* home = std::getenv("HOME")) return fs::path(home) / ".cache/remora/glass";
    return fs::temp_directory_path() / "remora-glass";
}

Glass cached_glass(long particles, const GlassConfig& config, double neighbours,
                   const fs::path& directory, bool show_progress) {
    const fs::path file = glass_cache_file(directory, particles, config, neighbours);
    const Box unit_box{{1.0, 1.0, 1.0}, true};
    if (fs::exists(file)) {
        Particles stored = read_initial_conditions(file, unit_box);
        Glass glass;
        for (std::size_t i = 0; i < stored.size(); ++i)
            glass.positions.push_back({stored[Field::position_x][i], stored[Field::position_y][i],
                                       stored[Field::position_z][i]});
        const std::string glass_sha256 = sha256_file_hex(file);
        if (const auto recorded = read_quality_record(file, glass_sha256)) {
            glass.quality = *recorded;
        } else {
            // Measured on the file rather than trusted from its making: one density
            // evaluation, its h solved from the mean density's (the file's placeholder h = 1
            // is half the box: a search over every particle).
            std::fill(stored[Field::smoothing_length].begin(),
                      stored[Field::smoothing_length].end(), 0.0);
            const Simulation check(glass_relaxation_scene(neighbours), std::move(stored));
            glass.quality = measure_quality(check.particles(), 0);
            write_quality_record(file, glass_sha256, glass.quality);
        }
        glass.quality.from_cache = true;
        return glass;
    }
    Glass glass = make_glass(particles, config, neighbours, show_progress);
    Particles stored(glass.positions.size());
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z,
                              Field::velocity_x, Field::velocity_y, Field::velocity_z, Field::mass,
                              Field::smoothing_length, Field::density, Field::internal_energy})
        stored.enable(field);
    for (std::size_t i = 0; i < stored.size(); ++i) {
        stored.ids()[i] = i + 1;
        stored[Field::position_x][i] = glass.positions[i][0];
        stored[Field::position_y][i] = glass.positions[i][1];
        stored[Field::position_z][i] = glass.positions[i][2];
        stored[Field::mass][i] = 1.0 / static_cast<double>(stored.size());
        stored[Field::smoothing_length][i] = 1.0;
        stored[Field::density][i] = 1.0;
    }
    fs::create_directories(directory);
    const fs::path unique = file.string() + "." + std::to_string(getpid()) + ".partial";
    write_snapshot(unique, stored, unit_box, 0.0, UnitSystem{}, "{}");
    fs::rename(unique, file);
    return glass;
}

} // namespace remora
