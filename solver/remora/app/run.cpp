#include "remora/app/run.hpp"

#include "remora/app/memory_estimate.hpp"
#include "remora/core/health.hpp"
#include "remora/files/output_directory.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/io/progress.hpp"
#include "remora/io/series.hpp"
#include "remora/io/snapshot.hpp"
#include "remora/measure/diagnostics.hpp"
#include "remora/measure/drag_measurements.hpp"
#include "remora/measure/shock_tube_errors.hpp"
#include "remora/spec/output_units.hpp"
#include "remora/spec/schema.hpp"
#include "remora/spec/units.hpp"
#include "remora/version.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace remora {

namespace {

namespace fs = std::filesystem;

void write_json(const fs::path& file, const nlohmann::json& document) {
    std::ofstream stream(file);
    stream << document.dump(2) << '\n';
    stream.close();
    if (!stream) throw std::runtime_error(file.string() + ": write failed");
}

nlohmann::json conservation_record(const ConservedTotals& initial, const ConservedTotals& final) {
    const double energy_scale = std::max(std::abs(initial.total_energy()), 1e-300);
    double momentum_change = 0.0;
    for (int a = 0; a < 3; ++a)
        momentum_change += std::pow(final.momentum[a] - initial.momentum[a], 2);
    const double momentum_scale = std::max({initial.momentum_scale, final.momentum_scale, 1e-300});
    return {{"energy_initial", initial.total_energy()},
            {"energy_final", final.total_energy()},
            {"energy_relative_drift",
             std::abs(final.total_energy() - initial.total_energy()) / energy_scale},
            {"momentum_initial", initial.momentum},
            {"momentum_final", final.momentum},
            {"momentum_relative_change", std::sqrt(momentum_change) / momentum_scale}};
}

// The extra snapshot datasets a scene's fields allow. Drag scenes add each particle's
// temperature change since t = 0 in K (into temperature_change), for the heating figures.
SnapshotFields extra_snapshot_fields(const Scene& scene, const Particles& particles,
                                     std::vector<double>& temperature_change) {
    SnapshotFields fields;
    if (particles.has(Field::phase))
        fields.emplace_back("Phase", &particles[Field::phase], SnapshotStorage::int32);
    if (!particles.has(Field::initial_internal_energy)) return fields;
    fields.emplace_back("InitialInternalEnergy", &particles[Field::initial_internal_energy]);
    const double mu =
        std::get<DragInitialConditions>(scene.initial_conditions).mean_molecular_weight;
    temperature_change.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i)
        temperature_change[i] = units::temperature_from_internal_energy(
            particles[Field::internal_energy][i] - particles[Field::initial_internal_energy][i], mu,
            scene.eos.gamma);
    fields.emplace_back("TemperatureChange", &temperature_change);
    return fields;
}

} // namespace

