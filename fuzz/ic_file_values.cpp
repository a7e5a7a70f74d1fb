#include "ic_file_values.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

namespace remora::fuzz {
namespace {

using hdf5::TypeHandle;

TypeHandle copy_type(hid_t type) {
    return TypeHandle(H5Tcopy(type));
}

TypeHandle fixed_string(std::size_t size) {
    TypeHandle type = copy_type(H5T_C_S1);
    H5Tset_size(type.get(), size);
    return type;
}

TypeHandle compound_of_one_double() {
    TypeHandle type(H5Tcreate(H5T_COMPOUND, sizeof(double)));
    H5Tinsert(type.get(), "value", 0, H5T_NATIVE_DOUBLE);
    return type;
}

TypeHandle enumeration() {
    TypeHandle type(H5Tenum_create(H5T_NATIVE_INT));
    for (const int value : {0, 1})
        H5Tenum_insert(type.get(), value == 0 ? "gas" : "star", &value);
    return type;
}

// The largest value an integer type holds; a float type is treated as holding any.
std::uint64_t largest_integer(hid_t type) {
    if (H5Tget_class(type) != H5T_INTEGER) return std::numeric_limits<std::uint64_t>::max();
    const std::size_t bits = 8 * H5Tget_size(type) - (H5Tget_sign(type) == H5T_SGN_NONE ? 0 : 1);
    return bits >= 64 ? std::numeric_limits<std::uint64_t>::max() : (std::uint64_t{1} << bits) - 1;
}

// Bit patterns, read as int64 or uint64 to match the stored type's signedness.
std::uint64_t damaged_integer(FuzzedDataProvider& fuzz, const std::vector<std::uint64_t>& values) {
    switch (fuzz.ConsumeIntegralInRange(0, 6)) {
    case 0: // a duplicate id
        return values[fuzz.ConsumeIntegralInRange<std::size_t>(0, values.size() - 1)];
    case 1:
        return static_cast<std::uint64_t>(-1);
    case 2:
        return static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::min());
    case 3:
        return static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    case 4:
        return 0;
    case 5:
        return std::uint64_t{1} << 32;
    default:
        return fuzz.ConsumeIntegral<std::uint64_t>();
    }
}

template <class Number> void store_numbers(Values& values, const std::vector<Number>& numbers) {
    values.bytes.resize(numbers.size() * sizeof(Number));
    std::memcpy(values.bytes.data(), numbers.data(), values.bytes.size());
}

// Valid values, then a few damaged ones. The valid reals (k + 1/2) L / count lie inside the box
// and are positive, valid for every field; the valid integers count up from an offset, and are
// valid ids while the stored type can hold them.
Values numeric_values(Description& input, hid_t type, std::size_t count, double length) {
    FuzzedDataProvider& fuzz = input.fuzz;
    Values values;
    const int damages = count > 0 ? input.choose_damage(4) : 0;
    if (H5Tget_class(type) == H5T_FLOAT) {
        std::vector<double> reals(count);
        for (std::size_t k = 0; k < count; ++k)
            reals[k] = length * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
        for (int damage = 0; damage < damages; ++damage)
            reals[fuzz.ConsumeIntegralInRange<std::size_t>(0, count - 1)] =
                damaged_real(fuzz, length);
        values.memory_type = H5T_NATIVE_DOUBLE;
        store_numbers(values, reals);
        return values;
    }
    const std::array<std::uint64_t, 4> offsets = {0, 1000, std::uint64_t{1} << 40,
                                                  std::uint64_t{1} << 63};
    const std::uint64_t offset = offsets[static_cast<std::size_t>(input.choose(4))];
    input.damaged |= offset + count - 1 > largest_integer(type);
    std::vector<std::uint64_t> integers(count);
    for (std::size_t k = 0; k < count; ++k)
        integers[k] = offset + k;
    for (int damage = 0; damage < damages; ++damage)
        integers[fuzz.ConsumeIntegralInRange<std::size_t>(0, count - 1)] =
            damaged_integer(fuzz, integers);
    values.memory_type = H5Tget_sign(type) == H5T_SGN_NONE ? H5T_NATIVE_UINT64 : H5T_NATIVE_INT64;
    store_numbers(values, integers);
    return values;
}

} // namespace

TypeHandle element_type(Description& input, hid_t natural) {
    FuzzedDataProvider& fuzz = input.fuzz;
    const std::array<hid_t, 10> numeric = {
        H5T_IEEE_F32LE, H5T_IEEE_F64BE, H5T_NATIVE_LDOUBLE, H5T_STD_I8LE,  H5T_STD_U8LE,
        H5T_STD_I32BE,  H5T_STD_U32LE,  H5T_STD_I64LE,      H5T_STD_U64BE, H5T_NATIVE_B8};
    const std::size_t pick = static_cast<std::size_t>(input.choose(17));
    if (pick == 0) return copy_type(natural);
    if (pick <= numeric.size()) return copy_type(numeric[pick - 1]);
    const hsize_t three = 3;
    switch (pick - numeric.size()) {
    case 1:
        return fixed_string(fuzz.ConsumeIntegralInRange<std::size_t>(1, 16));
    case 2:
        return fixed_string(H5T_VARIABLE);
    case 3:
        return compound_of_one_double();
    case 4:
        return TypeHandle(H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &three));
    case 5:
        return enumeration();
    default:
        return TypeHandle(H5Tcreate(H5T_OPAQUE, 4));
    }
}

bool valid_type(hid_t type, hid_t natural) {
    return H5Tget_class(type) == H5Tget_class(natural);
}

double damaged_real(FuzzedDataProvider& fuzz, double length) {
    switch (fuzz.ConsumeIntegralInRange(0, 9)) {
    case 0:
        return std::numeric_limits<double>::quiet_NaN();
    case 1:
        return std::numeric_limits<double>::infinity();
    case 2:
        return -std::numeric_limits<double>::infinity();
    case 3:
        return -0.5 * length;
    case 4:
        return 0.0;
    case 5:
        return -0.0;
    case 6:
        return std::numeric_limits<double>::max();
    case 7:
        return length; // the periodic box's upper edge, just outside it
    case 8:
        return std::numeric_limits<double>::denorm_min();
    default:
        return fuzz.ConsumeFloatingPoint<double>();
    }
}

Values described_values(Description& input, hid_t type, std::size_t count, double length) {
    FuzzedDataProvider& fuzz = input.fuzz;
    const H5T_class_t type_class = H5Tget_class(type);
    if (type_class == H5T_FLOAT || type_class == H5T_INTEGER)
        return numeric_values(input, type, count, length);
    Values values;
    values.memory_type = type;
    if (H5Tis_variable_str(type) > 0) {
        for (std::size_t k = 0; k < count; ++k)
            values.strings.push_back(fuzz.ConsumeRandomLengthString(8));
        for (const std::string& text : values.strings)
            values.pointers.push_back(text.c_str());
        return values;
    }
    const std::size_t size = count * H5Tget_size(type);
    values.bytes = fuzz.ConsumeBytes<unsigned char>(size);
    values.bytes.resize(size);
    return values;
}

void set_fill_value(FuzzedDataProvider& fuzz, hid_t creation, hid_t type, double length) {
    if (H5Tget_class(type) == H5T_FLOAT) {
        const double fill = damaged_real(fuzz, length);
        H5Pset_fill_value(creation, H5T_NATIVE_DOUBLE, &fill);
    } else if (H5Tget_class(type) == H5T_INTEGER) {
        const std::int64_t fill = -1;
        H5Pset_fill_value(creation, H5T_NATIVE_INT64, &fill);
    }
}

} // namespace remora::fuzz
