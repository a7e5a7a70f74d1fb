#include "remora/io/hdf5_file.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace remora::hdf5 {
namespace {

// Users should see our messages only; by default HDF5 prints its whole stack to stderr.
void silence_library_errors() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

herr_t keep_innermost(unsigned depth, const H5E_error2_t* error, void* innermost) {
    if (depth == 0 && error->desc != nullptr) *static_cast<std::string*>(innermost) = error->desc;
    return 0;
}

// The innermost entry is the specific cause ("truncated file: eof = ..."); outer entries
// only repeat which API call failed.
std::string innermost_library_error() {
    std::string innermost;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &innermost);
    return innermost;
}

} // namespace

Location Location::child(const std::string& name) const {
    return Location(file_, object_ + "/" + name);
}

std::string Location::describe() const {
    return object_.empty() ? file_ : file_ + ": " + object_;
}

void Location::fail(const std::string& problem) const {
    throw std::runtime_error(describe() + ": " + problem);
}

std::int64_t Location::check(std::int64_t status, const std::string& problem) const {
    if (status >= 0) return status;
    const std::string cause = innermost_library_error();
    fail(cause.empty() ? problem : problem + " (HDF5: " + cause + ")");
}

std::string describe_shape(const std::vector<hsize_t>& shape) {
    if (shape.empty()) return "scalar";
    std::string text = std::to_string(shape[0]);
    for (std::size_t axis = 1; axis < shape.size(); ++axis)
        text += "x" + std::to_string(shape[axis]);
    return text;
}

