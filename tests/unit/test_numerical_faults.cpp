// Numerical trouble must stop a run before a wrong number reaches a snapshot or a result record:
// a NaN or Inf, a negative density or internal energy, a time step below dt_min, or an h
// iteration that does not converge. Each fault is injected into the tiny scene, and the
// NumericalError must name the particle where it arose, the step and the quantity. Through the
// solver binary such a run exits with code 3 and writes nothing (README, "Outputs").
#include "remora/core/health.hpp"
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/integrate/step_loop.hpp"
#include "remora/spec/scene_file.hpp"
#include "support/solver_process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace remora {
namespace {

namespace fs = std::filesystem;

constexpr int exit_numerical = 3;

const fs::path tiny_scene_file = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/tiny_scene.json";

// The tiny scene's generator numbers its 512 particles from 1.
constexpr std::uint64_t lowest_id = 1;
constexpr std::uint64_t highest_id = 512;

// Faults go into the particle at this index, wherever the cell ordering has put it.
constexpr std::size_t injected_index = 37;

// Most faults are injected after this many steps, so that the step in the message is not just
// the initial 0. The error comes at the end of the next step, when the forces see the fault.
constexpr long mid_run = 2;
// Into the initial conditions instead: the error comes from the first force evaluation.
constexpr long at_start = 0;

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

struct InjectedFault {
    const char* name; // also the test name
    std::function<void(Scene&)> configure;
    // Changes the particle at injected_index, after injection_step steps; empty when the scene
    // alone causes the fault.
    std::function<void(Particles&, std::size_t)> inject;
    long injection_step;
    long expected_step;
    const char* quantity;
    const char* problem; // part of the text after the quantity
};

void PrintTo(const InjectedFault& fault, std::ostream* stream) {
    *stream << fault.name;
}

std::function<void(Particles&, std::size_t)> set_field(Field field, double value) {
    return [=](Particles& particles, std::size_t i) { particles[field][i] = value; };
}

std::function<void(Particles&, std::size_t)> scale_field(Field field, double factor) {
    return [=](Particles& particles, std::size_t i) { particles[field][i] *= factor; };
}

void keep_scene(Scene&) {}

const std::vector<InjectedFault> injected_faults = {
    {"internal_energy_nan", keep_scene, set_field(Field::internal_energy, not_a_number), mid_run,
     mid_run + 1, "internal_energy", "is nan"},
    {"internal_energy_infinite", keep_scene, set_field(Field::internal_energy, infinity), mid_run,
     mid_run + 1, "internal_energy", "is inf"},
    // At the start: between steps a negative u would first reach the time step's cooling limit,
    // which no run can, as every step ends with the check.
    {"internal_energy_negative", keep_scene, set_field(Field::internal_energy, -1.0), at_start,
     at_start, "internal_energy", "is negative (-1)"},
    {"mass_nan", keep_scene, set_field(Field::mass, not_a_number), mid_run, mid_run + 1, "mass",
     "is nan"},
    // About 4.4 masses of the particle's neighbours fall inside its own kernel at the weight of
    // its centre, and its nearest neighbours see it at 40% of that weight: a mass of -8 makes
    // its own density negative and leaves theirs positive.
    {"density_negative", keep_scene, scale_field(Field::mass, -8.0), mid_run, mid_run + 1,
     "density", "is not positive (-"},
    // A million times the internal energy makes the particle's Courant step about 4e-6, a
    // thousandth of the others'.
    {"time_step_below_floor_mid_run", [](Scene& scene) { scene.integrator.dt_min = 1e-4; },
     scale_field(Field::internal_energy, 1e6), mid_run, mid_run + 1, "time_step",
     "e-06, below dt_min = 0.0001 (courant limit)"},
    {"time_step_below_floor",
     [](Scene& scene) { scene.integrator.dt_min = 1.0; },
     {},
     at_start,
     at_start,
     "time_step",
     "fell to 0.00404"},
    {"smoothing_length_not_converged",
     [](Scene& scene) {
         // Only the smooth rules iterate; the study's neighbour count is a selection.
         scene.sph.smoothing_length_rule = SmoothingLengthRule::weighted_count;
         scene.sph.h_max_iterations = 1;
         scene.sph.h_tolerance = 1e-9;
     },
     {},
     at_start,
     at_start,
     "smoothing_length",
     "did not converge in 1 iterations"},
};

class InjectedFaultStopsRun : public ::testing::TestWithParam<InjectedFault> {};

TEST_P(InjectedFaultStopsRun, NamingParticleStepAndQuantity) {
    const InjectedFault& fault = GetParam();
    Scene scene = load_scene(tiny_scene_file);
    scene.integrator.max_steps = mid_run + 4;
    fault.configure(scene);
    Particles initial = assemble_initial_conditions(scene);
    std::uint64_t injected_id = 0;
    auto inject = [&](Particles& particles) {
        injected_id = particles.ids()[injected_index];
        fault.inject(particles, injected_index);
    };
    if (fault.inject && fault.injection_step == at_start) inject(initial);
    try {
        Simulation simulation(scene, std::move(initial));
        integrate(simulation, [&](const Simulation&, double, bool) {
            if (fault.inject && simulation.steps() == fault.injection_step)
                inject(simulation.particles_between_steps());
        });
        FAIL() << "the run reached its end";
    } catch (const NumericalError& error) {
        EXPECT_EQ(error.step, fault.expected_step);
        EXPECT_EQ(error.quantity, fault.quantity);
        if (fault.inject)
            EXPECT_EQ(error.particle_id, injected_id);
        else
            EXPECT_TRUE(error.particle_id >= lowest_id && error.particle_id <= highest_id)
                << error.particle_id;
        const std::string message = error.what();
        const std::string prefix = "numerical failure at step " +
                                   std::to_string(fault.expected_step) + ", particle id " +
                                   std::to_string(error.particle_id) + ": " + fault.quantity + " ";
        EXPECT_EQ(message.rfind(prefix, 0), 0U)
            << "'" << message << "' does not start '" << prefix << "'";
        EXPECT_NE(message.find(fault.problem), std::string::npos)
            << "missing '" << fault.problem << "' in: " << message;
    }
}

INSTANTIATE_TEST_SUITE_P(Faults, InjectedFaultStopsRun, ::testing::ValuesIn(injected_faults),
                         [](const ::testing::TestParamInfo<InjectedFault>& info) {
                             return std::string(info.param.name);
                         });

// The check itself, on every field the scene enables (Balsara's included): one bad value
// anywhere is found and named, whatever the field.
TEST(ParticleHealthCheck, NamesEveryFieldHoldingANonFiniteValue) {
    Scene scene = load_scene(tiny_scene_file);
    scene.viscosity.balsara = true;
    const Simulation simulation(scene, assemble_initial_conditions(scene));
    const Particles& healthy = simulation.particles();
    ASSERT_NO_THROW(check_particles(healthy, 9));
    for (const Field field : healthy.enabled_fields())
        for (const double value : {not_a_number, infinity, -infinity}) {
            SCOPED_TRACE(std::string(field_name(field)) + " = " + std::to_string(value));
            Particles particles = healthy;
            particles[field][injected_index] = value;
            try {
                check_particles(particles, 9);
                ADD_FAILURE() << "not caught";
            } catch (const NumericalError& error) {
                EXPECT_EQ(error.particle_id, healthy.ids()[injected_index]);
                EXPECT_EQ(error.step, 9);
                EXPECT_EQ(error.quantity, field_name(field));
            }
        }
}

TEST(ParticleHealthCheck, NamesOutOfRangeDensitySmoothingLengthAndInternalEnergy) {
    const Scene scene = load_scene(tiny_scene_file);
    const Simulation simulation(scene, assemble_initial_conditions(scene));
    const Particles& healthy = simulation.particles();
    struct OutOfRange {
        Field field;
        double value;
        const char* problem;
    };
    for (const auto& [field, value, problem] :
         {OutOfRange{Field::density, 0.0, "is not positive (0)"},
          OutOfRange{Field::density, -1.0, "is not positive (-1)"},
          OutOfRange{Field::smoothing_length, 0.0, "is not positive (0)"},
          OutOfRange{Field::smoothing_length, -0.5, "is not positive (-0.5)"},
          OutOfRange{Field::internal_energy, -0.25, "is negative (-0.25)"}}) {
        SCOPED_TRACE(std::string(field_name(field)) + " = " + std::to_string(value));
        Particles particles = healthy;
        particles[field][injected_index] = value;
        try {
            check_particles(particles, 4);
            ADD_FAILURE() << "not caught";
        } catch (const NumericalError& error) {
            EXPECT_EQ(error.particle_id, healthy.ids()[injected_index]);
            const std::string expected = "numerical failure at step 4, particle id " +
                                         std::to_string(error.particle_id) + ": " +
                                         std::string(field_name(field)) + " " + problem;
            EXPECT_EQ(error.what(), expected);
        }
    }
}

// End to end: the solver binary on scenes whose settings cause the fault.
class NumericalFaultThroughSolver : public ::testing::Test {
protected:
    void SetUp() override {
        static int sequence = 0;
        scratch =
            fs::temp_directory_path() / ("remora_numerical_faults_" + std::to_string(getpid()) +
                                         "_" + std::to_string(sequence++));
        fs::remove_all(scratch);
        fs::create_directories(scratch);
        out = scratch / "out";
    }
    void TearDown() override { fs::remove_all(scratch); }