nlohmann::json run_scene(const Scene& user_scene, const RunOptions& options) {
    const auto wall_start = std::chrono::steady_clock::now();
    // Before anything is allocated or written (issue 18, defect 10): a scene too large for the
    // memory available is refused now, not killed by the kernel or std::bad_alloc later.
    const MemoryEstimate memory = estimate_memory(user_scene);
    const MemoryLimit limit = memory_limit(options.memory_limit);
    require_memory(user_scene, memory, limit);
    if (!options.quiet)
        std::fprintf(stderr, "memory: an estimated %s of %s available (%s)\n",
                     describe(memory).c_str(), format_bytes(limit.bytes).c_str(),
                     limit.source.c_str());
    OutputDirectory directory(options.out, options.overwrite);
    const nlohmann::json resolved = user_scene;
    write_json(directory.path() / "resolved.json", resolved);
    const std::string resolved_text = resolved.dump();
    const Scene scene = units::to_internal_units(user_scene);
    const UnitSystem snapshot_units = units::snapshot_units(scene.units);

    nlohmann::json initial_conditions_report;
    Simulation simulation(
        scene, assemble_initial_conditions(scene, &initial_conditions_report, !options.quiet));
    if (!options.quiet && !initial_conditions_report.is_null()) {
        nlohmann::json shown = {{"initial_conditions", initial_conditions_report}};
        express_in_output_units(shown, OutputUnits(scene.units));
        std::fprintf(stderr, "initial conditions: %s\n", shown.dump().c_str());
    }
    std::vector<std::string> snapshot_files;
    std::vector<double> temperature_change;
    auto write_snapshot_now = [&] {
        char name[32];
        std::snprintf(name, sizeof name, "snapshot_%04zu.hdf5", snapshot_files.size());
        write_snapshot(directory.path() / name, simulation.particles(), scene.box,
                       simulation.time(), snapshot_units, resolved_text,
                       extra_snapshot_fields(scene, simulation.particles(), temperature_change));
        snapshot_files.emplace_back(name);
    };
    if (snapshot_at_start(scene)) write_snapshot_now();

    const OutputUnits output_units(scene.units);
    SeriesWriter series(directory.path() / "series.csv", output_units);
    measure::DragMeasurements drag(scene, simulation, directory.path());
    const ConservedTotals initial = conserved_totals(simulation.particles());
    series.write(0, 0.0, 0.0, initial);
    ProgressSettings progress_settings;
    progress_settings.enabled = !options.quiet;
    progress_settings.t_end = scene.integrator.t_end;
    progress_settings.max_steps = scene.integrator.max_steps;
    progress_settings.show_times_as(output_units);
    ProgressReporter progress(progress_settings);
    double last_snapshot_time = 0.0;
    integrate(simulation, [&](const Simulation&, double dt, bool at_output_time) {
        series.write(simulation.steps(), simulation.time(), dt,
                     conserved_totals(simulation.particles()));
        drag.after_step(simulation, dt);
        if (at_output_time) {
            write_snapshot_now();
            last_snapshot_time = simulation.time();
        }
        progress.update(simulation.steps(), simulation.time(), dt);
    });
    if (scene.output.final_snapshot &&
        (snapshot_files.empty() || last_snapshot_time != simulation.time()))
        write_snapshot_now();
    series.close();
    progress.finish(simulation.steps(), simulation.time());

    const double wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const std::uint64_t updates = simulation.particle_updates();
    nlohmann::json result = {
        {"scene", scene.name},
        {"status", "completed"},
        {"solver_version", solver_version},
        {"particles", simulation.particles().size()},
        {"steps", simulation.steps()},
        {"time", simulation.time()},
        {"wall_time_s", wall_time},
        {"particle_updates", updates},
        {"pair_interactions", simulation.pair_interactions()},
        {"neighbour_list_builds", simulation.neighbour_list_builds()},
        {"threads", omp_get_max_threads()},
        {"ns_per_particle_update", updates ? 1e9 * wall_time / static_cast<double>(updates) : 0.0},
        {"snapshots", snapshot_files},
        {"conservation", conservation_record(initial, conserved_totals(simulation.particles()))}};
    if (!initial_conditions_report.is_null())
        result["initial_conditions"] = initial_conditions_report;
    if (scene.shock_tube) {
        const measure::ShockTubeErrors errors = measure::shock_tube_errors(
            simulation.particles(), *scene.shock_tube, scene.eos.gamma, simulation.time());
        result["shock_tube"] = {{"l1_density", errors.density},
                                {"l1_velocity", errors.velocity},
                                {"l1_pressure", errors.pressure},
                                {"particles_compared", errors.particles}};
    }
    if (drag.active())
        result["drag"] = drag.finish(initial_conditions_report.value("medium_density", 0.0));
    express_in_output_units(result, output_units);
    require_valid(result, "result", "result record");
    write_json(directory.path() / "result.json", result);
    directory.commit();
    return result;
}

} // namespace remora