std::size_t element_count(const std::vector<hsize_t>& shape) {
    return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

DataspaceHandle make_dataspace(const Location& where, const std::vector<hsize_t>& shape) {
    const hid_t space =
        shape.empty() ? H5Screate(H5S_SCALAR)
                      : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
    return DataspaceHandle(where.check(space, "cannot create a dataspace"));
}

std::vector<hsize_t> dataspace_shape(const Location& where, hid_t space) {
    const auto rank = where.check(H5Sget_simple_extent_ndims(space), "cannot read the shape");
    std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
    where.check(H5Sget_simple_extent_dims(space, shape.data(), nullptr), "cannot read the shape");
    return shape;
}

std::string type_class_name(H5T_class_t type_class) {
    switch (type_class) {
    case H5T_INTEGER:
        return "integer";
    case H5T_FLOAT:
        return "floating-point";
    case H5T_STRING:
        return "string";
    default:
        return "non-numeric";
    }
}

std::vector<hsize_t> Dataset::shape() const {
    const DataspaceHandle space(
        location_.check(H5Dget_space(handle_.get()), "cannot read the dataspace"));
    return dataspace_shape(location_, space.get());
}

void Dataset::require_shape(const std::vector<hsize_t>& expected) const {
    const std::vector<hsize_t> actual = shape();
    if (actual == expected) return;
    const std::string wanted = expected.size() == 1
                                   ? "1-D dataset of " + std::to_string(expected[0]) + " values"
                                   : "dataset of shape " + describe_shape(expected);
    location_.fail("expected " + wanted + ", found shape " + describe_shape(actual));
}

// Chunked storage is counted in chunks: HDF5's space status compares stored bytes with the
// extent's, so it calls a fully written compressed dataset "partly allocated". A virtual
// dataset stores nothing of its own (its data lies in source datasets) and is not checked.
void Dataset::require_stored() const {
    const std::vector<hsize_t> extents = shape();
    if (hdf5::element_count(extents) == 0) return;
    const PropertyListHandle creation(
        location_.check(H5Dget_create_plist(handle_.get()), "cannot read the storage layout"));
    const H5D_layout_t layout = H5Pget_layout(creation.get());
    if (layout == H5D_VIRTUAL) return;
    hsize_t needed = 1, stored = 0;
    if (layout == H5D_CHUNKED) {
        std::vector<hsize_t> chunk(extents.size());
        location_.check(H5Pget_chunk(creation.get(), static_cast<int>(chunk.size()), chunk.data()),
                        "cannot read the chunk shape");
        for (std::size_t axis = 0; axis < extents.size(); ++axis)
            if (__builtin_mul_overflow(needed, (extents[axis] + chunk[axis] - 1) / chunk[axis],
                                       &needed))
                needed = std::numeric_limits<hsize_t>::max();
        const DataspaceHandle space(
            location_.check(H5Dget_space(handle_.get()), "cannot read the dataspace"));
        location_.check(H5Dget_num_chunks(handle_.get(), space.get(), &stored),
                        "cannot count the stored chunks");
    } else {
        H5D_space_status_t status = H5D_SPACE_STATUS_ERROR;
        location_.check(H5Dget_space_status(handle_.get(), &status),
                        "cannot read the storage status");
        stored = status == H5D_SPACE_STATUS_ALLOCATED ? 1 : 0;
    }
    if (stored >= needed) return;
    const std::string what = stored == 0 ? "none of the data"
                                         : "only " + std::to_string(stored) + " of the " +
                                               std::to_string(needed) + " chunks of data";
    location_.fail("holds " + what + " its shape " + describe_shape(extents) +
                   " declares: the dataset was not fully written");
}

std::vector<double> Dataset::read_doubles() const {
    const H5T_class_t type_class = H5Tget_class(stored_type().get());
    if (type_class != H5T_FLOAT)
        location_.fail("expected floating-point values, found " + type_class_name(type_class) +
                       " data");
    std::vector<double> values(element_count());
    read(H5T_NATIVE_DOUBLE, values.data());
    return values;
}

std::vector<double> Dataset::read_numbers() const {
    const H5T_class_t type_class = H5Tget_class(stored_type().get());
    if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
        location_.fail("expected numbers, found " + type_class_name(type_class) + " data");
    std::vector<double> values(element_count());
    read(H5T_NATIVE_DOUBLE, values.data());
    return values;
}

std::vector<std::uint64_t> Dataset::read_uint64() const {
    const TypeHandle type = stored_type();
    const H5T_class_t type_class = H5Tget_class(type.get());
    if (type_class != H5T_INTEGER)
        location_.fail("expected integer values, found " + type_class_name(type_class) + " data");
    if (H5Tget_sign(type.get()) == H5T_SGN_NONE) {
        std::vector<std::uint64_t> values(element_count());
        read(H5T_NATIVE_UINT64, values.data());
        return values;
    }
    std::vector<std::int64_t> signed_values(element_count());
    read(H5T_NATIVE_INT64, signed_values.data());
    const auto negative = std::find_if(signed_values.begin(), signed_values.end(),
                                       [](std::int64_t value) { return value < 0; });
    if (negative != signed_values.end())
        location_.fail("element " + std::to_string(negative - signed_values.begin()) + " is " +
                       std::to_string(*negative) + "; expected non-negative integers");
    return {signed_values.begin(), signed_values.end()};
}

void Dataset::write_doubles(std::span<const double> values) {
    write(H5T_NATIVE_DOUBLE, values.size(), values.data());
}

void Dataset::write_uint64(std::span<const std::uint64_t> values) {
    write(H5T_NATIVE_UINT64, values.size(), values.data());
}

void Dataset::write_int32(std::span<const std::int32_t> values) {
    write(H5T_NATIVE_INT32, values.size(), values.data());
}

TypeHandle Dataset::stored_type() const {
    return TypeHandle(location_.check(H5Dget_type(handle_.get()), "cannot read the data type"));
}

std::size_t Dataset::element_count() const {
    return hdf5::element_count(shape());
}

void Dataset::read(hid_t memory_type, void* buffer) const {
    // HDF5 rejects a null buffer even when there is nothing to transfer.
    if (element_count() == 0) return;
    location_.check(H5Dread(handle_.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer),
                    "cannot read the data");
}

void Dataset::write(hid_t memory_type, std::size_t count, const void* buffer) {
    if (count != element_count())
        location_.fail("writing " + std::to_string(count) + " values into shape " +
                       describe_shape(shape()));
    if (count == 0) return;
    location_.check(H5Dwrite(handle_.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer),
                    "cannot write the data");
}

File File::create(const std::filesystem::path& path) {
    silence_library_errors();
    const Location where(path.string(), "");
    const PropertyListHandle access(
        where.check(H5Pcreate(H5P_FILE_ACCESS), "cannot create file access properties"));
    // The original object-header format caps an attribute at 64 KiB, too small for a long scene
    // description; the 1.8 format stores large attributes densely.
    where.check(H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
                "cannot select the file format");
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
    return File(where, FileHandle(where.check(file, "cannot create the file")));
}

File File::open(const std::filesystem::path& path) {
    silence_library_errors();
    const Location where(path.string(), "");
    std::error_code ignored;
    if (!std::filesystem::is_regular_file(path, ignored)) where.fail("no such file");
    if (where.check(H5Fis_hdf5(path.c_str()), "cannot read the file") == 0)
        where.fail("not an HDF5 file");
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    return File(where, FileHandle(where.check(file, "cannot open the file (truncated?)")));
}

Group File::create_group(const std::string& name) {
    const Location where = location_.child(name);
    const hid_t group = H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    return Group(where, GroupHandle(where.check(group, "cannot create the group")));
}

Group File::open_group(const std::string& name) const {
    const Location where = location_.child(name);
    if (where.check(H5Lexists(id(), name.c_str(), H5P_DEFAULT), "cannot look up the group") == 0)
        where.fail("group is missing");
    const hid_t group = H5Gopen2(id(), name.c_str(), H5P_DEFAULT);
    return Group(where, GroupHandle(where.check(group, "cannot open as a group")));
}

void File::close() {
    location_.check(H5Fflush(id(), H5F_SCOPE_LOCAL), "cannot flush the file");
    location_.check(handle_.close(), "cannot close the file");
}

} // namespace remora::hdf5
