#include "remora/io/snapshot.hpp"

#include "remora/io/hdf5_file.hpp"
#include "remora/spec/units.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

namespace remora {
namespace {

// GADGET's header arrays have one slot per particle type; gas is type 0.
constexpr std::size_t particle_type_count = 6;

// The values times factor, in storage unless the factor is 1, when they are the input itself.
std::span<const double> scaled(std::span<const double> values, double factor,
                               std::vector<double>& storage) {
    if (factor == 1.0) return values;
    storage.resize(values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
        storage[i] = values[i] * factor;
    return storage;
}

void write_header(hdf5::File& output, std::size_t count, const Box& box, double time,
                  const units::SnapshotScaling& scaling, const std::string& resolved_scene_json) {
    hdf5::Group header = output.create_group("Header");
    // NumPart_ThisFile has no high word, so a single-file snapshot cannot hold more.
    if (count > std::numeric_limits<std::uint32_t>::max())
        header.location().fail(std::to_string(count) + " particles exceed the 32-bit count");
    std::array<std::uint32_t, particle_type_count> counts{};
    counts[0] = static_cast<std::uint32_t>(count);
    const std::array<std::uint32_t, particle_type_count> high_words{};
    // Zero masses in the table tell readers to use the per-particle Masses dataset.
    const std::array<double, particle_type_count> mass_table{};

    // GADGET's BoxSize is one number, which yt's GADGET front end requires; a box with unequal
    // sides has no GADGET form and gets SWIFT's three.
    std::vector<double> sides;
    const std::span<const double> size = scaled(box.size, scaling.length, sides);
    if (size[0] == size[1] && size[1] == size[2])
        header.write_attribute("BoxSize", size[0]);
    else
        header.write_attribute("BoxSize", size);
    header.write_attribute("NumPart_ThisFile", std::span<const std::uint32_t>(counts));
    header.write_attribute("NumPart_Total", std::span<const std::uint32_t>(counts));
    header.write_attribute("NumPart_Total_HighWord", std::span<const std::uint32_t>(high_words));
    header.write_attribute("MassTable", std::span<const double>(mass_table));
    header.write_attribute("Time", time * scaling.time);
    header.write_attribute("Redshift", 0.0);
    header.write_attribute("NumFilesPerSnapshot", 1);
    header.write_attribute("Flag_Entropy_ICs", 0);
    header.write_attribute("Dimension", 3);
    // No cosmology: a static box in h100 = 1 units.
    header.write_attribute("Omega0", 0.0);
    header.write_attribute("OmegaLambda", 0.0);
    header.write_attribute("HubbleParam", 1.0);
    header.write_attribute("Code", std::string("remora"));
    header.write_attribute("RemoraScene", resolved_scene_json);
}

// SWIFT's attribute names, which yt's SWIFT front end looks up verbatim.
void write_units(hdf5::File& output, const UnitSystem& units) {
    hdf5::Group group = output.create_group("Units");
    group.write_attribute("Unit length in cgs (U_L)", units.length_cgs);
    group.write_attribute("Unit mass in cgs (U_M)", units.mass_cgs);
    group.write_attribute("Unit time in cgs (U_t)", units.time_cgs);
    group.write_attribute("Unit current in cgs (U_I)", units.current_cgs);
    group.write_attribute("Unit temperature in cgs (U_T)", units.temperature_cgs);
}

void write_integers(hdf5::Group& gas, const std::string& name, const std::vector<double>& values) {
    std::vector<std::int32_t> integers(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        const double value = values[i];
        if (!(value >= std::numeric_limits<std::int32_t>::min() &&
              value <= std::numeric_limits<std::int32_t>::max() && value == std::trunc(value)))
            gas.location().child(name).fail("value " + std::to_string(i) + " is " +
                                            std::to_string(value) + ", not a 32-bit integer");
        integers[i] = static_cast<std::int32_t>(value);
    }
    gas.write_int32(name, integers);
}

void write_extra_field(hdf5::Group& gas, const SnapshotField& field, std::size_t count) {
    if (field.values == nullptr) gas.location().child(field.name).fail("extra field has no data");
    const std::vector<double>& values = *field.values;
    if (values.size() != count)
        gas.location()
            .child(field.name)
            .fail("extra field has " + std::to_string(values.size()) + " values for " +
                  std::to_string(count) + " particles");
    if (field.storage == SnapshotStorage::int32)
        write_integers(gas, field.name, values);
    else
        gas.write_doubles(field.name, values);
}

void write_gas(hdf5::File& output, const Particles& particles,
               const units::SnapshotScaling& scaling, const SnapshotFields& extra) {
    hdf5::Group gas = output.create_group("PartType0");
    std::vector<double> x, y, z;
    gas.write_vectors("Coordinates", scaled(particles[Field::position_x], scaling.length, x),
                      scaled(particles[Field::position_y], scaling.length, y),
                      scaled(particles[Field::position_z], scaling.length, z));
    gas.write_vectors("Velocities", particles[Field::velocity_x], particles[Field::velocity_y],
                      particles[Field::velocity_z]);
    gas.write_doubles("Masses", particles[Field::mass]);
    std::vector<double> scratch;
    gas.write_doubles("SmoothingLength",
                      scaled(particles[Field::smoothing_length], scaling.length, scratch));
    gas.write_doubles("InternalEnergy", particles[Field::internal_energy]);
    gas.write_doubles("Density", scaled(particles[Field::density], scaling.density, scratch));
    gas.write_uint64("ParticleIDs", particles.ids());
    for (const SnapshotField& field : extra)
        write_extra_field(gas, field, particles.size());
}

void write_contents(const std::filesystem::path& file, const Particles& particles, const Box& box,
                    double time, const UnitSystem& units, const std::string& resolved_scene_json,
                    const SnapshotFields& extra_fields) {
    const units::SnapshotScaling scaling = units::snapshot_scaling(units);
    hdf5::File output = hdf5::File::create(file);
    write_header(output, particles.size(), box, time, scaling, resolved_scene_json);
    write_units(output, scaling.file);
    write_gas(output, particles, scaling, extra_fields);
    output.close();
}

} // namespace

void write_snapshot(const std::filesystem::path& file, const Particles& particles, const Box& box,
                    double time, const UnitSystem& units, const std::string& resolved_scene_json,
                    const SnapshotFields& extra_fields) {
    std::filesystem::path temporary = file;
    temporary += ".tmp";
    try {
        write_contents(temporary, particles, box, time, units, resolved_scene_json, extra_fields);
        std::filesystem::rename(temporary, file);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw;
    }
}

} // namespace remora
