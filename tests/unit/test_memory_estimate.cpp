// The memory estimate a scene is refused by (issue 18, defect 10): its particle counts come
// from the scene without making the particles, its parts follow the scene's switches, and it
// is honest, within a stated factor of what a real run of the solver holds at its peak.
#include "remora/app/memory_estimate.hpp"
#include "remora/ic/regions.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"
#include "support/sanitizer.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using remora::estimate_memory;
using remora::MemoryEstimate;
using remora::Scene;

const fs::path fixtures = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures";

nlohmann::json read_json(const fs::path& file) {
    return nlohmann::json::parse(std::ifstream(file));
}

// Writes the document as a scene file in the directory and loads it as the solver does.
Scene scene_from(const nlohmann::json& document, const fs::path& file) {
    std::ofstream(file) << document.dump(2);
    return remora::load_scene(file);
}

class MemoryEstimateTest : public ::testing::Test {
protected:
    void SetUp() override {
        static int sequence = 0;
        scratch = fs::temp_directory_path() /
                  ("remora_memory_" + std::to_string(getpid()) + "_" + std::to_string(sequence++));
        fs::remove_all(scratch);
        fs::create_directories(scratch);
    }
    void TearDown() override { fs::remove_all(scratch); }

    fs::path scratch;
};

// The count the estimate takes for a region is the count the generator makes: exact for boxes
// and random arrangements, and for a lattice sphere within the lattice's surface roughness.
TEST_F(MemoryEstimateTest, RegionCountsAreTheGeneratorsWithoutMakingParticles) {
    remora::RegionsInitialConditions regions;
    regions.particle_mass = 1e-4;
    remora::Region box;
    box.shape = remora::BoxShape{{0.0, 0.0, 0.0}, {1.0, 0.5, 0.25}};
    box.density = 1.0;
    box.pressure = 1.0;
    remora::Region random = box;
    random.arrangement = remora::Arrangement::random;
    remora::Region sphere = box;
    sphere.shape = remora::SphereShape{{0.5, 0.5, 0.5}, 0.4};
    const remora::Box periodic{{1.0, 1.0, 1.0}, true};
    for (const remora::Region& region : {box, random, sphere}) {
        regions.regions = {region};
        const double made =
            static_cast<double>(remora::generate_regions(regions, periodic, 5.0 / 3.0, 1).size());
        const double counted = remora::region_particle_count(region, regions.particle_mass);
        if (std::holds_alternative<remora::SphereShape>(region.shape))
            EXPECT_NEAR(counted / made, 1.0, 0.01) << counted << " against " << made;
        else
            EXPECT_EQ(counted, made);
    }
}

// A scene far beyond any machine is counted at once: no particle is made.
TEST_F(MemoryEstimateTest, CountsTheScenesOfIssue18WithoutAllocating) {
    nlohmann::json regions = read_json(fixtures / "tiny_scene.json");
    regions["initial_conditions"]["particle_mass"] = 0.25 * 0.25 * 0.25 / 1.5e13;
    const MemoryEstimate region_estimate = estimate_memory(scene_from(regions, scratch / "r.json"));
    EXPECT_NEAR(region_estimate.particles / 1.5e13, 1.0, 1e-3);
    nlohmann::json drag = read_json(fixtures / "small_drag_scene.json");
    drag["initial_conditions"]["medium"]["particles"] = 200000000;
    const MemoryEstimate drag_estimate = estimate_memory(scene_from(drag, scratch / "d.json"));
    EXPECT_EQ(drag_estimate.particles, 200000000.0 + 100.0);
    // Each particle holds its fields, ids and integrator state, at least 8 bytes a field.
    EXPECT_GT(drag_estimate.particle_fields, drag_estimate.particles * 8.0 * 20);
    EXPECT_GT(drag_estimate.neighbour_list, drag_estimate.particle_fields);
}

// The fields a scene switches on, the gravity mesh and the list's skin each add their part.
TEST_F(MemoryEstimateTest, PartsFollowTheScenesSwitches) {
    const nlohmann::json base = read_json(fixtures / "tiny_scene.json");
    const MemoryEstimate plain = estimate_memory(scene_from(base, scratch / "plain.json"));
    EXPECT_EQ(plain.particles, 512.0);
    EXPECT_EQ(plain.gravity_mesh, 0.0);

    nlohmann::json balsara = base;
    balsara["viscosity"] = {{"balsara", true}};
    const MemoryEstimate with_balsara = estimate_memory(scene_from(balsara, scratch / "b.json"));
    // Three more fields (divergence, curl, factor) of 8 bytes for each of the 512 particles.
    EXPECT_DOUBLE_EQ(with_balsara.particle_fields - plain.particle_fields, 512.0 * 3 * 8);
    EXPECT_EQ(with_balsara.neighbour_list, plain.neighbour_list);

    nlohmann::json skin = base;
    skin["sph"]["neighbour_skin"] = 0.5;
    EXPECT_GT(estimate_memory(scene_from(skin, scratch / "s.json")).neighbour_list,
              plain.neighbour_list);

    nlohmann::json drag = read_json(fixtures / "small_drag_scene.json");
    drag["gravity"] = {{"type", "periodic"}, {"softening", 0.075}, {"mesh", 32}};
    const MemoryEstimate periodic = estimate_memory(scene_from(drag, scratch / "g.json"));
    // Two meshes of 32^3 reals and 32^2 x 17 modes of potential, gradient and Green's function.
    EXPECT_DOUBLE_EQ(periodic.gravity_mesh, 2 * (8.0 * 32 * 32 * 32 + 40.0 * 32 * 32 * 17));
}

