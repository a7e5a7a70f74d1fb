#include "ic_file_description.hpp"

#include "ic_file_values.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <string>
#include <vector>

namespace remora::fuzz {
namespace {

namespace fs = std::filesystem;
using hdf5::DatasetHandle;
using hdf5::DataspaceHandle;
using hdf5::FileHandle;
using hdf5::GroupHandle;
using hdf5::PropertyListHandle;
using hdf5::TypeHandle;

std::size_t element_count(const std::vector<hsize_t>& shape) {
    std::size_t count = 1;
    for (const hsize_t extent : shape)
        count *= extent;
    return count;
}

// The dataset's shape: the natural N or N x components, or one the reader must refuse. An empty
// shape is a scalar; `null` asks for a dataspace with no elements at all; `huge` for a first
// extent far beyond what the file holds (such a dataset is never written).
struct Shape {
    std::vector<hsize_t> extents;
    bool null = false;
    bool huge = false;
};

Shape described_shape(Description& input, std::size_t count, std::size_t components) {
    FuzzedDataProvider& fuzz = input.fuzz;
    Shape shape;
    shape.extents =
        components == 1 ? std::vector<hsize_t>{count} : std::vector<hsize_t>{count, components};
    switch (input.choose_damage(7)) {
    case 1:
        shape.extents = components == 1 ? std::vector<hsize_t>{count, 1}
                                        : std::vector<hsize_t>{components, count};
        break;
    case 2:
        shape.extents[0] = count + 1;
        break;
    case 3:
        shape.extents[0] = count > 0 ? count - 1 : 2;
        break;
    case 4:
        shape.extents.resize(static_cast<std::size_t>(input.choose(4)));
        for (hsize_t& extent : shape.extents)
            extent = fuzz.ConsumeIntegralInRange<hsize_t>(0, count + 2);
        break;
    case 5:
        shape.null = true;
        break;
    case 6:
        shape.extents[0] = hsize_t{1} << fuzz.ConsumeIntegralInRange(20, 40);
        shape.huge = true;
        break;
    default:
        break;
    }
    return shape;
}

DataspaceHandle dataspace(const Shape& shape, bool extendible) {
    if (shape.null) return DataspaceHandle(H5Screate(H5S_NULL));
    if (shape.extents.empty()) return DataspaceHandle(H5Screate(H5S_SCALAR));
    std::vector<hsize_t> maximum = shape.extents;
    if (extendible) maximum[0] = H5S_UNLIMITED;
    return DataspaceHandle(H5Screate_simple(static_cast<int>(shape.extents.size()),
                                            shape.extents.data(), maximum.data()));
}

// Contiguous, chunked (plain, compressed, or shuffled with checksums) or compact storage.
PropertyListHandle storage_layout(Description& input, const Shape& shape, bool& extendible) {
    FuzzedDataProvider& fuzz = input.fuzz;
    PropertyListHandle creation(H5Pcreate(H5P_DATASET_CREATE));
    const int layout = input.choose(5);
    extendible = false;
    if (layout == 4) H5Pset_layout(creation.get(), H5D_COMPACT);
    if (layout == 0 || layout == 4) return creation;
    std::vector<hsize_t> chunk(shape.extents.size());
    for (std::size_t axis = 0; axis < chunk.size(); ++axis)
        chunk[axis] = std::clamp<hsize_t>(shape.extents[axis], 1, 8);
    H5Pset_chunk(creation.get(), static_cast<int>(chunk.size()), chunk.data());
    extendible = fuzz.ConsumeBool();
    if (layout == 2) H5Pset_deflate(creation.get(), fuzz.ConsumeIntegralInRange(0u, 9u));
    if (layout == 3) {
        H5Pset_shuffle(creation.get());
        H5Pset_fletcher32(creation.get());
    }
    return creation;
}

// Attributes the reader does not read: whatever they hold, they damage nothing.
void write_attributes(Description& input, hid_t owner, double length) {
    const bool damaged = input.damaged;
    for (int attribute = input.choose(3); attribute > 0; --attribute) {
        const std::string name = input.fuzz.ConsumeRandomLengthString(12);
        const TypeHandle type = element_type(input, H5T_IEEE_F64LE);
        Shape shape;
        shape.extents.resize(static_cast<std::size_t>(input.choose(2)),
                             input.fuzz.ConsumeIntegralInRange<hsize_t>(1, 4));
        const DataspaceHandle space = dataspace(shape, false);
        const hdf5::AttributeHandle handle(
            H5Acreate2(owner, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
        if (handle.get() < 0) continue;
        const Values values =
            described_values(input, type.get(), element_count(shape.extents), length);
        H5Awrite(handle.get(), values.memory_type, values.data());
    }
    input.damaged = damaged;
}

// Written in full (the natural case), never written (HDF5 then reads the default fill value,
// zero), or never written with a fill value of the input's choosing.
void write_dataset(Description& input, hid_t group, const std::string& name, std::size_t count,
                   std::size_t components, hid_t natural_type, double length) {
    const TypeHandle type = element_type(input, natural_type);
    input.damaged |= !valid_type(type.get(), natural_type);
    const Shape shape = described_shape(input, count, components);
    bool extendible = false;
    const PropertyListHandle creation = storage_layout(input, shape, extendible);
    const int writing = shape.huge ? 1 : input.choose_damage(3);
    if (writing == 2) set_fill_value(input.fuzz, creation.get(), type.get(), length);
    const DataspaceHandle space = dataspace(shape, extendible);
    const DatasetHandle dataset(H5Dcreate2(group, name.c_str(), type.get(), space.get(),
                                           H5P_DEFAULT, creation.get(), H5P_DEFAULT));
    input.damaged |= dataset.get() < 0;
    if (dataset.get() < 0) return;
    write_attributes(input, dataset.get(), length);
    const std::size_t elements = shape.null ? 0 : element_count(shape.extents);
    if (writing != 0 || elements == 0) return;
    const Values values = described_values(input, type.get(), elements, length);
    input.damaged |= H5Dwrite(dataset.get(), values.memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                              values.data()) < 0;
}

// What stands under `name` in the particle group: a dataset, nothing (valid only for an
// optional dataset), a group, a soft link (to Coordinates, or dangling), or an external link
// (into this file, or to a missing one).
void write_object(Description& input, hid_t group, const std::string& name, std::size_t count,
                  std::size_t components, hid_t natural_type, bool optional, double length,
                  const fs::path& file) {
    FuzzedDataProvider& fuzz = input.fuzz;
    const int kind = input.choose(5);
    input.damaged |= kind > 1 || (kind == 1 && !optional);
    switch (kind) {
    case 0:
        write_dataset(input, group, name, count, components, natural_type, length);
        return;
    case 2:
        GroupHandle(H5Gcreate2(group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
        return;
    case 3:
        H5Lcreate_soft(fuzz.ConsumeBool() ? "/nowhere" : "Coordinates", group, name.c_str(),
                       H5P_DEFAULT, H5P_DEFAULT);
        return;
    case 4:
        H5Lcreate_external(fuzz.ConsumeBool() ? "missing.hdf5" : file.filename().c_str(),
                           "/PartType0/Masses", group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        return;
    default:
        return;
    }
}

// The natural name, or (rarely) one of the input's.
std::string object_name(Description& input, const char* natural) {
    const std::string name =
        input.choose(8) == 7 ? input.fuzz.ConsumeRandomLengthString(12) : std::string(natural);
    input.damaged |= name != natural;
    return name;
}

struct StandardDataset {
    const char* name;
    std::size_t components;
    bool ids;
    bool optional;
};

constexpr std::array<StandardDataset, 6> standard_datasets{{{"Coordinates", 3, false, false},
                                                            {"Velocities", 3, false, false},
                                                            {"Masses", 1, false, false},
                                                            {"InternalEnergy", 1, false, false},
                                                            {"ParticleIDs", 1, true, false},
                                                            {"SmoothingLength", 1, false, true}}};

// PartType0 as a group, as a soft link to the group "Gas", missing (the datasets go into
// PartType1), or a dataset in place of the group.
GroupHandle particle_group(Description& input, hid_t file) {
    const auto create = [file](const char* name) {
        return GroupHandle(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    };
    const int kind = input.choose(4);
    input.damaged |= kind > 1;
    switch (kind) {
    case 1: {
        GroupHandle gas = create("Gas");
        H5Lcreate_soft("/Gas", file, "PartType0", H5P_DEFAULT, H5P_DEFAULT);
        return gas;
    }
    case 2:
        return create("PartType1");
    case 3: {
        const DataspaceHandle scalar(H5Screate(H5S_SCALAR));
        DatasetHandle(H5Dcreate2(file, "PartType0", H5T_IEEE_F64LE, scalar.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT));
        return GroupHandle();
    }
    default:
        return create("PartType0");
    }
}

// No Units group (the file is in the solver's units), the code units as remora's snapshots
// write them, the same with one factor damaged and more attributes, or a dataset in its place.
void write_units(Description& input, hid_t file, double length) {
    const int kind = input.choose_damage(4);
    if (kind == 0) return;
    const DataspaceHandle scalar(H5Screate(H5S_SCALAR));
    if (kind == 3) {
        DatasetHandle(H5Dcreate2(file, "Units", H5T_IEEE_F64LE, scalar.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT));
        return;
    }
    const GroupHandle units(H5Gcreate2(file, "Units", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const std::array<const char*, 5> names = {"Unit length in cgs (U_L)", "Unit mass in cgs (U_M)",
                                              "Unit time in cgs (U_t)", "Unit current in cgs (U_I)",
                                              "Unit temperature in cgs (U_T)"};
    const std::size_t damaged =
        kind == 2 ? input.fuzz.ConsumeIntegralInRange<std::size_t>(0, names.size() - 1)
                  : names.size();
    for (std::size_t unit = 0; unit < names.size(); ++unit) {
        const double value = unit == damaged ? damaged_real(input.fuzz, length) : 1.0;
        const hdf5::AttributeHandle attribute(H5Acreate2(units.get(), names[unit], H5T_IEEE_F64LE,
                                                         scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
        H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value);
    }
    if (kind == 2) write_attributes(input, units.get(), length);
}

// The default file format, the latest one, or a 512-byte user block before the superblock.
FileHandle create_file(Description& input, const fs::path& file) {
    const PropertyListHandle creation(H5Pcreate(H5P_FILE_CREATE));
    const PropertyListHandle access(H5Pcreate(H5P_FILE_ACCESS));
    const int format = input.choose(3);
    if (format == 1) H5Pset_libver_bounds(access.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    if (format == 2) H5Pset_userblock(creation.get(), 512);
    return FileHandle(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, creation.get(), access.get()));
}

void write_hdf5(Description& input, const fs::path& file, double length) {
    const FileHandle handle = create_file(input, file);
    input.damaged |= handle.get() < 0;
    if (handle.get() < 0) return;
    // At most 63 particles; the empty input's 1.
    const std::size_t count = (input.fuzz.ConsumeIntegralInRange<std::size_t>(0, 63) + 1) % 64;
    input.damaged |= count == 0;
    const GroupHandle header(
        H5Gcreate2(handle.get(), "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    write_attributes(input, header.get(), length);
    const GroupHandle gas = particle_group(input, handle.get());
    input.damaged |= gas.get() < 0;
    if (gas.get() < 0) return;
    write_attributes(input, gas.get(), length);
    for (const StandardDataset& dataset : standard_datasets)
        write_object(input, gas.get(), object_name(input, dataset.name), count, dataset.components,
                     dataset.ids ? H5T_STD_U64LE : H5T_IEEE_F64LE, dataset.optional, length, file);
    // Under names of the input's: harmless unless they damage what they replace.
    for (int extra = input.choose(3); extra > 0; --extra)
        write_object(input, gas.get(), input.fuzz.ConsumeRandomLengthString(12), count, 1,
                     H5T_IEEE_F64LE, true, length, file);
    // Last, so that the inputs described before it was added mean what they meant.
    write_units(input, handle.get(), length);
}

// Periodic or open; each side 0.25 (the tiny test scene's), 1, 1e-3 or 1e5.
Box described_box(Description& input) {
    const std::array<double, 4> sides = {0.25, 1.0, 1e-3, 1e5};
    Box box;
    box.periodic = !input.fuzz.ConsumeBool();
    for (double& side : box.size)
        side = sides[static_cast<std::size_t>(input.choose(4))];
    return box;
}

} // namespace

DescribedFile write_described_file(FuzzedDataProvider& fuzz, const fs::path& file) {
    std::error_code ignored;
    fs::remove(file, ignored);
    Description input{fuzz};
    const Box box = described_box(input);
    switch (input.choose_damage(3)) {
    case 1: // no file at all
        return {box, false};
    case 2: // not HDF5: no signature at offset 0, and too short for the next one, at 512
        std::ofstream(file, std::ios::binary) << "x" << fuzz.ConsumeRandomLengthString(500);
        return {box, false};
    default:
        break;
    }
    write_hdf5(input, file, *std::min_element(box.size.begin(), box.size.end()));
    const std::uintmax_t size = fs::file_size(file, ignored);
    if (fuzz.ConsumeBool() && size > 0 && size != static_cast<std::uintmax_t>(-1)) {
        fs::resize_file(file, fuzz.ConsumeIntegralInRange<std::uintmax_t>(0, size - 1), ignored);
        input.damaged = true;
    }
    return {box, !input.damaged};
}

} // namespace remora::fuzz
