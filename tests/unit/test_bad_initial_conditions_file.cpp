// A malformed HDF5 initial-conditions file is bad input, like a malformed scene: never a crash
// and never a run on wrong data, but a message that names the file, the dataset, the reason and
// (where one applies) the particle's index and id; the solver exits with code 2 and leaves no
// output directory. Each case starts from a valid snapshot written by the project's own writer
// and damages one thing in it with the HDF5 C API or by cutting the file short.
#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/io/hdf5_file.hpp"
#include "remora/io/initial_conditions_file.hpp"
#include "remora/io/snapshot.hpp"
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
#include <stdexcept>
#include <string>
#include <vector>

namespace remora {
namespace {

namespace fs = std::filesystem;

constexpr int exit_bad_input = 2;

const fs::path tiny_scene_file = fs::path(REMORA_SOURCE_DIR) / "tests/fixtures/tiny_scene.json";

// The tiny scene: an 8^3 lattice in a periodic box of side 0.25.
constexpr std::size_t particle_count = 512;
constexpr double box_length = 0.25;
constexpr double particle_mass = 3.0517578125e-05;

// Ids that differ from the file order, so that a message naming the id is told apart from one
// naming only the index.
std::uint64_t id_of(std::size_t index) {
    return 1000 + 3 * index;
}

// The particle every single-value case damages, and its label in the reader's messages.
constexpr std::size_t damaged = 37;
std::string damaged_label() {
    return "particle " + std::to_string(damaged) + " (id " + std::to_string(id_of(damaged)) + ")";
}

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

void require_success(std::int64_t status, const fs::path& file, const std::string& action) {
    if (status < 0) throw std::runtime_error(file.string() + ": cannot " + action);
}

// The project's HDF5 layer opens files read-only; damaging one needs write access.
hdf5::FileHandle open_for_writing(const fs::path& file) {
    hdf5::FileHandle handle(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    require_success(handle.get(), file, "open for writing");
    return handle;
}

template <class Value>
void edit_values(const fs::path& file, const std::string& dataset_path, hid_t memory_type,
                 const std::function<void(std::vector<Value>&)>& edit) {
    const hdf5::FileHandle handle = open_for_writing(file);
    const hdf5::DatasetHandle dataset(H5Dopen2(handle.get(), dataset_path.c_str(), H5P_DEFAULT));
    require_success(dataset.get(), file, "open " + dataset_path);
    const hdf5::DataspaceHandle space(H5Dget_space(dataset.get()));
    const auto count = H5Sget_simple_extent_npoints(space.get());
    require_success(count, file, "read the shape of " + dataset_path);
    std::vector<Value> values(static_cast<std::size_t>(count));
    require_success(
        H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), file,
        "read " + dataset_path);
    edit(values);
    require_success(
        H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), file,
        "write " + dataset_path);
}

// Sets one stored value of a floating-point dataset; flat_index counts components.
std::function<void(const fs::path&)> set_value(std::string dataset_path, std::size_t flat_index,
                                               double value) {
    return [=](const fs::path& file) {
        edit_values<double>(file, dataset_path, H5T_NATIVE_DOUBLE,
                            [&](std::vector<double>& values) { values.at(flat_index) = value; });
    };
}

std::function<void(const fs::path&)> set_id(std::size_t index, std::uint64_t id) {
    return [=](const fs::path& file) {
        edit_values<std::uint64_t>(
            file, "PartType0/ParticleIDs", H5T_NATIVE_UINT64,
            [&](std::vector<std::uint64_t>& values) { values.at(index) = id; });
    };
}

std::function<void(const fs::path&)> remove_object(std::string object_path) {
    return [=](const fs::path& file) {
        const hdf5::FileHandle handle = open_for_writing(file);
        require_success(H5Ldelete(handle.get(), object_path.c_str(), H5P_DEFAULT), file,
                        "delete " + object_path);
    };
}

// Deletes the dataset and writes one of the given shape and element type in its place.
template <class Value>
std::function<void(const fs::path&)> replace_dataset(std::string dataset_path,
                                                     std::vector<hsize_t> shape, hid_t file_type,
                                                     hid_t memory_type, std::vector<Value> values) {
    return [=](const fs::path& file) {
        remove_object(dataset_path)(file);
        const hdf5::FileHandle handle = open_for_writing(file);
        const hdf5::DataspaceHandle space(
            H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
        const hdf5::DatasetHandle dataset(H5Dcreate2(handle.get(), dataset_path.c_str(), file_type,
                                                     space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                                     H5P_DEFAULT));
        require_success(dataset.get(), file, "create " + dataset_path);
        require_success(
            H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            file, "write " + dataset_path);
    };
}

// Deletes the dataset and declares one of the given shape in its place without writing it: a few
// bytes of file, whatever the shape.
std::function<void(const fs::path&)> declare_unwritten(std::string dataset_path,
                                                       std::vector<hsize_t> shape) {
    return [=](const fs::path& file) {
        remove_object(dataset_path)(file);
        const hdf5::FileHandle handle = open_for_writing(file);
        const hdf5::DataspaceHandle space(
            H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
        const hdf5::DatasetHandle dataset(H5Dcreate2(handle.get(), dataset_path.c_str(),
                                                     H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                                     H5P_DEFAULT, H5P_DEFAULT));
        require_success(dataset.get(), file, "create " + dataset_path);
    };
}

std::function<void(const fs::path&)> cut_to_fraction(double fraction) {
    return [=](const fs::path& file) {
        fs::resize_file(file, static_cast<std::uintmax_t>(fraction * fs::file_size(file)));
    };
}

struct MalformedFile {
    const char* name; // also the test name
    std::function<void(const fs::path&)> damage;
    std::vector<std::string> expected; // substrings of the message: dataset, reason, particle
};

void PrintTo(const MalformedFile& malformed, std::ostream* stream) {
    *stream << malformed.name;
}

const std::vector<MalformedFile> malformed_files = {
    {"truncated_to_half",
     cut_to_fraction(0.5),
     {"cannot open the file (truncated?)", "truncated file"}},
    {"truncated_to_nothing", cut_to_fraction(0.0), {"not an HDF5 file"}},
    {"not_hdf5",
     [](const fs::path& file) { std::ofstream(file) << "x,y,z,mass\n0.1,0.1,0.1,1e-5\n"; },
     {"not an HDF5 file"}},
    {"gas_group_missing", remove_object("PartType0"), {"/PartType0: group is missing"}},
    {"velocities_missing",
     remove_object("PartType0/Velocities"),
     {"/PartType0/Velocities: dataset is missing"}},
    {"coordinates_two_columns",
     replace_dataset("PartType0/Coordinates", {particle_count, 2}, H5T_IEEE_F64LE,
                     H5T_NATIVE_DOUBLE, std::vector<double>(2 * particle_count, 0.1)),
     {"/PartType0/Coordinates: expected dataset of shape Nx3, found shape 512x2"}},
    {"masses_one_short",
     replace_dataset("PartType0/Masses", {particle_count - 1}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                     std::vector<double>(particle_count - 1, particle_mass)),
     {"/PartType0/Masses: expected 1-D dataset of 512 values, found shape 511"}},
    {"particle_ids_floating_point",
     replace_dataset("PartType0/ParticleIDs", {particle_count}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                     std::vector<double>(particle_count, 1.0)),
     {"/PartType0/ParticleIDs: expected integer values, found floating-point data"}},
    {"particle_id_negative",
     replace_dataset("PartType0/ParticleIDs", {particle_count}, H5T_STD_I64LE, H5T_NATIVE_INT64,
                     std::vector<std::int64_t>(particle_count, -5)),
     {"/PartType0/ParticleIDs: element 0 is -5; expected non-negative integers"}},
    {"particle_id_duplicate",
     set_id(damaged, id_of(12)),
     {"/PartType0/ParticleIDs: particle 37 (id " + std::to_string(id_of(12)) +
      ") repeats the id of particle 12"}},
    // Found by fuzz/ic_file_fuzzer: the reader allocated what the shape declared, 2^31
    // particles for a 2 KB file, before reading a value.
    {"coordinates_never_written",
     declare_unwritten("PartType0/Coordinates", {hsize_t{1} << 31, 3}),
     {"/PartType0/Coordinates: holds none of the data its shape 2147483648x3 declares"}},
    {"velocities_never_written",
     declare_unwritten("PartType0/Velocities", {particle_count, 3}),
     {"/PartType0/Velocities: holds none of the data its shape 512x3 declares"}},
    {"position_nan",
     set_value("PartType0/Coordinates", 3 * damaged + 1, not_a_number),
     {"/PartType0/Coordinates: " + damaged_label() + " has y = nan; expected a finite value"}},
    {"position_outside_box",
     set_value("PartType0/Coordinates", 3 * damaged, box_length),
     {"/PartType0/Coordinates: " + damaged_label() +
      " has x = 0.25, outside the periodic box [0, 0.25)"}},
    {"position_below_box",
     set_value("PartType0/Coordinates", 3 * damaged + 2, -1e-9),
     {"/PartType0/Coordinates: " + damaged_label() +
      " has z = -1e-09, outside the periodic box [0, 0.25)"}},
    {"velocity_infinite",
     set_value("PartType0/Velocities", 3 * damaged + 2, infinity),
     {"/PartType0/Velocities: " + damaged_label() + " has z = inf; expected a finite value"}},
    {"mass_zero",
     set_value("PartType0/Masses", damaged, 0.0),
     {"/PartType0/Masses: " + damaged_label() + " has value 0; expected a positive mass"}},
    {"mass_negative",
     set_value("PartType0/Masses", damaged, -particle_mass),
     {"/PartType0/Masses: " + damaged_label() +
      " has value -3.0517578125e-05; expected a positive mass"}},
    {"internal_energy_negative",
     set_value("PartType0/InternalEnergy", damaged, -1.0),
     {"/PartType0/InternalEnergy: " + damaged_label() +
      " has value -1; expected a non-negative internal energy"}},
    {"internal_energy_nan",
     set_value("PartType0/InternalEnergy", damaged, not_a_number),
     {"/PartType0/InternalEnergy: " + damaged_label() + " has value nan; expected a finite value"}},
    {"smoothing_length_negative",
     set_value("PartType0/SmoothingLength", damaged, -0.01),
     {"/PartType0/SmoothingLength: " + damaged_label() +
      " has value -0.01; expected a non-negative smoothing length"}},
    {"smoothing_length_nan",
     set_value("PartType0/SmoothingLength", damaged, not_a_number),
     {"/PartType0/SmoothingLength: " + damaged_label() +
      " has value nan; expected a finite value"}},
};

// The valid snapshot that every case damages a copy of.
void write_valid_snapshot(const fs::path& file) {
    const Scene scene = load_scene(tiny_scene_file);
    Particles particles = assemble_initial_conditions(scene);
    if (particles.size() != particle_count)
        throw std::logic_error("the tiny scene no longer has " + std::to_string(particle_count) +
                               " particles");
    const Simulation simulation(scene, std::move(particles));
    // Ids by file slot: the simulation keeps its particles in cell order.
    Particles written = simulation.particles();
    for (std::size_t i = 0; i < written.size(); ++i)
        written.ids()[i] = id_of(i);
    write_snapshot(file, written, scene.box, 0.0, UnitSystem{}, "{}");
}

// The tiny scene, starting from the given file instead of its generated lattice.
fs::path write_scene_reading(const fs::path& initial_conditions, const fs::path& directory) {
    nlohmann::json scene = nlohmann::json::parse(std::ifstream(tiny_scene_file));
    scene["initial_conditions"] = {{"type", "file"}, {"file", initial_conditions.string()}};
    const fs::path file = directory / "scene.json";
    std::ofstream(file) << scene.dump(2);
    return file;
}

// A fresh scratch directory per test, holding ic.hdf5; the solver's --out is scratch/out.
class ScratchDirectory : public ::testing::Test {
protected:
    void SetUp() override {
        static int sequence = 0;
        scratch = fs::temp_directory_path() /
                  ("remora_bad_ic_" + std::to_string(getpid()) + "_" + std::to_string(sequence++));
        fs::remove_all(scratch);
        fs::create_directories(scratch);
        file = scratch / "ic.hdf5";
        out = scratch / "out";
    }
    void TearDown() override { fs::remove_all(scratch); }

    fs::path scratch;
    fs::path file;
    fs::path out;
};

// The cases would prove nothing if the undamaged file or the scene around it were rejected.
TEST_F(ScratchDirectory, UndamagedSnapshotRuns) {
    write_valid_snapshot(file);
    const Particles particles = read_initial_conditions(file, load_scene(tiny_scene_file).box);
    EXPECT_EQ(particles.size(), particle_count);
    EXPECT_EQ(particles.ids()[damaged], id_of(damaged));
    const testing::SolverOutcome outcome = testing::run_solver(
        {"run", write_scene_reading(file, scratch).string(), "--out", out.string(), "--quiet"});
    EXPECT_EQ(outcome.exit_code, 0) << outcome.error_output;
}

// Rewrites a dataset as chunked and deflate-compressed, as SWIFT and h5py often store data.
void store_compressed(const fs::path& file, const std::string& dataset_path) {
    const hdf5::FileHandle handle = open_for_writing(file);
    hdf5::DatasetHandle dataset(H5Dopen2(handle.get(), dataset_path.c_str(), H5P_DEFAULT));
    require_success(dataset.get(), file, "open " + dataset_path);
    const hdf5::TypeHandle type(H5Dget_type(dataset.get()));
    const hdf5::DataspaceHandle space(H5Dget_space(dataset.get()));
    std::vector<unsigned char> bytes(
        static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())) *
        H5Tget_size(type.get()));
    require_success(H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()),
                    file, "read " + dataset_path);
    dataset.close();
    require_success(H5Ldelete(handle.get(), dataset_path.c_str(), H5P_DEFAULT), file,
                    "delete " + dataset_path);
    std::vector<hsize_t> chunk(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.get())));
    H5Sget_simple_extent_dims(space.get(), chunk.data(), nullptr);
    chunk[0] = 100; // 512 particles: the last chunk overhangs the extent
    const hdf5::PropertyListHandle creation(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(creation.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(creation.get(), 6);
    const hdf5::DatasetHandle compressed(H5Dcreate2(handle.get(), dataset_path.c_str(), type.get(),
                                                    space.get(), H5P_DEFAULT, creation.get(),
                                                    H5P_DEFAULT));
    require_success(compressed.get(), file, "create " + dataset_path);
    require_success(
        H5Dwrite(compressed.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), file,
        "write " + dataset_path);
}

// The check that every dataset is fully written must count chunks, not bytes: compressed data
// takes fewer bytes than its extent, and HDF5's own space status calls it partly allocated.
TEST_F(ScratchDirectory, CompressedChunkedSnapshotIsRead) {
    write_valid_snapshot(file);
    for (const char* name : {"Coordinates", "Velocities", "Masses", "InternalEnergy", "ParticleIDs",
                             "SmoothingLength"})
        store_compressed(file, std::string("PartType0/") + name);
    const Particles particles = read_initial_conditions(file, load_scene(tiny_scene_file).box);
    EXPECT_EQ(particles.size(), particle_count);
    EXPECT_EQ(particles.ids()[damaged], id_of(damaged));
}

// Each case damages its own copy of one valid snapshot, written once for the suite.
class MalformedInitialConditionsFile : public ScratchDirectory,
                                       public ::testing::WithParamInterface<MalformedFile> {
protected:
    static void SetUpTestSuite() {
        pristine = fs::temp_directory_path() /
                   ("remora_bad_ic_pristine_" + std::to_string(getpid()) + ".hdf5");
        write_valid_snapshot(pristine);
    }
    static void TearDownTestSuite() { fs::remove(pristine); }

    void SetUp() override {
        ScratchDirectory::SetUp();
        fs::copy_file(pristine, file);
        GetParam().damage(file);
    }

    static fs::path pristine;
};

fs::path MalformedInitialConditionsFile::pristine;

TEST_P(MalformedInitialConditionsFile, ReaderNamesFileDatasetAndReason) {
    const Scene scene = load_scene(tiny_scene_file);
    try {
        read_initial_conditions(file, scene.box);
        FAIL() << "the damaged file was read without an error";
    } catch (const std::runtime_error& error) {
        const std::string message = error.what();
        EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0U)
            << "the message does not start with the file: " << message;
        EXPECT_EQ(testing::missing_phrases(message, GetParam().expected),
                  std::vector<std::string>{})
            << "in: " << message;
    }
}

TEST_P(MalformedInitialConditionsFile, SolverExitsTwoWithoutOutput) {
    const fs::path scene = write_scene_reading(file, scratch);
    const testing::SolverOutcome outcome =
        testing::run_solver({"run", scene.string(), "--out", out.string(), "--quiet"});
    EXPECT_EQ(outcome.exit_code, exit_bad_input) << outcome.error_output;
    const std::string where = scene.string() + ": at /initial_conditions/file: " + file.string();
    EXPECT_NE(outcome.error_output.find(where), std::string::npos)
        << "missing '" << where << "' in:\n"
        << outcome.error_output;
    EXPECT_EQ(testing::missing_phrases(outcome.error_output, GetParam().expected),
              std::vector<std::string>{})
        << "in:\n"
        << outcome.error_output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(testing::entry_names(scratch), (std::vector<std::string>{"ic.hdf5", "scene.json"}))
        << "left behind in " << scratch;
}

INSTANTIATE_TEST_SUITE_P(Cases, MalformedInitialConditionsFile,
                         ::testing::ValuesIn(malformed_files),
                         [](const ::testing::TestParamInfo<MalformedFile>& info) {
                             return std::string(info.param.name);
                         });

} // namespace
} // namespace remora
