#include "remora/io/hdf5_file.hpp"
#include "remora/io/initial_conditions_file.hpp"
#include "remora/io/snapshot.hpp"
#include "remora/spec/units.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace remora;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
const Box unit_box{};

// A fresh directory per test, so that tests never see each other's files.
class SnapshotIo : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
        directory =
            fs::temp_directory_path() /
            ("remora_snapshot_io_" + std::to_string(std::random_device{}()) + "_" + test->name());
        fs::create_directories(directory);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    void TearDown() override { fs::remove_all(directory); }
    fs::path directory;
};

Particles sample_particles(std::size_t count) {
    Particles particles(count);
    std::mt19937_64 random(42);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (Field field : hydro_fields()) {
        particles.enable(field);
        for (double& value : particles[field])
            value = uniform(random);
    }
    for (std::size_t i = 0; i < count; ++i)
        particles.ids()[i] = (std::uint64_t{1} << 40) + 7 * i;
    return particles;
}

// A dataset as the malformed-file tests build it: written from doubles into any file type.
struct Column {
    std::vector<hsize_t> shape;
    std::vector<double> values;
    hid_t file_type;
};
using GasTable = std::map<std::string, Column>;

GasTable valid_gas(std::size_t count) {
    std::vector<double> coordinates, velocities, ids;
    for (std::size_t i = 0; i < count; ++i) {
        coordinates.insert(coordinates.end(), {(i + 0.5) / count, 0.25, 0.75});
        velocities.insert(velocities.end(), {1.0, -1.0, 0.5 * i});
        ids.push_back(100.0 + i);
    }
    return {{"Coordinates", {{count, 3}, coordinates, H5T_IEEE_F64LE}},
            {"Velocities", {{count, 3}, velocities, H5T_IEEE_F64LE}},
            {"Masses", {{count}, std::vector<double>(count, 0.125), H5T_IEEE_F64LE}},
            {"InternalEnergy", {{count}, std::vector<double>(count, 1.5), H5T_IEEE_F64LE}},
            {"SmoothingLength", {{count}, std::vector<double>(count, 0.25), H5T_IEEE_F64LE}},
            {"ParticleIDs", {{count}, ids, H5T_STD_U64LE}}};
}

