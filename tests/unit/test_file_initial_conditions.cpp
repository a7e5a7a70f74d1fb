// A scene can start from an HDF5 file in the GADGET/SWIFT layout: a snapshot of one run,
// read back as the initial conditions of another, continues the same evolution.
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/io/hdf5_file.hpp"
#include "remora/io/initial_conditions_file.hpp"
#include "remora/io/snapshot.hpp"
#include "remora/spec/scene_file.hpp"
#include "remora/spec/units.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace remora {
namespace {

TEST(FileInitialConditions, SnapshotRestartsTheSameEvolution) {
    const Scene generated = load_scene(REMORA_SOURCE_DIR "/tests/fixtures/tiny_scene.json");
    Simulation original(generated, assemble_initial_conditions(generated));
    const auto file = std::filesystem::temp_directory_path() / "remora_file_ic_test.hdf5";
    write_snapshot(file, original.particles(), generated.box, 0.0, UnitSystem{}, "{}");

    Scene from_file = generated;
    from_file.initial_conditions = FileInitialConditions{file};
    Simulation restarted(from_file, assemble_initial_conditions(from_file));
    std::filesystem::remove(file);
    ASSERT_EQ(restarted.particles().size(), original.particles().size());
    for (int step = 0; step < 3; ++step) {
        const double dt = original.next_timestep().dt;
        original.step(dt);
        restarted.step(dt);
    }
    // The file carries the solved h, the generator starts from a guess: both converge to the
    // same root within h_tolerance, so states agree to about that.
    const auto& a = original.particles();
    const auto& b = restarted.particles();
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.ids()[i], b.ids()[i]);
        for (const Field field :
             {Field::position_x, Field::velocity_x, Field::internal_energy, Field::density})
            EXPECT_NEAR(a[field][i], b[field][i], 1e-5 * (std::abs(a[field][i]) + 1e-3))
                << field_name(field) << " of particle " << a.ids()[i];
    }
}

// A small file in another code's layout: two particles, an energy dataset by name, and a Units
// group when units are given (length, mass and time in cgs).
struct ForeignFile {
    std::vector<double> x, y, z, vx, mass, energy;
    std::string energy_name;
    std::optional<std::array<double, 3>> units;
    std::vector<std::uint64_t> ids{7, 9};

    void write(const std::filesystem::path& file) const {
        hdf5::File output = hdf5::File::create(file);
        if (units) {
            hdf5::Group group = output.create_group("Units");
            group.write_attribute("Unit length in cgs (U_L)", (*units)[0]);
            group.write_attribute("Unit mass in cgs (U_M)", (*units)[1]);
            group.write_attribute("Unit time in cgs (U_t)", (*units)[2]);
        }
        const std::vector<double> zero(x.size(), 0.0);
        hdf5::Group gas = output.create_group("PartType0");
        gas.write_vectors("Coordinates", x, y, z);
        gas.write_vectors("Velocities", vx, zero, zero);
        gas.write_doubles("Masses", mass);
        gas.write_doubles(energy_name, energy);
        gas.write_uint64("ParticleIDs", ids);
        output.close();
    }
};

// Another code's file: lengths in kpc, masses in Msun, velocities in km/s, temperatures
// instead of internal energies. The reader converts through the Units group.
TEST(FileInitialConditions, ConvertsFromTheFilesUnitsAndTakesTemperatures) {
    const auto file = std::filesystem::temp_directory_path() / "remora_file_ic_units.hdf5";
    const double kpc = units::centimetres_per_mpc / 1e3;
    ForeignFile foreign{
        {100.0, 900.0},  {200.0, 1100.0},
        {300.0, 1500.0}, {10.0, -5.0},
        {1.7e9, 2.0e9},  {1e4, 1e7},
        "Temperature",   std::array{kpc, units::grams_per_msun, kpc / units::centimetres_per_km}};
    foreign.write(file);
    InitialConditionsReading reading;
    reading.internal_units = units::snapshot_units(UnitSystemName::astro);
    reading.energy_from_temperature = [](double kelvin) {
        return units::internal_energy_from_temperature(kelvin, 0.6, 5.0 / 3.0);
    };
    const Particles particles = read_initial_conditions(file, Box{{2.0, 2.0, 2.0}, true}, reading);
    std::filesystem::remove(file);
    ASSERT_EQ(particles.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(particles.ids()[i], foreign.ids[i]);
        EXPECT_NEAR(particles[Field::position_x][i], 1e-3 * foreign.x[i], 1e-15);
        EXPECT_NEAR(particles[Field::position_z][i], 1e-3 * foreign.z[i], 1e-15);
        EXPECT_NEAR(particles[Field::velocity_x][i], foreign.vx[i], 1e-12);
        EXPECT_NEAR(particles[Field::mass][i], 1e-10 * foreign.mass[i], 1e-25 * foreign.mass[i]);
        const double expected_energy =
            units::internal_energy_from_temperature(foreign.energy[i], 0.6, 5.0 / 3.0);
        EXPECT_NEAR(particles[Field::internal_energy][i], expected_energy, 1e-12 * expected_energy);
    }
    // Without a temperature rule the file's missing InternalEnergy is an error that names it.
    foreign.units.reset();
    foreign.write(file);
    try {
        read_initial_conditions(file, Box{{2000.0, 2000.0, 2000.0}, true});
        FAIL() << "expected an error naming InternalEnergy";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find("InternalEnergy"), std::string::npos)
            << error.what();
    }
    std::filesystem::remove(file);
}

