#include "remora/io/snapshot.hpp"

#include "remora/io/hdf5_file.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <span>

namespace remora {
namespace {

// GADGET's header arrays have one slot per particle type; gas is type 0.
constexpr std::size_t particle_type_count = 6;

void write_header(hdf5::File& output, std::size_t count, const Box& box, double time,
                  const std::string& resolved_scene_json) {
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
    if (box.size[0] == box.size[1] && box.size[1] == box.size[2])
        header.write_attribute("BoxSize", box.size[0]);
    else
        header.write_attribute("BoxSize", std::span<const double>(box.size));
    header.write_attribute("NumPart_ThisFile", std::span<const std::uint32_t>(counts));
    header.write_attribute("NumPart_Total", std::span<const std::uint32_t>(counts));
    header.write_attribute("NumPart_Total_HighWord", std::span<const std::uint32_t>(high_words));
    header.write_attribute("MassTable", std::span<const double>(mass_table));
    header.write_attribute("Time", time);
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

void write_extra_field(hdf5::Group& gas, const std::string& name, const std::vector<double>* values,
                       std::size_t count) {
    if (values == nullptr) gas.location().child(name).fail("extra field has no data");
    if (values->size() != count)
        gas.location().child(name).fail("extra field has " + std::to_string(values->size()) +
                                        " values for " + std::to_string(count) + " particles");
    gas.write_doubles(name, *values);
}

void write_gas(hdf5::File& output, const Particles& particles, const SnapshotFields& extra) {
    hdf5::Group gas = output.create_group("PartType0");
    gas.write_vectors("Coordinates", particles[Field::position_x], particles[Field::position_y],
                      particles[Field::position_z]);
    gas.write_vectors("Velocities", particles[Field::velocity_x], particles[Field::velocity_y],
                      particles[Field::velocity_z]);
    gas.write_doubles("Masses", particles[Field::mass]);
    gas.write_doubles("SmoothingLength", particles[Field::smoothing_length]);
    gas.write_doubles("InternalEnergy", particles[Field::internal_energy]);
    gas.write_doubles("Density", particles[Field::density]);
    gas.write_uint64("ParticleIDs", particles.ids());
    for (const auto& [name, values] : extra)
        write_extra_field(gas, name, values, particles.size());
}

void write_contents(const std::filesystem::path& file, const Particles& particles, const Box& box,
                    double time, const UnitSystem& units, const std::string& resolved_scene_json,
                    const SnapshotFields& extra_fields) {
    hdf5::File output = hdf5::File::create(file);
    write_header(output, particles.size(), box, time, resolved_scene_json);
    write_units(output, units);
    write_gas(output, particles, extra_fields);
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
