// solver: runs one SPH scene, or writes its initial conditions for another code.
//   solver run SCENE.json --out DIR [--quiet] [--overwrite] [--threads N] [--memory-limit SIZE]
//   solver ic export SCENE.json --out FILE.hdf5 [--overwrite] [--threads N] [--memory-limit SIZE]
// Exit codes: 0 done, 2 bad input (spec, files, output directory, a scene whose estimated
// memory exceeds the memory available), 3 numerical failure, 1 anything else (out of memory
// among them, said so).
#include "remora/app/memory_estimate.hpp"
#include "remora/app/run.hpp"
#include "remora/core/health.hpp"
#include "remora/ic/export_initial_conditions.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/schema.hpp"
#include "remora/version.hpp"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_numerical = 3;

// The columns of Tables 2 and 3, beside the estimator that gave them.
void print_drag(const nlohmann::json& drag) {
    auto text = [](const nlohmann::json& value) {
        return value.is_number() ? std::to_string(value.get<double>()) : std::string("unmeasured");
    };
    std::printf("drag (%s, Mach %.2f): R_eff = %s Mpc by %s; R_eff/h_clump = %s, R_eff/h_hot = "
                "%s, R_eff/h_ij = %s (h_clump %.4f, h_hot %.4f, h_ij %.4f Mpc)\n",
                drag["mode"].get<std::string>().c_str(), drag["mach"].get<double>(),
                text(drag["r_eff"]).c_str(), drag["estimator"].get<std::string>().c_str(),
                text(drag["r_eff_over_h_clump"]).c_str(), text(drag["r_eff_over_h_hot"]).c_str(),
                text(drag["r_eff_over_h_ij"]).c_str(), drag["h_clump"].get<double>(),
                drag["h_hot"].get<double>(), drag["h_ij"].get<double>());
    if (drag.contains("fit") && !drag["fit"]["physical"].get<bool>())
        std::printf("the Eq. 8 fit is unphysical: %s\n",
                    drag["fit"]["reason"].get<std::string>().c_str());
}

int run_command(const std::string& scene_file, const remora::RunOptions& options, int threads) {
    if (threads > 0) omp_set_num_threads(threads);
    const remora::Scene scene = remora::load_scene(scene_file);
    const nlohmann::json result = remora::run_scene(scene, options);
    if (!options.quiet)
        std::printf("%s: %lld steps to t = %g%s, %lld particles, %.2f s (%.0f ns per "
                    "particle-update)\noutputs in %s\n",
                    scene.name.c_str(), result["steps"].get<long long>(),
                    result["time"].get<double>(),
                    (" " + result["units"]["/time"].get<std::string>()).c_str(),
                    result["particles"].get<long long>(), result["wall_time_s"].get<double>(),
                    result["ns_per_particle_update"].get<double>(), options.out.c_str());
    if (!options.quiet && result.contains("drag")) print_drag(result["drag"]);
    return 0;
}

int export_command(const std::string& scene_file, const std::filesystem::path& out, bool overwrite,
                   int threads, std::optional<double> memory_limit) {
    if (threads > 0) omp_set_num_threads(threads);
    const remora::Scene scene = remora::load_scene(scene_file);
    const std::filesystem::path directory = std::filesystem::absolute(out).parent_path();
    if (!std::filesystem::is_directory(directory))
        throw remora::SpecError(out.string() + ": no such directory " + directory.string());
    if (std::filesystem::exists(out) && !overwrite)
        throw remora::SpecError(out.string() + ": exists (--overwrite replaces it)");
    // The export assembles the scene and evaluates its first forces as a run does: the same
    // estimate, refused before anything is allocated.
    remora::require_memory(scene, remora::estimate_memory(scene),
                           remora::memory_limit(memory_limit));
    const std::size_t count = remora::export_initial_conditions(scene, out);
    std::printf("%s: %zu particles written to %s\n", scene.name.c_str(), count, out.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"remora solver: cubic-spline SPH with four force symmetrisations"};
    app.set_version_flag("--version", std::string(remora::solver_version));
    app.require_subcommand(1);

    std::string scene_file;
    remora::RunOptions options;
    int threads = 0;
    // A stated range: CLI::PositiveNumber's message printed the largest double, 309 digits.
    const CLI::Range thread_count(1, 4096);
    // A whole number and an optional unit, every unit a power of 1024 (K and KiB alike, M, G,
    // T; any case), which CLI11's AsSizeValue turns into bytes.
    std::uint64_t memory_limit_bytes = 0;
    const char* memory_limit_help =
        "Refuse the scene when its estimated memory exceeds SIZE (e.g. 800M, 2G, 512MiB; powers "
        "of 1024, a bare number is bytes), as it is refused when it exceeds the memory available "
        "(MemAvailable, the cgroup's limit, ulimit -v)";
    CLI::App* run = app.add_subcommand("run", "Run a scene and write its outputs");
    run->add_option("scene", scene_file, "Scene JSON file")->required();
    run->add_option("--out", options.out, "Output directory (appears only when complete)")
        ->required();
    run->add_flag("--quiet", options.quiet, "No progress or summary output");
    run->add_flag("--overwrite", options.overwrite, "Replace an existing output directory");
    run->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
        ->check(thread_count);
    CLI::Option* run_memory_limit =
        run->add_option("--memory-limit", memory_limit_bytes, memory_limit_help)
            ->transform(CLI::AsSizeValue(false));

    CLI::App* ic = app.add_subcommand("ic", "Initial conditions");
    ic->require_subcommand(1);
    std::filesystem::path export_file;
    bool overwrite_export = false;
    CLI::App* export_ic = ic->add_subcommand(
        "export", "Write a scene's assembled initial conditions as GADGET/SWIFT-layout HDF5");
    export_ic->add_option("scene", scene_file, "Scene JSON file")->required();
    export_ic->add_option("--out", export_file, "The HDF5 file to write")->required();
    export_ic->add_flag("--overwrite", overwrite_export, "Replace an existing file");
    export_ic->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
        ->check(thread_count);
    CLI::Option* export_memory_limit =
        export_ic->add_option("--memory-limit", memory_limit_bytes, memory_limit_help)
            ->transform(CLI::AsSizeValue(false));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        const int code = app.exit(error);
        return code == 0 ? 0 : exit_bad_input;
    }
    std::optional<double> memory_limit;
    if (*run_memory_limit || *export_memory_limit)
        memory_limit = static_cast<double>(memory_limit_bytes);
    try {
        if (*export_ic)
            return export_command(scene_file, export_file, overwrite_export, threads, memory_limit);
        options.memory_limit = memory_limit;
        return run_command(scene_file, options, threads);
    } catch (const remora::SpecError& error) {
        std::cerr << "error: " << error.what() << '\n';
        return exit_bad_input;
    } catch (const remora::NumericalError& error) {
        std::cerr << "error: " << error.what() << '\n';
        return exit_numerical;
    } catch (const std::bad_alloc&) {
        // "std::bad_alloc" alone does not say that the limit was memory (the machine's, or one
        // set for this process: ulimit -v, a campaign's memory_limit_mb).
        std::cerr << "error: out of memory: the run needs more memory than this process may "
                     "allocate\n";
        return 1;
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << '\n';
        return 1;
    }
}
