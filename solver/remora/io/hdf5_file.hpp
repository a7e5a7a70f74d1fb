#pragma once
// A thin RAII layer over the HDF5 C API. HDF5's own error stack is silenced and every failure
// becomes a std::runtime_error naming the file and the object, because the library's raw
// stack trace tells a user nothing about which input is wrong.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace remora::hdf5 {

// Owns one HDF5 identifier and releases it with Close; move-only.
template <herr_t (*Close)(hid_t)> class Handle {
public:
    Handle() = default;
    explicit Handle(hid_t id) : id_(id) {}
    Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            close();
            id_ = std::exchange(other.id_, H5I_INVALID_HID);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { close(); }

    hid_t get() const { return id_; }

    // Releases the identifier now; returns HDF5's status so that callers can check the final
    // close of a file being written, which is when buffered data reaches the disk.
    herr_t close() {
        const herr_t status = id_ >= 0 ? Close(id_) : 0;
        id_ = H5I_INVALID_HID;
        return status;
    }

private:
    hid_t id_ = H5I_INVALID_HID;
};

using FileHandle = Handle<H5Fclose>;
using GroupHandle = Handle<H5Gclose>;
using DatasetHandle = Handle<H5Dclose>;
using DataspaceHandle = Handle<H5Sclose>;
using AttributeHandle = Handle<H5Aclose>;
using TypeHandle = Handle<H5Tclose>;
using PropertyListHandle = Handle<H5Pclose>;

// Names an object for error messages: "ic.hdf5: /PartType0/Masses".
class Location {
public:
    Location(std::string file, std::string object)
        : file_(std::move(file)), object_(std::move(object)) {}

    const std::string& file() const { return file_; }
    const std::string& object() const { return object_; }
    Location child(const std::string& name) const;
    std::string describe() const;

    [[noreturn]] void fail(const std::string& problem) const;
    // Returns status unchanged; if it is negative, fails with the problem and HDF5's innermost
    // error description.
    std::int64_t check(std::int64_t status, const std::string& problem) const;

private:
    std::string file_;
    std::string object_;
};

// "100x3", or "scalar" for rank 0.
std::string describe_shape(const std::vector<hsize_t>& shape);
std::size_t element_count(const std::vector<hsize_t>& shape);
// An empty shape makes a scalar dataspace.
DataspaceHandle make_dataspace(const Location& where, const std::vector<hsize_t>& shape);
std::vector<hsize_t> dataspace_shape(const Location& where, hid_t space);
std::string type_class_name(H5T_class_t type_class);

class Dataset {
public:
    Dataset(Location location, DatasetHandle handle)
        : location_(std::move(location)), handle_(std::move(handle)) {}

    const Location& location() const { return location_; }
    std::vector<hsize_t> shape() const;
    // Fails with "expected 1-D dataset of N values, found shape ..." or the N-D equivalent.
    void require_shape(const std::vector<hsize_t>& expected) const;
    // Fails unless the file stores every element (every chunk, for chunked storage). The shape
    // alone is only a claim: a dataset created and never (or only partly) written costs a few
    // bytes of file whatever its shape, so a reader must check this before it allocates memory
    // for that shape.
    void require_stored() const;

    // Floating-point data of any precision, converted by HDF5 to double.
    std::vector<double> read_doubles() const;
    // Floating-point or integer data, converted by HDF5 to double (integers beyond 2^53 round).
    std::vector<double> read_numbers() const;
    // Integer data of any width and signedness; negative values are rejected rather than
    // letting HDF5 clamp them to zero.
    std::vector<std::uint64_t> read_uint64() const;

    void write_doubles(std::span<const double> values);
    void write_uint64(std::span<const std::uint64_t> values);
    void write_int32(std::span<const std::int32_t> values);

private:
    TypeHandle stored_type() const;
    std::size_t element_count() const;
    void read(hid_t memory_type, void* buffer) const;
    void write(hid_t memory_type, std::size_t count, const void* buffer);

    Location location_;
    DatasetHandle handle_;
};

class Group {
public:
    Group(Location location, GroupHandle handle)
        : location_(std::move(location)), handle_(std::move(handle)) {}

    const Location& location() const { return location_; }
    hid_t id() const { return handle_.get(); }
    bool contains(const std::string& name) const;

    Dataset open_dataset(const std::string& name) const;
    void write_doubles(const std::string& name, std::span<const double> values);
    // Interleaves three equal-length component arrays into an N x 3 dataset.
    void write_vectors(const std::string& name, std::span<const double> x,
                       std::span<const double> y, std::span<const double> z);
    void write_uint64(const std::string& name, std::span<const std::uint64_t> values);
    void write_int32(const std::string& name, std::span<const std::int32_t> values);

    void write_attribute(const std::string& name, double value);
    void write_attribute(const std::string& name, int value);
    void write_attribute(const std::string& name, std::span<const double> values);
    void write_attribute(const std::string& name, std::span<const std::uint32_t> values);
    void write_attribute(const std::string& name, const std::string& value);

    std::vector<double> read_double_attribute(const std::string& name) const;
    std::vector<std::uint32_t> read_uint32_attribute(const std::string& name) const;
    int read_int_attribute(const std::string& name) const;
    std::string read_string_attribute(const std::string& name) const;

private:
    Dataset create_dataset(const std::string& name, hid_t file_type,
                           const std::vector<hsize_t>& shape);
    void write_attribute_data(const std::string& name, hid_t file_type, hid_t memory_type,
                              const std::vector<hsize_t>& shape, const void* data);

    Location location_;
    GroupHandle handle_;
};

class File {
public:
    // Creates (or truncates) a file for writing.
    static File create(const std::filesystem::path& path);
    // Opens read-only; fails clearly on a missing, non-HDF5 or truncated file.
    static File open(const std::filesystem::path& path);

    const Location& location() const { return location_; }
    hid_t id() const { return handle_.get(); }

    Group create_group(const std::string& name);
    Group open_group(const std::string& name) const;
    // Flushes and closes, failing if the data did not reach the disk: a writer must know this
    // before it renames a temporary file into place.
    void close();

private:
    File(Location location, FileHandle handle)
        : location_(std::move(location)), handle_(std::move(handle)) {}

    Location location_;
    FileHandle handle_;
};

} // namespace remora::hdf5