    // Runs the tiny scene with the given JSON merge patch and checks the common outcome: exit
    // code 3 and nothing written, neither --out nor a staging sibling.
    std::string run_failing(const nlohmann::json& patch) const {
        nlohmann::json scene = nlohmann::json::parse(std::ifstream(tiny_scene_file));
        scene.merge_patch(patch);
        const fs::path scene_file = scratch / "scene.json";
        std::ofstream(scene_file) << scene.dump(2);
        const testing::SolverOutcome outcome =
            testing::run_solver({"run", scene_file.string(), "--out", out.string(), "--quiet"});
        EXPECT_EQ(outcome.exit_code, exit_numerical) << outcome.error_output;
        EXPECT_FALSE(fs::exists(out));
        EXPECT_EQ(testing::entry_names(scratch), std::vector<std::string>{"scene.json"})
            << "left behind in " << scratch;
        return outcome.error_output;
    }

    fs::path scratch;
    fs::path out;
};

TEST_F(NumericalFaultThroughSolver, TimeStepBelowFloorExitsThree) {
    const std::string message = run_failing({{"integrator", {{"dt_min", 1.0}}}});
    for (const char* expected : {"error: numerical failure at step 0, particle id ",
                                 ": time_step fell to 0.00404", "below dt_min = 1 (courant limit)"})
        EXPECT_NE(message.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                             << message;
}

TEST_F(NumericalFaultThroughSolver, UnconvergedSmoothingLengthExitsThree) {
    const std::string message = run_failing({{"sph",
                                              {{"smoothing_length_rule", "weighted_count"},
                                               {"h_max_iterations", 1},
                                               {"h_tolerance", 1e-9}}}});
    for (const char* expected : {"error: numerical failure at step 0, particle id ",
                                 ": smoothing_length did not converge in 1 iterations"})
        EXPECT_NE(message.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                             << message;
}

} // namespace
} // namespace remora
