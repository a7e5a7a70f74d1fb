// The solver binary on bad input: exit code 2, a message naming the file, the field and the
// reason, and no output directory (neither --out nor a .NAME.partial-* sibling) left behind.
#include "support/sanitizer.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

constexpr int exit_bad_input = 2;

const fs::path fixture_directory = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/bad_scenes";

// A valid scene small enough to finish in milliseconds; each fixture is a small edit of it.
constexpr const char* tiny_scene = R"({
  "name": "tiny_box",
  "box": {"size": [0.25, 0.25, 0.25], "periodic": true},
  "sph": {"neighbours": 58, "symmetrisation": "arithmetic"},
  "integrator": {"max_steps": 2, "courant": 0.3},
  "initial_conditions": {
    "type": "regions",
    "particle_mass": 3.0517578125e-05,
    "regions": [
      {"shape": {"type": "box", "min": [0, 0, 0], "max": [0.25, 0.25, 0.25]}, "density": 1.0, "pressure": 1.0}
    ]
  },
  "output": {"snapshot_times": [0.0]}
})";

using remora::testing::entry_names;
using remora::testing::missing_phrases;
using remora::testing::partial_siblings;
using remora::testing::run_solver;
using remora::testing::sanitized_build;
using remora::testing::SolverOutcome;

