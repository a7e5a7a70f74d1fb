#pragma once
// What ic_file_fuzzer's description says about data: the input being read, element types, and
// the values written (valid ones, then NaN, infinities, negatives, huge values, duplicate or
// negative ids), for datasets and attributes alike.
#include "remora/io/hdf5_file.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <string>
#include <vector>

namespace remora::fuzz {

// The input being read, and whether anything it asked for so far makes the file invalid.
struct Description {
    FuzzedDataProvider& fuzz;
    bool damaged = false;

    // One of `options` choices; 0 once the input is used up.
    int choose(int options) { return fuzz.ConsumeIntegralInRange(0, options - 1); }
    // A choice whose every option but the first damages the file.
    int choose_damage(int options) {
        const int pick = choose(options);
        damaged |= pick != 0;
        return pick;
    }
};

// The natural type (index 0), then the types IC writers use, then those the reader must refuse.
hdf5::TypeHandle element_type(Description& input, hid_t natural);

// A type the reader must accept for data of this natural type: a float type for reals, an
// integer type for ids (whose values described_values then checks against its range).
bool valid_type(hid_t type, hid_t natural);

// Data in memory, ready for H5Dwrite or H5Awrite: numbers as doubles or 64-bit integers that
// HDF5 converts to the stored type, anything else as the stored type's own bytes.
struct Values {
    hid_t memory_type = H5I_INVALID_HID; // predefined, or the stored type itself
    std::vector<unsigned char> bytes;
    std::vector<std::string> strings;
    std::vector<const char*> pointers; // variable-length strings

    const void* data() const {
        return pointers.empty() ? static_cast<const void*>(bytes.data()) : pointers.data();
    }
};

// `count` values for the type; `length` is the smallest side of the box.
Values described_values(Description& input, hid_t type, std::size_t count, double length);

// NaN, an infinity, a negative, zero, -0, the largest double, the box's edge, the smallest
// denormal, or a double of the input's.
double damaged_real(FuzzedDataProvider& fuzz, double length);

// A value written where no data is: the fill value of a dataset that is never written.
void set_fill_value(FuzzedDataProvider& fuzz, hid_t creation, hid_t type, double length);

} // namespace remora::fuzz
