#include "remora/files/output_directory.hpp"

#include "remora/files/sha256.hpp"
#include "remora/spec/schema.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace remora {

namespace fs = std::filesystem;

namespace {
fs::path absolute_target(fs::path target) {
    if (target.empty()) throw SpecError("--out: the output directory path is empty");
    return fs::absolute(std::move(target));
}

// The last file written: everything it lists is complete by now.
void write_manifest(const fs::path& directory) {
    const fs::path file = directory / manifest_file_name;
    std::ofstream stream(file, std::ios::binary);
    stream << directory_manifest(directory);
    stream.close();
    if (!stream) throw std::runtime_error("cannot write " + file.string());
}

} // namespace

OutputDirectory::OutputDirectory(fs::path target, bool overwrite)
    : target_(absolute_target(std::move(target)).lexically_normal()), overwrite_(overwrite) {
    if (target_.filename().empty()) target_ = target_.parent_path();
    if (fs::exists(target_) && !overwrite_)
        throw SpecError(target_.string() + ": output directory already exists (use --overwrite)");
    // Refused before the run rather than at the final rename: --overwrite replaces an output
    // directory, never a file, and never the directory the command runs in or one above it.
    if (fs::exists(target_) && !fs::is_directory(target_))
        throw SpecError(target_.string() +
                        ": is a file, not an output directory (--overwrite replaces directories)");
    const fs::path here = fs::current_path().lexically_normal();
    const auto [ends, _] = std::mismatch(target_.begin(), target_.end(), here.begin(), here.end());
    if (ends == target_.end())
        throw SpecError(target_.string() +
                        ": is the working directory or holds it; write the run elsewhere");
    const fs::path parent = target_.parent_path();
    if (!fs::is_directory(parent))
        throw SpecError(target_.string() + ": parent directory " + parent.string() +
                        " does not exist");
    std::string pattern =
        (parent / ("." + target_.filename().string() + ".partial-XXXXXX")).string();
    if (!mkdtemp(pattern.data()))
        throw SpecError(target_.string() + ": cannot write into " + parent.string());
    staging_ = pattern;
}

OutputDirectory::~OutputDirectory() {
    if (committed_) return;
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
}

std::string directory_manifest(const fs::path& directory) {
    std::vector<std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(directory))
        if (entry.is_regular_file() && entry.path() != directory / manifest_file_name)
            files.push_back(entry.path().lexically_relative(directory).generic_string());
    std::sort(files.begin(), files.end());
    std::string manifest;
    for (const std::string& file : files)
        manifest += sha256_file_hex(directory / file) + "  " + file + "\n";
    return manifest;
}

void OutputDirectory::commit() {
    write_manifest(staging_);
    // With --overwrite, the old directory is moved aside first and removed only once the new
    // one is in place, so a failure never leaves neither.
    fs::path displaced;
    if (overwrite_ && fs::exists(target_)) {
        displaced = staging_.string() + ".old";
        fs::rename(target_, displaced);
    }
    fs::rename(staging_, target_);
    committed_ = true;
    if (!displaced.empty()) fs::remove_all(displaced);
}

} // namespace remora