std::string read_text(const fs::path& file) {
    std::ifstream stream(file);
    return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

// A fresh scratch directory per test; the solver's --out is scratch/out.
class SolverCommandLine : public ::testing::Test {
protected:
    void SetUp() override {
        static int sequence = 0;
        scratch = fs::temp_directory_path() / ("remora_bad_scenes_" + std::to_string(getpid()) +
                                               "_" + std::to_string(sequence++));
        fs::remove_all(scratch);
        fs::create_directories(scratch);
        out = scratch / "out";
    }
    void TearDown() override { fs::remove_all(scratch); }

    fs::path write_tiny_scene() const {
        const fs::path scene = scratch / "tiny_box.json";
        std::ofstream(scene) << tiny_scene;
        return scene;
    }

    fs::path scratch;
    fs::path out;
};

struct BadScene {
    const char* fixture; // file name under tests/fixtures/bad_scenes, also the test name
    std::vector<std::string> expected; // substrings of the message: pointer, reason
};

void PrintTo(const BadScene& scene, std::ostream* stream) {
    *stream << scene.fixture;
}

const std::vector<BadScene> bad_scenes = {
    {"missing_name", {"at /: ", "Missing required property 'name'"}},
    {"missing_initial_conditions", {"at /: ", "Missing required property 'initial_conditions'"}},
    {"box_size_string", {"at /box/size: ", "'type' constraint"}},
    {"box_size_two_items", {"at /box/size: ", "no fewer than 3 elements"}},
    {"negative_particle_mass", {"at /initial_conditions/particle_mass: ", "greater than 0"}},
    {"zero_neighbours", {"at /sph/neighbours: ", "greater than or equal to 8"}},
    {"unknown_symmetrisation", {"at /sph/symmetrisation: ", "enum"}},
    {"unknown_force_form", {"at /sph/force_form: ", "enum"}},
    {"unknown_viscosity_type", {"at /viscosity/type: ", "enum"}},
    {"grad_h_without_split", {"at /sph/grad_h: ", "grad-h terms need force_form split"}},
    {"grad_h_with_neighbour_count",
     {"at /sph/grad_h: ", "/sph/smoothing_length_rule", "not neighbour_count"}},
    {"smoothing_length_rule_renamed",
     {"at /sph/smoothing_length_rule: ", "\"weighted_count\"", "\"neighbour_count\""}},
    {"fractional_neighbours", {"at /sph/neighbours: ", "not a whole number"}},
    {"decoupling_without_drag", {"at /sph/decoupling: ", "phase decoupling needs a drag scene"}},
    {"alpha_minimum_above_maximum",
     {"at /viscosity/alpha_evolution/minimum: ", "must not exceed viscosity.alpha"}},
    {"unknown_top_level_key", {"at /: ", "'colour'"}},
    {"misspelt_neighbours", {"at /sph: ", "'neighbors'"}},
    {"trailing_comma", {"malformed JSON", "line 5"}},
    // Found by fuzz/scene_fuzzer: the parser reports this as out_of_range, not a parse error.
    {"number_overflow", {"malformed JSON", "number overflow"}},
    {"region_pressure_and_internal_energy",
     {"at /initial_conditions/regions/0: ", "exactly one child schema"}},
    {"region_without_pressure_or_energy",
     {"at /initial_conditions/regions/0: ", "Missing required property 'pressure'"}},
    {"integrator_without_stop", {"at /integrator: ", "Missing required property 't_end'"}},
    {"courant_above_one", {"at /integrator/courant: ", "less than or equal to 1"}},
    {"snapshot_after_t_end", {"at /output/snapshot_times/1: ", "after integrator.t_end"}},
    {"individual_with_periodic_gravity",
     {"at /integrator/time_steps: ", "individual time steps need gravity type none or clump"}},
    {"individual_with_constant_velocity",
     {"at /integrator/time_steps: ", "individual time steps need clump_mode free"}},
    {"region_outside_box", {"at /initial_conditions/regions/0/shape: ", "inside the periodic box"}},
    {"region_holds_no_particle", {"/initial_conditions/regions/0", "holds no particle"}},
    {"initial_conditions_file_missing",
     {"/initial_conditions/file", (fixture_directory / "missing.hdf5").string(), "no such file"}},
    {"drag_medium_file_missing",
     {"/initial_conditions/medium/file", (fixture_directory / "missing_medium.hdf5").string(),
      "no such file"}},
    {"initial_conditions_file_not_hdf5",
     {"/initial_conditions/file", (fixture_directory / "not_hdf5.hdf5").string(),
      "not an HDF5 file"}},
};

// Issue 18: --threads 0 was refused with a 309-digit upper bound.
TEST_F(SolverCommandLine, ThreadCountOutOfRangeIsRefusedBriefly) {
    const SolverOutcome outcome =
        run_solver({"run", write_tiny_scene().string(), "--out", out.string(), "--threads", "0"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input);
    EXPECT_NE(outcome.error_output.find("--threads: Value 0 not in range 1 to 4096"),
              std::string::npos)
        << outcome.error_output;
    EXPECT_LT(outcome.error_output.size(), 200u) << outcome.error_output;
    EXPECT_FALSE(fs::exists(out));
}

// Issue 18: --overwrite replaced a regular file, and --out . ran the whole scene before its
// rename failed; both are refused before the run, leaving the file and the directory as they
// were.
TEST_F(SolverCommandLine, OverwriteRefusesAFileAndTheWorkingDirectory) {
    const fs::path scene = write_tiny_scene();
    std::ofstream(out) << "a user's notes";
    SolverOutcome outcome =
        run_solver({"run", scene.string(), "--out", out.string(), "--overwrite", "--quiet"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input);
    EXPECT_NE(outcome.error_output.find("is a file, not an output directory"), std::string::npos)
        << outcome.error_output;
    EXPECT_EQ(read_text(out), "a user's notes");

    const fs::path before = fs::current_path();
    fs::current_path(scratch);
    outcome = run_solver({"run", scene.string(), "--out", ".", "--overwrite", "--quiet"});
    fs::current_path(before);
    EXPECT_EQ(outcome.exit_code, exit_bad_input);
    EXPECT_NE(outcome.error_output.find("is the working directory"), std::string::npos)
        << outcome.error_output;
    EXPECT_EQ(partial_siblings(scratch), std::vector<std::string>{}) << "left in " << scratch;
}

// Lowers this process's soft RLIMIT_AS, which the solvers it starts inherit, while it lives: a
// solver that allocated instead of refusing then fails at once instead of taking the machine's
// memory. None under AddressSanitizer, whose shadow memory needs terabytes of address space.
class AddressSpaceCap {
public:
    explicit AddressSpaceCap(rlim_t bytes) {
        if (sanitized_build || getrlimit(RLIMIT_AS, &saved_) != 0) return;
        rlimit capped = saved_;
        capped.rlim_cur = std::min<rlim_t>(bytes, saved_.rlim_max);
        active_ = setrlimit(RLIMIT_AS, &capped) == 0;
    }
    ~AddressSpaceCap() {
        if (active_) setrlimit(RLIMIT_AS, &saved_);
    }
    AddressSpaceCap(const AddressSpaceCap&) = delete;
    AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

private:
    rlimit saved_{};
    bool active_ = false;
};

// Issue 18, defect 10: a drag scene of 2e8 particles allocated until the kernel killed it
// (exit 137, no message), and a region scene of 1.5e13 took 44 s and 12.6 GB to fail with
// std::bad_alloc. Each is refused from its estimate before anything is allocated or written,
// exit 2, with the estimate and the limit that applied.
TEST_F(SolverCommandLine, SceneBeyondTheMemoryIsRefusedBeforeAllocating) {
    nlohmann::json drag = nlohmann::json::parse(
        std::ifstream(fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/small_drag_scene.json"));
    drag["initial_conditions"]["medium"]["particles"] = 200000000;
    nlohmann::json regions = nlohmann::json::parse(tiny_scene);
    regions["initial_conditions"]["particle_mass"] = 0.25 * 0.25 * 0.25 / 1.5e13;
    const AddressSpaceCap cap(rlim_t{4} << 30);
    for (const auto& [name, document] :
         {std::pair{"drag_2e8.json", drag}, std::pair{"regions_1.5e13.json", regions}}) {
        const fs::path scene = scratch / name;
        std::ofstream(scene) << document.dump(2);
        const SolverOutcome outcome = run_solver({"run", scene.string(), "--out", out.string()});
        EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
        EXPECT_EQ(missing_phrases(outcome.error_output,
                                  {scene.string() + " needs an estimated ", "particles ",
                                   "neighbour list ", " is available ("}),
                  std::vector<std::string>{})
            << outcome.error_output;
        if (!sanitized_build) {
            EXPECT_NE(outcome.error_output.find("(RLIMIT_AS of 4 GiB"), std::string::npos)
                << outcome.error_output;
        }
        EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(partial_siblings(out), std::vector<std::string>{});
    }
}

// --memory-limit SIZE caps the estimate a run (or an export) may have: the tiny scene's is
// about 2 MiB, refused under 1M and run under 1G.
TEST_F(SolverCommandLine, MemoryLimitRefusesBelowTheEstimateAndRunsAbove) {
    const std::string scene = write_tiny_scene().string();
    SolverOutcome outcome =
        run_solver({"run", scene, "--out", out.string(), "--quiet", "--memory-limit", "1M"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_EQ(missing_phrases(outcome.error_output, {scene + " needs an estimated ",
                                                     "but 1 MiB is available (--memory-limit)"}),
              std::vector<std::string>{})
        << outcome.error_output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(partial_siblings(out), std::vector<std::string>{});
    const fs::path file = scratch / "ics.hdf5";
    outcome = run_solver({"ic", "export", scene, "--out", file.string(), "--memory-limit", "1M"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find("(--memory-limit)"), std::string::npos)
        << outcome.error_output;
    EXPECT_FALSE(fs::exists(file));

    outcome = run_solver({"run", scene, "--out", out.string(), "--quiet", "--memory-limit", "1G"});
    EXPECT_EQ(outcome.exit_code, 0) << outcome.error_output;
    EXPECT_TRUE(fs::is_regular_file(out / "result.json"));
}

class RejectsBadScene : public SolverCommandLine, public ::testing::WithParamInterface<BadScene> {};

TEST_P(RejectsBadScene, ExitsTwoNamingFileAndFieldWithoutOutput) {
    const fs::path scene = fixture_directory / (std::string(GetParam().fixture) + ".json");
    ASSERT_TRUE(fs::exists(scene)) << scene;
    const SolverOutcome outcome = run_solver({"run", scene.string(), "--out", out.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find(scene.string()), std::string::npos)
        << "the message does not name the scene file:\n"
        << outcome.error_output;
    EXPECT_EQ(missing_phrases(outcome.error_output, GetParam().expected),
              std::vector<std::string>{})
        << "in:\n"
        << outcome.error_output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(entry_names(scratch), std::vector<std::string>{}) << "left behind in " << scratch;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, RejectsBadScene, ::testing::ValuesIn(bad_scenes),
                         [](const ::testing::TestParamInfo<BadScene>& info) {
                             return std::string(info.param.fixture);
                         });

TEST_F(SolverCommandLine, RunsValidTinyScene) {
    const SolverOutcome outcome =
        run_solver({"run", write_tiny_scene().string(), "--out", out.string(), "--quiet"});
    ASSERT_EQ(outcome.exit_code, 0) << outcome.error_output;
    for (const char* name : {"resolved.json", "series.csv", "result.json", "snapshot_0000.hdf5"})
        EXPECT_TRUE(fs::is_regular_file(out / name) && fs::file_size(out / name) > 0) << name;
    EXPECT_NE(read_text(out / "result.json").find("\"completed\""), std::string::npos);
    EXPECT_EQ(partial_siblings(out), std::vector<std::string>{});
}

// `solver ic export`: writes the file, then refuses to replace it without --overwrite, and
// refuses a directory that does not exist, each with exit code 2 and the path.
TEST_F(SolverCommandLine, IcExportWritesOnceAndNamesWhatItRefuses) {
    const std::string scene = write_tiny_scene().string();
    const fs::path file = scratch / "ics.hdf5";
    SolverOutcome outcome = run_solver({"ic", "export", scene, "--out", file.string()});
    ASSERT_EQ(outcome.exit_code, 0) << outcome.error_output;
    ASSERT_TRUE(fs::is_regular_file(file));
    const auto written = fs::last_write_time(file);
    outcome = run_solver({"ic", "export", scene, "--out", file.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input);
    EXPECT_NE(outcome.error_output.find(file.string() + ": exists"), std::string::npos)
        << outcome.error_output;
    EXPECT_EQ(fs::last_write_time(file), written);
    outcome = run_solver({"ic", "export", scene, "--out", file.string(), "--overwrite"});
    EXPECT_EQ(outcome.exit_code, 0) << outcome.error_output;
    const fs::path nowhere = scratch / "no_such_directory" / "ics.hdf5";
    outcome = run_solver({"ic", "export", scene, "--out", nowhere.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input);
    EXPECT_NE(outcome.error_output.find("no such directory"), std::string::npos)
        << outcome.error_output;
    fs::remove(file);
    EXPECT_EQ(entry_names(scratch), std::vector<std::string>{"tiny_box.json"});
}

TEST_F(SolverCommandLine, RejectsOutputWhoseParentDoesNotExist) {
    const fs::path nested = scratch / "no_such_parent" / "out";
    const SolverOutcome outcome =
        run_solver({"run", write_tiny_scene().string(), "--out", nested.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find(nested.string()), std::string::npos)
        << outcome.error_output;
    EXPECT_FALSE(fs::exists(nested.parent_path()));
}

// Root ignores permission bits, so the unwritable places are ones no user can write: /proc.
TEST_F(SolverCommandLine, RejectsUnwritableOutput) {
    for (const fs::path& target :
         {fs::path("/proc/remora_out"), fs::path("/proc/remora_forbidden/out")}) {
        const SolverOutcome outcome =
            run_solver({"run", write_tiny_scene().string(), "--out", target.string()});
        EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
        EXPECT_NE(outcome.error_output.find(target.string()), std::string::npos)
            << outcome.error_output;
        EXPECT_FALSE(fs::exists(target));
        EXPECT_EQ(partial_siblings(target), std::vector<std::string>{});
    }
}

TEST_F(SolverCommandLine, RejectsEmptyOutputPath) {
    const SolverOutcome outcome = run_solver({"run", write_tiny_scene().string(), "--out", ""});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
}

TEST_F(SolverCommandLine, LeavesExistingOutputUntouchedWithoutOverwrite) {
    fs::create_directories(out);
    std::ofstream(out / "marker.txt") << "earlier run";
    const SolverOutcome outcome =
        run_solver({"run", write_tiny_scene().string(), "--out", out.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find("already exists"), std::string::npos)
        << outcome.error_output;
    EXPECT_EQ(entry_names(out), std::vector<std::string>{"marker.txt"});
    EXPECT_EQ(read_text(out / "marker.txt"), "earlier run");
    EXPECT_EQ(partial_siblings(out), std::vector<std::string>{});
}

TEST_F(SolverCommandLine, RejectsMissingSceneFile) {
    const fs::path scene = scratch / "no_such_scene.json";
    const SolverOutcome outcome = run_solver({"run", scene.string(), "--out", out.string()});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find(scene.string()), std::string::npos) << outcome.error_output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(partial_siblings(out), std::vector<std::string>{});
}

TEST_F(SolverCommandLine, RejectsRunWithoutArguments) {
    const SolverOutcome outcome = run_solver({"run"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    EXPECT_NE(outcome.error_output.find("required"), std::string::npos) << outcome.error_output;
}

} // namespace
