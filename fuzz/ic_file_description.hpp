#pragma once
// The HDF5 file an ic_file_fuzzer input describes, written with the HDF5 C API: which objects
// PartType0 holds (datasets, groups, soft and external links) under which names, their shapes,
// element types, storage layouts and values (NaN, infinities, negatives, huge values, duplicate
// ids, data never written), attributes, and a Units group. The first option of every choice is the
// valid one, and FuzzedDataProvider answers 0 once the input is used up, so the empty input
// describes a valid one-particle file and a short input damages one thing in an otherwise valid
// file.
#include "remora/core/box.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <filesystem>

namespace remora::fuzz {

struct DescribedFile {
    Box box;    // of the scene that reads the file
    bool valid; // every choice was a valid one: the reader must accept the file
};

// Writes what the input describes at `file`: an HDF5 file (possibly cut short afterwards),
// nothing, or a file that is not HDF5. A described object that HDF5 refuses to create is left
// out (and the file counts as damaged): the writer never fails.
DescribedFile write_described_file(FuzzedDataProvider& fuzz, const std::filesystem::path& file);

} // namespace remora::fuzz