// A file's particles are counted from its dataset's extent; a file that cannot be read counts
// none, so that its reader, not the estimate, says what is wrong with it.
TEST_F(MemoryEstimateTest, FileParticlesAreCountedFromTheDatasetExtent) {
    const fs::path file = scratch / "ics.hdf5";
    const auto exported = remora::testing::run_solver(
        {"ic", "export", (fixtures / "tiny_scene.json").string(), "--out", file.string()});
    ASSERT_EQ(exported.exit_code, 0) << exported.error_output;
    nlohmann::json scene = read_json(fixtures / "tiny_scene.json");
    scene["initial_conditions"] = {{"type", "file"}, {"file", file.string()}};
    EXPECT_EQ(estimate_memory(scene_from(scene, scratch / "file.json")).particles, 512.0);
    fs::remove(file);
    EXPECT_EQ(estimate_memory(scene_from(scene, scratch / "missing.json")).particles, 0.0);
}

TEST(MemoryFormat, BinaryUnitsToThreeDigits) {
    EXPECT_EQ(remora::format_bytes(96), "96 B");
    EXPECT_EQ(remora::format_bytes(1024), "1 KiB");
    EXPECT_EQ(remora::format_bytes(41.2 * 1024 * 1024 * 1024), "41.2 GiB");
    EXPECT_EQ(remora::format_bytes(1.5 * 1024 * 1024 * 1024 * 1024 * 1024), "1.5 PiB");
}

TEST(MemoryLimit, TheRequestedLimitAppliesWhenItIsTheSmallest) {
    const remora::MemoryLimit limit = remora::memory_limit(1024.0);
    EXPECT_EQ(limit.bytes, 1024.0);
    EXPECT_EQ(limit.source, "--memory-limit");
    const remora::MemoryLimit machine = remora::memory_limit();
    EXPECT_GT(machine.bytes, 1024.0 * 1024.0);
    EXPECT_NE(machine.source, "--memory-limit");
}

// The peak resident memory of a solver run, in bytes; -1 when it did not finish with exit
// code 0. The glass cache is the test's own, so that the runs make their glasses alike.
double peak_resident_bytes(const std::vector<std::string>& arguments, const fs::path& glass) {
    setenv("REMORA_GLASS_CACHE", glass.c_str(), 1);
    const remora::testing::SolverOutcome outcome = remora::testing::run_solver(arguments);
    unsetenv("REMORA_GLASS_CACHE");
    return outcome.exit_code == 0 ? outcome.peak_resident_bytes : -1.0;
}

// The estimate against the peak resident memory of the small drag scene with its medium grown
// to 20000 particles (so that the particles, not the binary, fill the memory) and its glass,
// clump relaxation and run cut to a few steps, less the binary's baseline (the peak of the
// tiny 512-particle scene). Measured on 2026-12-18, one thread: peak 103.2 MiB, baseline
// 17.8 MiB, estimate 87.5 MiB, a ratio of 1.02 (0.97 with two threads); the sod, sedov and noh
// scenes cut to 3 steps gave 1.08, 1.04 and 0.96, 20000- and 100000-particle boxes 1.02 to 1.14.
// The bounds allow for the allocator and for the pairs a particular particle set holds.
TEST_F(MemoryEstimateTest, EstimateIsWithinAFactorOfThePeakResidentMemory) {
    if (remora::testing::sanitized_build)
        GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the solver's";
    nlohmann::json drag = read_json(fixtures / "small_drag_scene.json");
    drag["initial_conditions"]["medium"]["particles"] = 20000;
    drag["initial_conditions"]["medium"]["glass"] = {{"seed", 1}, {"max_steps", 2}};
    drag["initial_conditions"]["clump"]["relaxation_time"] = 0.05;
    drag["integrator"] = {{"max_steps", 2}, {"courant", 0.3}};
    const fs::path scene_file = scratch / "drag_20000.json";
    const MemoryEstimate estimate = estimate_memory(scene_from(drag, scene_file));
    const fs::path glass = scratch / "glass";
    const double baseline =
        peak_resident_bytes({"run", (fixtures / "tiny_scene.json").string(), "--out",
                             (scratch / "tiny").string(), "--quiet", "--threads", "1"},
                            glass);
    const double peak =
        peak_resident_bytes({"run", scene_file.string(), "--out", (scratch / "drag").string(),
                             "--quiet", "--threads", "1"},
                            glass);
    ASSERT_GT(baseline, 0.0) << "the tiny scene did not run";
    ASSERT_GT(peak, baseline) << "the drag scene did not run";
    const double ratio = estimate.total() / (peak - baseline);
    EXPECT_GT(ratio, 0.7) << "estimate " << remora::format_bytes(estimate.total()) << ", peak "
                          << remora::format_bytes(peak) << ", baseline "
                          << remora::format_bytes(baseline);
    EXPECT_LT(ratio, 1.4) << "estimate " << remora::format_bytes(estimate.total()) << ", peak "
                          << remora::format_bytes(peak) << ", baseline "
                          << remora::format_bytes(baseline);
}

} // namespace
