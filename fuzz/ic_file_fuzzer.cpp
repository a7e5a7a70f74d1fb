// libFuzzer target: the HDF5 initial-conditions reader as a scene with "type": "file" calls it
// (assemble_initial_conditions). Structure-aware: the input is a description of a file
// (ic_file_description.hpp) that is written with the HDF5 C API and then read, because libhdf5
// is not instrumented and crashes on arbitrary corrupted bytes, which this project cannot fix;
// the reader's part is to refuse files that HDF5 reads without complaint but the solver could
// not run on. A description may also cut the written file short, which HDF5's open refuses.
// Allowed outcomes: particles that keep the reader's contract (initial_conditions_file.hpp), or
// a SpecError naming the scene and the file. Anything else is a finding: another exception, a
// crash, a sanitizer report, accepted particles that break the contract, a file described with
// only valid choices refused, or HDF5 objects left open by the reader.
#include "fuzz_scratch.hpp"
#include "ic_file_description.hpp"

#include "remora/ic/initial_conditions.hpp"
#include "remora/spec/schema.hpp"

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <unordered_set>

namespace {

namespace fs = std::filesystem;
using remora::Field;

[[noreturn]] void finding(const std::string& what) {
    remora::fuzz::finding("ic_file_fuzzer", what);
}

void require_all(const remora::Particles& particles, Field field, bool (*accept)(double),
                 const char* expected) {
    for (const double value : particles[field])
        if (!accept(value))
            finding("accepted a " + std::string(remora::field_name(field)) + " of " +
                    std::to_string(value) + ", expected " + expected);
}

void require_contract(const remora::Particles& particles, const remora::Box& box) {
    if (particles.size() == 0) finding("accepted a file without particles");
    const auto finite = [](double value) { return std::isfinite(value); };
    for (const Field field : {Field::position_x, Field::position_y, Field::position_z,
                              Field::velocity_x, Field::velocity_y, Field::velocity_z})
        require_all(particles, field, finite, "a finite value");
    require_all(
        particles, Field::mass, [](double m) { return std::isfinite(m) && m > 0; }, "> 0");
    require_all(
        particles, Field::internal_energy, [](double u) { return std::isfinite(u) && u >= 0; },
        ">= 0");
    if (particles.has(Field::smoothing_length))
        require_all(
            particles, Field::smoothing_length, [](double h) { return std::isfinite(h) && h >= 0; },
            ">= 0");
    const std::unordered_set<std::uint64_t> ids(particles.ids().begin(), particles.ids().end());
    if (ids.size() != particles.size()) finding("accepted duplicate particle ids");
    if (!box.periodic) return;
    const Field axes[3] = {Field::position_x, Field::position_y, Field::position_z};
    for (std::size_t axis = 0; axis < 3; ++axis)
        for (const double x : particles[axes[axis]])
            if (x < 0 || x >= box.size[axis])
                finding("accepted a position " + std::to_string(x) + " outside the box");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The writer's refusals are expected; HDF5 would print each one's stack.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    FuzzedDataProvider fuzz(data, size);
    static const fs::path file = remora::fuzz::scratch_directory("remora-ic-fuzz") / "ic.hdf5";
    remora::Scene scene;
    scene.source = "fuzz scene";
    const remora::fuzz::DescribedFile described = remora::fuzz::write_described_file(fuzz, file);
    scene.box = described.box;
    scene.initial_conditions = remora::FileInitialConditions{file};
    try {
        require_contract(remora::assemble_initial_conditions(scene), scene.box);
    } catch (const remora::SpecError& error) {
        if (described.valid) finding("refused a valid file: " + std::string(error.what()));
        const std::string named =
            "fuzz scene: at /initial_conditions/file: " + file.string() + ": ";
        if (std::string(error.what()).rfind(named, 0) != 0)
            finding("an error that does not name the scene and the file: " +
                    std::string(error.what()));
    }
    if (const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL); open != 0)
        finding("the reader left " + std::to_string(open) + " HDF5 objects open");
    return 0;
}
