#pragma once
// A run's output directory appears whole or not at all: everything is written into a
// temporary sibling, renamed into place by commit(). Destroyed uncommitted, it removes the
// temporary. commit() first writes the manifest, so that whoever reads the directory later (the
// campaign manager at ingest, `campaign verify`) can tell whether its files are still the ones
// the solver wrote.
#include <filesystem>
#include <string>

namespace remora {

class OutputDirectory {
public:
    // Throws SpecError when target exists (unless overwrite) or its parent is not writable.
    OutputDirectory(std::filesystem::path target, bool overwrite);
    ~OutputDirectory();
    OutputDirectory(const OutputDirectory&) = delete;
    OutputDirectory& operator=(const OutputDirectory&) = delete;

    // Where to write now.
    const std::filesystem::path& path() const { return staging_; }
    const std::filesystem::path& target() const { return target_; }

    // Writes the manifest, then renames the directory into place.
    void commit();

private:
    std::filesystem::path target_;
    std::filesystem::path staging_;
    bool overwrite_;
    bool committed_ = false;
};

// The manifest's file name in a run directory.
inline constexpr const char* manifest_file_name = "manifest.sha256";

// The manifest of a directory's files: a line "DIGEST  PATH" per regular file but the manifest
// itself, as sha256sum writes them (`sha256sum -c manifest.sha256` checks it by hand), paths
// relative to the directory, '/'-separated and sorted. Throws std::runtime_error naming a file
// that cannot be read.
std::string directory_manifest(const std::filesystem::path& directory);

} // namespace remora