void write_gas(const fs::path& file, const GasTable& gas) {
    hdf5::FileHandle output(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    hdf5::GroupHandle group(
        H5Gcreate2(output.get(), "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    for (const auto& [name, column] : gas) {
        hdf5::DataspaceHandle space(
            H5Screate_simple(static_cast<int>(column.shape.size()), column.shape.data(), nullptr));
        hdf5::DatasetHandle dataset(H5Dcreate2(group.get(), name.c_str(), column.file_type,
                                               space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        ASSERT_GE(dataset.get(), 0) << name;
        if (column.values.empty()) continue;
        ASSERT_GE(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           column.values.data()),
                  0)
            << name;
    }
}

void expect_rejected(const fs::path& file, const std::string& expected, const Box& box = unit_box) {
    try {
        read_initial_conditions(file, box);
        ADD_FAILURE() << "accepted " << file;
    } catch (const std::runtime_error& error) {
        EXPECT_EQ(std::string(error.what()).rfind(file.string() + ": ", 0), 0u) << error.what();
        EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    }
}

template <class Value>
std::vector<Value> read_attribute(hid_t file, const char* object, const char* name,
                                  hid_t memory_type) {
    hdf5::AttributeHandle attribute(H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT));
    hdf5::DataspaceHandle space(H5Aget_space(attribute.get()));
    std::vector<Value> values(std::max<hssize_t>(H5Sget_simple_extent_npoints(space.get()), 0));
    EXPECT_GE(H5Aread(attribute.get(), memory_type, values.data()), 0) << object << " " << name;
    return values;
}

std::string read_string_attribute(hid_t file, const char* object, const char* name) {
    hdf5::AttributeHandle attribute(H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT));
    hdf5::TypeHandle type(H5Aget_type(attribute.get()));
    std::string text(H5Tget_size(type.get()), '\0');
    EXPECT_GE(H5Aread(attribute.get(), type.get(), text.data()), 0) << object << " " << name;
    return text.substr(0, text.find('\0'));
}

TEST_F(SnapshotIo, RoundTripIsExact) {
    const Particles written = sample_particles(257);
    write_snapshot(directory / "snap.hdf5", written, unit_box, 0.5, UnitSystem{}, "{}");
    const Particles read = read_initial_conditions(directory / "snap.hdf5", unit_box);
    ASSERT_EQ(read.size(), written.size());
    EXPECT_EQ(read.ids(), written.ids());
    for (Field field : {Field::position_x, Field::position_y, Field::position_z, Field::velocity_x,
                        Field::velocity_y, Field::velocity_z, Field::mass, Field::internal_energy,
                        Field::smoothing_length})
        EXPECT_EQ(read[field], written[field]) << field_name(field);
    EXPECT_FALSE(read.has(Field::density));
}

std::vector<double> read_dataset(hid_t file, const char* name) {
    hdf5::DatasetHandle dataset(H5Dopen2(file, name, H5P_DEFAULT));
    hdf5::DataspaceHandle space(H5Dget_space(dataset.get()));
    std::vector<double> values(std::max<hssize_t>(H5Sget_simple_extent_npoints(space.get()), 0));
    EXPECT_GE(
        H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0)
        << name;
    return values;
}

// The solver's astro units (Mpc, 1e10 Msun, km/s) go to GADGET's defaults (kpc, 1e10 Msun,
// km/s), which yt assumes for a GADGET file it is told no units of: lengths and times times
// 1000 exactly, densities over 1e9, everything else as given.
TEST_F(SnapshotIo, HeaderUnitsAndExtraFieldsAreWritten) {
    const Particles particles = sample_particles(10);
    const std::vector<double> pressure(10, 2.5);
    const std::string scene = "{\"scene\": \"" + std::string(200000, 'x') + "\"}";
    const Box box{{1.0, 2.0, 4.0}, true};
    const UnitSystem astro = units::snapshot_units(UnitSystemName::astro);
    write_snapshot(directory / "snap.hdf5", particles, box, 1.25, astro, scene,
                   {{"Pressure", &pressure}});
    EXPECT_FALSE(fs::exists(directory / "snap.hdf5.tmp"));

    hdf5::FileHandle file(H5Fopen((directory / "snap.hdf5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    const hid_t id = file.get();
    using Doubles = std::vector<double>;
    using Counts = std::vector<std::uint32_t>;
    EXPECT_EQ(read_attribute<double>(id, "Header", "BoxSize", H5T_NATIVE_DOUBLE),
              Doubles({1000, 2000, 4000}));
    EXPECT_EQ(read_attribute<std::uint32_t>(id, "Header", "NumPart_ThisFile", H5T_NATIVE_UINT32),
              Counts({10, 0, 0, 0, 0, 0}));
    EXPECT_EQ(read_attribute<std::uint32_t>(id, "Header", "NumPart_Total", H5T_NATIVE_UINT32),
              Counts({10, 0, 0, 0, 0, 0}));
    EXPECT_EQ(
        read_attribute<std::uint32_t>(id, "Header", "NumPart_Total_HighWord", H5T_NATIVE_UINT32),
        Counts(6, 0));
    EXPECT_EQ(read_attribute<double>(id, "Header", "MassTable", H5T_NATIVE_DOUBLE), Doubles(6, 0));
    EXPECT_EQ(read_attribute<double>(id, "Header", "Time", H5T_NATIVE_DOUBLE), Doubles{1250});
    EXPECT_EQ(read_attribute<double>(id, "Header", "Redshift", H5T_NATIVE_DOUBLE), Doubles{0});
    for (const auto& [name, value] :
         {std::pair{"NumFilesPerSnapshot", 1}, {"Flag_Entropy_ICs", 0}, {"Dimension", 3}})
        EXPECT_EQ(read_attribute<int>(id, "Header", name, H5T_NATIVE_INT), std::vector<int>{value})
            << name;
    EXPECT_EQ(read_string_attribute(id, "Header", "Code"), "remora");
    EXPECT_EQ(read_string_attribute(id, "Header", "RemoraScene"), scene);
    const double kpc = units::centimetres_per_mpc / 1000;
    for (const auto& [name, value] : {std::pair{"Unit length in cgs (U_L)", kpc},
                                      {"Unit mass in cgs (U_M)", 1e10 * units::grams_per_msun},
                                      {"Unit time in cgs (U_t)", kpc / units::centimetres_per_km},
                                      {"Unit current in cgs (U_I)", 1.0},
                                      {"Unit temperature in cgs (U_T)", 1.0}})
        EXPECT_EQ(read_attribute<double>(id, "Units", name, H5T_NATIVE_DOUBLE), Doubles{value})
            << name;

    const auto times = [](const std::vector<double>& values, double factor) {
        Doubles product;
        for (double value : values)
            product.push_back(value * factor);
        return product;
    };
    const Doubles coordinates = read_dataset(id, "PartType0/Coordinates");
    const std::array axes{Field::position_x, Field::position_y, Field::position_z};
    for (std::size_t i = 0; i < 10; ++i)
        for (std::size_t axis = 0; axis < 3; ++axis)
            EXPECT_EQ(coordinates[3 * i + axis], 1000 * particles[axes[axis]][i]);
    EXPECT_EQ(read_dataset(id, "PartType0/SmoothingLength"),
              times(particles[Field::smoothing_length], 1000));
    EXPECT_EQ(read_dataset(id, "PartType0/Density"), times(particles[Field::density], 1e-9));
    EXPECT_EQ(read_dataset(id, "PartType0/Masses"), particles[Field::mass]);
    EXPECT_EQ(read_dataset(id, "PartType0/InternalEnergy"), particles[Field::internal_energy]);
    EXPECT_EQ(read_dataset(id, "PartType0/Pressure"), pressure);
}

// Dimensionless snapshots (code units, the glass cache) keep their numbers and a Units group
// of ones.
TEST_F(SnapshotIo, CodeUnitsAreWrittenAsTheyAre) {
    const Particles particles = sample_particles(10);
    write_snapshot(directory / "snap.hdf5", particles, Box{{0.25, 0.25, 0.25}, true}, 0.5,
                   units::snapshot_units(UnitSystemName::code), "{}");
    hdf5::FileHandle file(H5Fopen((directory / "snap.hdf5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    const hid_t id = file.get();
    EXPECT_EQ(read_attribute<double>(id, "Header", "BoxSize", H5T_NATIVE_DOUBLE),
              std::vector<double>{0.25});
    EXPECT_EQ(read_attribute<double>(id, "Header", "Time", H5T_NATIVE_DOUBLE),
              std::vector<double>{0.5});
    for (const char* name :
         {"Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)"})
        EXPECT_EQ(read_attribute<double>(id, "Units", name, H5T_NATIVE_DOUBLE),
                  std::vector<double>{1.0})
            << name;
    EXPECT_EQ(read_dataset(id, "PartType0/SmoothingLength"), particles[Field::smoothing_length]);
    EXPECT_EQ(read_dataset(id, "PartType0/Density"), particles[Field::density]);
}

// Read back into the solver's astro units, a snapshot in kpc gives each length to within one
// ulp (x * 1000 * 0.001 is not always x) and every other number exactly.
TEST_F(SnapshotIo, AstroSnapshotsReadBackIntoTheSolversUnits) {
    const Particles written = sample_particles(1000);
    const UnitSystem astro = units::snapshot_units(UnitSystemName::astro);
    write_snapshot(directory / "snap.hdf5", written, unit_box, 0.0, astro, "{}");
    InitialConditionsReading reading;
    reading.internal_units = astro;
    const Particles read = read_initial_conditions(directory / "snap.hdf5", unit_box, reading);
    ASSERT_EQ(read.size(), written.size());
    for (Field field :
         {Field::position_x, Field::position_y, Field::position_z, Field::smoothing_length})
        for (std::size_t i = 0; i < read.size(); ++i)
            EXPECT_LE(std::abs(read[field][i] - written[field][i]),
                      std::nextafter(written[field][i], inf) - written[field][i])
                << field_name(field) << " of particle " << i;
    for (Field field : {Field::velocity_x, Field::velocity_y, Field::velocity_z, Field::mass,
                        Field::internal_energy})
        EXPECT_EQ(read[field], written[field]) << field_name(field);
}

// Only lengths are converted, so other mass or velocity units have no GADGET form.
TEST_F(SnapshotIo, OtherDimensionalUnitsAreRefused) {
    const UnitSystem gadget_in_round_numbers{3.0857e21, 1.989e43, 3.0857e16, 1.0, 1.0};
    EXPECT_THROW(write_snapshot(directory / "snap.hdf5", sample_particles(3), unit_box, 0.0,
                                gadget_in_round_numbers, "{}"),
                 std::invalid_argument);
    EXPECT_FALSE(fs::exists(directory / "snap.hdf5"));
    EXPECT_FALSE(fs::exists(directory / "snap.hdf5.tmp"));
}

// Phase is a label: stored as int32, so that readers compare integers, and read back as the
// solver's phase field; float64 Phase, as remora wrote it before, still reads.
TEST_F(SnapshotIo, PhaseIsWrittenAsIntegers) {
    const std::vector<double> phase = {0, 1, 1, 0, 1};
    write_snapshot(directory / "snap.hdf5", sample_particles(5), unit_box, 0.0, UnitSystem{}, "{}",
                   {{"Phase", &phase, SnapshotStorage::int32}});
    {
        hdf5::FileHandle file(
            H5Fopen((directory / "snap.hdf5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
        hdf5::DatasetHandle dataset(H5Dopen2(file.get(), "PartType0/Phase", H5P_DEFAULT));
        hdf5::TypeHandle type(H5Dget_type(dataset.get()));
        EXPECT_EQ(H5Tget_class(type.get()), H5T_INTEGER);
        EXPECT_EQ(H5Tget_size(type.get()), 4u);
        EXPECT_EQ(H5Tget_sign(type.get()), H5T_SGN_2);
    }
    EXPECT_EQ(read_initial_conditions(directory / "snap.hdf5", unit_box)[Field::phase], phase);

    for (hid_t file_type : {H5T_IEEE_F64LE, H5T_STD_I32LE, H5T_STD_U8LE}) {
        GasTable gas = valid_gas(4);
        gas["Phase"] = {{4}, {1, 0, 0, 1}, file_type};
        write_gas(directory / "ic.hdf5", gas);
        EXPECT_EQ(read_initial_conditions(directory / "ic.hdf5", unit_box)[Field::phase],
                  (std::vector<double>{1, 0, 0, 1}));
    }
}

TEST_F(SnapshotIo, IntegerFieldsRefuseValuesThatAreNotIntegers) {
    for (double value : {0.5, nan, 3e9}) {
        SCOPED_TRACE(value);
        const std::vector<double> phase = {0, value, 1};
        try {
            write_snapshot(directory / "snap.hdf5", sample_particles(3), unit_box, 0.0,
                           UnitSystem{}, "{}", {{"Phase", &phase, SnapshotStorage::int32}});
            ADD_FAILURE() << "accepted " << value;
        } catch (const std::runtime_error& error) {
            EXPECT_NE(std::string(error.what()).find("Phase: value 1 is"), std::string::npos)
                << error.what();
        }
        EXPECT_FALSE(fs::exists(directory / "snap.hdf5.tmp"));
    }
}

TEST_F(SnapshotIo, FailedWriteLeavesNoTemporaryAndKeepsTheOldFile) {
    const fs::path file = directory / "snap.hdf5";
    write_snapshot(file, sample_particles(5), unit_box, 0.0, UnitSystem{}, "{}");
    write_snapshot(file, sample_particles(6), unit_box, 0.0, UnitSystem{}, "{}");
    EXPECT_EQ(read_initial_conditions(file, unit_box).size(), 6u);
    const std::vector<double> short_field(3, 1.0);
    EXPECT_THROW(write_snapshot(file, sample_particles(7), unit_box, 0.0, UnitSystem{}, "{}",
                                {{"Short", &short_field}}),
                 std::runtime_error);
    EXPECT_FALSE(fs::exists(directory / "snap.hdf5.tmp"));
    EXPECT_EQ(read_initial_conditions(file, unit_box).size(), 6u);
}

TEST_F(SnapshotIo, AcceptsSinglePrecisionAndOtherIdTypes) {
    for (hid_t id_type : {H5T_STD_U32LE, H5T_STD_I64LE, H5T_STD_I32BE}) {
        GasTable gas = valid_gas(4);
        for (auto& [name, column] : gas)
            column.file_type = H5T_IEEE_F32LE;
        gas["ParticleIDs"].file_type = id_type;
        gas.erase("SmoothingLength");
        write_gas(directory / "ic.hdf5", gas);
        const Particles particles = read_initial_conditions(directory / "ic.hdf5", unit_box);
        EXPECT_EQ(particles.ids(), (std::vector<std::uint64_t>{100, 101, 102, 103}));
        EXPECT_EQ(particles[Field::position_x], (std::vector<double>{0.125, 0.375, 0.625, 0.875}));
        EXPECT_EQ(particles[Field::velocity_z], (std::vector<double>{0, 0.5, 1, 1.5}));
        EXPECT_EQ(particles[Field::mass], std::vector<double>(4, 0.125));
        EXPECT_FALSE(particles.has(Field::smoothing_length));
    }
}

TEST_F(SnapshotIo, PositionsOutsideAnOpenBoxAreAccepted) {
    GasTable gas = valid_gas(4);
    gas["Coordinates"].values[0] = -3.0;
    write_gas(directory / "ic.hdf5", gas);
    const Box open{{1.0, 1.0, 1.0}, false};
    EXPECT_EQ(read_initial_conditions(directory / "ic.hdf5", open)[Field::position_x][0], -3.0);
    expect_rejected(directory / "ic.hdf5", "particle 0 (id 100) has x = -3, outside");
}

TEST_F(SnapshotIo, RejectsFilesThatAreNotReadableHdf5) {
    expect_rejected(directory / "absent.hdf5", "no such file");
    std::ofstream(directory / "text.hdf5") << "not HDF5 at all\n";
    expect_rejected(directory / "text.hdf5", "not an HDF5 file");
    hdf5::File::create(directory / "empty.hdf5").close();
    expect_rejected(directory / "empty.hdf5", "/PartType0: group is missing");
    write_snapshot(directory / "none.hdf5", sample_particles(0), unit_box, 0.0, UnitSystem{}, "{}");
    expect_rejected(directory / "none.hdf5", "/PartType0/Coordinates: contains no particles");

    const fs::path truncated = directory / "truncated.hdf5";
    write_snapshot(truncated, sample_particles(100), unit_box, 0.0, UnitSystem{}, "{}");
    const auto full_size = fs::file_size(truncated);
    for (auto size : {full_size - 1, full_size / 2, std::uintmax_t{600}}) {
        fs::resize_file(truncated, size);
        expect_rejected(truncated, "cannot open the file");
    }
}

// A change that spoils a valid file, and the text the rejection must contain.
struct Malformation {
    std::function<void(GasTable&)> change;
    std::string expected;
};

TEST_F(SnapshotIo, RejectsMalformedGasDatasets) {
    const auto set = [](const char* name, std::size_t index, double value) {
        return [=](GasTable& gas) { gas[name].values[index] = value; };
    };
    const auto reshape = [](const char* name, std::vector<hsize_t> shape) {
        return [=](GasTable& gas) {
            gas[name].shape = shape;
            gas[name].values.resize(shape.size() == 1 ? shape[0] : shape[0] * shape[1], 0.5);
        };
    };
    const auto retype = [](const char* name, hid_t type) {
        return [=](GasTable& gas) { gas[name].file_type = type; };
    };
    const auto both = [](auto first, auto second) {
        return [=](GasTable& gas) { first(gas), second(gas); };
    };
    std::vector<Malformation> cases = {
        {reshape("Coordinates", {4}), "Coordinates: expected dataset of shape Nx3, found shape 4"},
        {reshape("Coordinates", {4, 2}),
         "Coordinates: expected dataset of shape Nx3, found shape 4x2"},
        {reshape("Masses", {4, 3}), "Masses: expected 1-D dataset of 4 values, found shape 4x3"},
        {reshape("Velocities", {3, 3}),
         "Velocities: expected dataset of shape 4x3, found shape 3x3"},
        {reshape("InternalEnergy", {5}), "InternalEnergy: expected 1-D dataset of 4 values"},
        {reshape("ParticleIDs", {3}), "ParticleIDs: expected 1-D dataset of 4 values"},
        {set("Coordinates", 7, nan), "Coordinates: particle 2 (id 102) has y = nan; expected a"},
        {set("Velocities", 11, -inf), "Velocities: particle 3 (id 103) has z = -inf"},
        {set("Masses", 1, nan), "Masses: particle 1 (id 101) has value nan"},
        {set("InternalEnergy", 0, inf), "InternalEnergy: particle 0 (id 100) has value inf"},
        {set("SmoothingLength", 2, nan), "SmoothingLength: particle 2 (id 102) has value nan"},
        {set("Masses", 1, 0.0), "Masses: particle 1 (id 101) has value 0; expected a positive"},
        {set("Masses", 3, -1.0), "Masses: particle 3 (id 103) has value -1"},
        {set("InternalEnergy", 2, -0.5), "InternalEnergy: particle 2 (id 102) has value -0.5"},
        {set("ParticleIDs", 3, 101),
         "ParticleIDs: particle 3 (id 101) repeats the id of particle 1"},
        {set("Coordinates", 3, 1.0), "Coordinates: particle 1 (id 101) has x = 1, outside"},
        {set("Coordinates", 5, -1e-12), "Coordinates: particle 1 (id 101) has z = -1e-12, outside"},
        {both(retype("ParticleIDs", H5T_STD_I64LE), set("ParticleIDs", 2, -5)),
         "ParticleIDs: element 2 is -5"},
        {retype("ParticleIDs", H5T_IEEE_F64LE), "ParticleIDs: expected integer values"},
        {retype("Masses", H5T_STD_I32LE), "Masses: expected floating-point values"},
    };
    for (const char* name :
         {"Coordinates", "Velocities", "Masses", "InternalEnergy", "ParticleIDs"})
        cases.push_back(
            {[=](GasTable& gas) { gas.erase(name); }, std::string(name) + ": dataset is missing"});
    for (const Malformation& malformation : cases) {
        SCOPED_TRACE(malformation.expected);
        GasTable gas = valid_gas(4);
        malformation.change(gas);
        write_gas(directory / "ic.hdf5", gas);
        expect_rejected(directory / "ic.hdf5", "/PartType0/" + malformation.expected);
    }
}

} // namespace
