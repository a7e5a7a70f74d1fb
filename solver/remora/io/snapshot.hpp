#pragma once
// Snapshots in the GADGET/SWIFT HDF5 layout (groups Header, Units and PartType0), so that h5py
// and yt's GADGET and SWIFT front ends read them without a custom loader.
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/unit_system.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace remora {

// How an extra field is stored: float64, or int32 for a label such as Phase, which readers
// compare and count with (a float would have them compare floats, and uint8 would wrap in
// their arithmetic).
enum class SnapshotStorage { float64, int32 };

// An extra per-particle array, written as PartType0/<name>: one value per particle, as given
// (no unit conversion), and for int32 each an integer in its range.
struct SnapshotField {
    SnapshotField(std::string name, const std::vector<double>* values,
                  SnapshotStorage storage = SnapshotStorage::float64)
        : name(std::move(name)), values(values), storage(storage) {}
    std::string name;
    const std::vector<double>* values;
    SnapshotStorage storage;
};
using SnapshotFields = std::vector<SnapshotField>;

// Writes FILE.tmp and renames it to FILE, so that a reader never sees a half-written snapshot;
// on failure the temporary is removed and an existing FILE is left untouched. Needs the
// position, velocity, mass, smoothing_length, internal_energy and density fields enabled.
// The particles, box and time are in `units`; the file is in units::snapshot_scaling(units)'s
// system, which its Units group states: as given for dimensionless data, and for the solver's
// astro units GADGET's default system (kpc, 1e10 Msun, km/s), which yt.load(file) assumes.
void write_snapshot(const std::filesystem::path& file, const Particles& particles, const Box& box,
                    double time, const UnitSystem& units, const std::string& resolved_scene_json,
                    const SnapshotFields& extra_fields = {});

} // namespace remora
