#include "remora/io/hdf5_file.hpp"

#include <algorithm>

namespace remora::hdf5 {
namespace {

// Attribute names may contain spaces ("Unit length in cgs (U_L)"), so quote them.
Location attribute_location(const Location& owner, const std::string& name) {
    return Location(owner.file(), owner.object() + " attribute '" + name + "'");
}

AttributeHandle open_attribute(const Location& where, hid_t owner, const std::string& name) {
    if (where.check(H5Aexists(owner, name.c_str()), "cannot look up the attribute") == 0)
        where.fail("attribute is missing");
    return AttributeHandle(
        where.check(H5Aopen(owner, name.c_str(), H5P_DEFAULT), "cannot open the attribute"));
}

std::size_t attribute_element_count(const Location& where, hid_t attribute) {
    const DataspaceHandle space(where.check(H5Aget_space(attribute), "cannot read the shape"));
    return element_count(dataspace_shape(where, space.get()));
}

template <class Value>
std::vector<Value> read_attribute_values(const Location& owner, hid_t owner_id,
                                         const std::string& name, hid_t memory_type) {
    const Location where = attribute_location(owner, name);
    const AttributeHandle attribute = open_attribute(where, owner_id, name);
    std::vector<Value> values(attribute_element_count(where, attribute.get()));
    where.check(H5Aread(attribute.get(), memory_type, values.data()), "cannot read the attribute");
    return values;
}

std::string read_variable_length_string(const Location& where, hid_t attribute, hid_t type) {
    char* text = nullptr;
    where.check(H5Aread(attribute, type, &text), "cannot read the attribute");
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
}

std::string read_fixed_length_string(const Location& where, hid_t attribute, hid_t type) {
    std::string value(H5Tget_size(type), '\0');
    where.check(H5Aread(attribute, type, value.data()), "cannot read the attribute");
    value.resize(std::min(value.size(), value.find('\0')));
    return value;
}

} // namespace

bool Group::contains(const std::string& name) const {
    return location_.check(H5Lexists(id(), name.c_str(), H5P_DEFAULT),
                           "cannot look up '" + name + "'") > 0;
}

Dataset Group::open_dataset(const std::string& name) const {
    const Location where = location_.child(name);
    if (!contains(name)) where.fail("dataset is missing");
    const hid_t dataset = H5Dopen2(id(), name.c_str(), H5P_DEFAULT);
    return Dataset(where, DatasetHandle(where.check(dataset, "cannot open as a dataset")));
}

void Group::write_doubles(const std::string& name, std::span<const double> values) {
    create_dataset(name, H5T_IEEE_F64LE, {values.size()}).write_doubles(values);
}

void Group::write_vectors(const std::string& name, std::span<const double> x,
                          std::span<const double> y, std::span<const double> z) {
    if (y.size() != x.size() || z.size() != x.size())
        location_.child(name).fail("vector components differ in length");
    std::vector<double> interleaved(3 * x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        interleaved[3 * i] = x[i];
        interleaved[3 * i + 1] = y[i];
        interleaved[3 * i + 2] = z[i];
    }
    create_dataset(name, H5T_IEEE_F64LE, {x.size(), 3}).write_doubles(interleaved);
}

void Group::write_uint64(const std::string& name, std::span<const std::uint64_t> values) {
    create_dataset(name, H5T_STD_U64LE, {values.size()}).write_uint64(values);
}

void Group::write_int32(const std::string& name, std::span<const std::int32_t> values) {
    create_dataset(name, H5T_STD_I32LE, {values.size()}).write_int32(values);
}

void Group::write_attribute(const std::string& name, double value) {
    write_attribute_data(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}

void Group::write_attribute(const std::string& name, int value) {
    write_attribute_data(name, H5T_STD_I32LE, H5T_NATIVE_INT, {}, &value);
}

void Group::write_attribute(const std::string& name, std::span<const double> values) {
    write_attribute_data(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()}, values.data());
}

void Group::write_attribute(const std::string& name, std::span<const std::uint32_t> values) {
    write_attribute_data(name, H5T_STD_U32LE, H5T_NATIVE_UINT32, {values.size()}, values.data());
}

// Fixed-length, as GADGET and SWIFT write their strings, so that existing readers decode it.
void Group::write_attribute(const std::string& name, const std::string& value) {
    const Location where = attribute_location(location_, name);
    const TypeHandle type(where.check(H5Tcopy(H5T_C_S1), "cannot create a string type"));
    where.check(H5Tset_size(type.get(), std::max<std::size_t>(value.size(), 1)),
                "cannot size the string type");
    where.check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "cannot set string padding");
    where.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set the character set");
    write_attribute_data(name, type.get(), type.get(), {}, value.c_str());
}

std::vector<double> Group::read_double_attribute(const std::string& name) const {
    return read_attribute_values<double>(location_, id(), name, H5T_NATIVE_DOUBLE);
}

std::vector<std::uint32_t> Group::read_uint32_attribute(const std::string& name) const {
    return read_attribute_values<std::uint32_t>(location_, id(), name, H5T_NATIVE_UINT32);
}

int Group::read_int_attribute(const std::string& name) const {
    const std::vector<int> values =
        read_attribute_values<int>(location_, id(), name, H5T_NATIVE_INT);
    if (values.size() != 1)
        attribute_location(location_, name)
            .fail("expected one value, found " + std::to_string(values.size()));
    return values[0];
}

std::string Group::read_string_attribute(const std::string& name) const {
    const Location where = attribute_location(location_, name);
    const AttributeHandle attribute = open_attribute(where, id(), name);
    if (attribute_element_count(where, attribute.get()) != 1) where.fail("expected one string");
    const TypeHandle type(where.check(H5Aget_type(attribute.get()), "cannot read the type"));
    if (H5Tget_class(type.get()) != H5T_STRING)
        where.fail("expected a string, found " + type_class_name(H5Tget_class(type.get())));
    if (where.check(H5Tis_variable_str(type.get()), "cannot read the string type") > 0)
        return read_variable_length_string(where, attribute.get(), type.get());
    return read_fixed_length_string(where, attribute.get(), type.get());
}

Dataset Group::create_dataset(const std::string& name, hid_t file_type,
                              const std::vector<hsize_t>& shape) {
    const Location where = location_.child(name);
    const DataspaceHandle space = make_dataspace(where, shape);
    const hid_t dataset = H5Dcreate2(id(), name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
    return Dataset(where, DatasetHandle(where.check(dataset, "cannot create the dataset")));
}

void Group::write_attribute_data(const std::string& name, hid_t file_type, hid_t memory_type,
                                 const std::vector<hsize_t>& shape, const void* data) {
    const Location where = attribute_location(location_, name);
    const DataspaceHandle space = make_dataspace(where, shape);
    const hid_t attribute =
        H5Acreate2(id(), name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT);
    const AttributeHandle handle(where.check(attribute, "cannot create the attribute"));
    where.check(H5Awrite(handle.get(), memory_type, data), "cannot write the attribute");
}

} // namespace remora::hdf5