// remora's snapshots and exports were in Mpc, 1e10 Msun and km/s (Units group stating Mpc); they
// are now in GADGET's kpc. Both read into the solver's units: the Mpc file exactly, the kpc file
// to within one ulp per length (x * 1000 * 0.001 is not always x), all else exactly.
TEST(FileInitialConditions, SnapshotsInMpcAndInKpcReadTheSame) {
    const auto file = std::filesystem::temp_directory_path() / "remora_file_ic_mpc_kpc.hdf5";
    const double mpc = units::centimetres_per_mpc;
    const double kpc = mpc / 1e3;
    const double mass = 1e10 * units::grams_per_msun;
    const ForeignFile old_file{
        {0.1 + 0.2, 1.7}, {0.3, 1.0 / 3.0},
        {1.9999, 0.7},    {500.0, -250.0},
        {0.17, 4.44045},  {2.1e4, 1.25e6},
        "InternalEnergy", std::array{mpc, mass, mpc / units::centimetres_per_km}};
    ForeignFile new_file = old_file;
    for (auto* lengths : {&new_file.x, &new_file.y, &new_file.z})
        for (double& value : *lengths)
            value *= 1000;
    new_file.units = std::array{kpc, mass, kpc / units::centimetres_per_km};
    InitialConditionsReading reading;
    reading.internal_units = units::snapshot_units(UnitSystemName::astro);
    const Box box{{2.0, 2.0, 2.0}, true};
    old_file.write(file);
    const Particles from_mpc = read_initial_conditions(file, box, reading);
    new_file.write(file);
    const Particles from_kpc = read_initial_conditions(file, box, reading);
    std::filesystem::remove(file);
    ASSERT_EQ(from_mpc.size(), 2u);
    ASSERT_EQ(from_kpc.size(), 2u);
    const std::array<const std::vector<double>*, 3> lengths{&old_file.x, &old_file.y, &old_file.z};
    const std::array axes{Field::position_x, Field::position_y, Field::position_z};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(from_mpc[axes[axis]], *lengths[axis]) << field_name(axes[axis]);
        for (std::size_t i = 0; i < 2; ++i) {
            const double x = (*lengths[axis])[i];
            EXPECT_LE(std::abs(from_kpc[axes[axis]][i] - x), std::nextafter(x, 1e300) - x)
                << field_name(axes[axis]) << " of particle " << i;
        }
    }
    for (const auto* particles : {&from_mpc, &from_kpc}) {
        EXPECT_EQ((*particles)[Field::velocity_x], old_file.vx);
        EXPECT_EQ((*particles)[Field::mass], old_file.mass);
        EXPECT_EQ((*particles)[Field::internal_energy], old_file.energy);
    }
}

// Found by fuzz/ic_file_fuzzer: values were checked before the Units group scaled them, so a
// large unit took a finite coordinate to infinity and it was accepted.
TEST(FileInitialConditions, ValuesThatTheUnitsOverflowAreRefused) {
    const auto file = std::filesystem::temp_directory_path() / "remora_file_ic_overflow.hdf5";
    const ForeignFile foreign{
        {1e10, 1.0}, {1.0, 1.0}, {1.0, 1.0},       {1.0, 1.0},
        {1.0, 1.0},  {1.0, 1.0}, "InternalEnergy", std::array{1e300, 1.0, 1e300}};
    foreign.write(file);
    try {
        read_initial_conditions(file, Box{{1.0, 1.0, 1.0}, false});
        FAIL() << "expected the overflowed coordinate to be refused";
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("Coordinates"), std::string::npos) << message;
        EXPECT_NE(message.find("finite value in the solver's units"), std::string::npos) << message;
    }
    std::filesystem::remove(file);
}

} // namespace
} // namespace remora
