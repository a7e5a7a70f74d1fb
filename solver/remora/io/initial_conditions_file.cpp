#include "remora/io/initial_conditions_file.hpp"

#include "remora/io/hdf5_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace remora {
namespace {

using Ids = std::vector<std::uint64_t>;

// Shortest text that reads back to the same double, so that a position just past the box edge
// is not reported as "1".
std::string format_value(double value) {
    std::array<char, 32> text{};
    const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
    return std::string(text.data(), result.ptr);
}

std::string particle_label(std::size_t index, const Ids& ids) {
    return "particle " + std::to_string(index) + " (id " + std::to_string(ids[index]) + ")";
}

// One dataset's values, flattened: `components` values per particle.
struct Column {
    hdf5::Location location;
    std::size_t components;
    std::vector<double> values;
};

std::string describe_value(const Column& column, std::size_t flat_index, const Ids& ids) {
    static constexpr std::array<const char*, 3> axis_names = {"x", "y", "z"};
    const std::string value = format_value(column.values[flat_index]);
    const std::string label = particle_label(flat_index / column.components, ids);
    if (column.components == 1) return label + " has value " + value;
    return label + " has " + axis_names[flat_index % column.components] + " = " + value;
}

bool is_finite(double value) {
    return std::isfinite(value);
}
bool is_positive(double value) {
    return value > 0;
}
bool is_non_negative(double value) {
    return value >= 0;
}

void require(const Column& column, const Ids& ids, bool (*accept)(double),
             const std::string& expected) {
    for (std::size_t i = 0; i < column.values.size(); ++i)
        if (!accept(column.values[i]))
            column.location.fail(describe_value(column, i, ids) + "; expected " + expected);
}

std::size_t particle_count(const hdf5::Dataset& coordinates) {
    const std::vector<hsize_t> shape = coordinates.shape();
    if (shape.size() != 2 || shape[1] != 3)
        coordinates.location().fail("expected dataset of shape Nx3, found shape " +
                                    hdf5::describe_shape(shape));
    if (shape[0] == 0) coordinates.location().fail("contains no particles");
    // Before the particles are allocated: found by fuzz/ic_file_fuzzer, a never-written
    // Coordinates of shape 2^31 x 3 in a 2 KB file made the reader allocate 2^31 particles.
    // Every other dataset must match this count, so this one check bounds the memory.
    coordinates.require_stored();
    return shape[0];
}

Ids read_ids(const hdf5::Group& gas, std::size_t count) {
    const hdf5::Dataset dataset = gas.open_dataset("ParticleIDs");
    dataset.require_shape({count});
    dataset.require_stored();
    Ids ids = dataset.read_uint64();
    std::unordered_map<std::uint64_t, std::size_t> first_index;
    first_index.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        const auto [earlier, inserted] = first_index.emplace(ids[i], i);
        if (!inserted)
            dataset.location().fail(particle_label(i, ids) + " repeats the id of particle " +
                                    std::to_string(earlier->second));
    }
    return ids;
}

// The dataset, with `components` values per particle, every one written.
hdf5::Dataset open_per_particle(const hdf5::Group& gas, const std::string& name, std::size_t count,
                                std::size_t components) {
    hdf5::Dataset dataset = gas.open_dataset(name);
    dataset.require_shape(components == 1 ? std::vector<hsize_t>{count}
                                          : std::vector<hsize_t>{count, components});
    // Unwritten elements would read back as the fill value, data that nobody wrote.
    dataset.require_stored();
    return dataset;
}

// The dataset's values times factor (its unit in the solver's), checked finite after the
// scaling, which can overflow a finite value (found by fuzz/ic_file_fuzzer).
Column read_column(const hdf5::Group& gas, const std::string& name, std::size_t count,
                   std::size_t components, const Ids& ids, double factor = 1.0) {
    const hdf5::Dataset dataset = open_per_particle(gas, name, count, components);
    Column column{dataset.location(), components, dataset.read_doubles()};
    if (factor != 1.0)
        for (double& value : column.values)
            value *= factor;
    require(column, ids, is_finite,
            factor != 1.0 ? "a finite value in the solver's units" : "a finite value");
    return column;
}

void require_inside_box(const Column& positions, const Box& box, const Ids& ids) {
    if (!box.periodic) return;
    for (std::size_t i = 0; i < positions.values.size(); ++i) {
        const double length = box.size[i % 3];
        const double x = positions.values[i];
        if (x < 0 || x >= length)
            positions.location.fail(describe_value(positions, i, ids) +
                                    ", outside the periodic box [0, " + format_value(length) + ")");
    }
}

void store(Particles& particles, Field field, Column column) {
    particles.enable(field);
    particles[field] = std::move(column.values);
}

void store_vectors(Particles& particles, const Column& column, const std::array<Field, 3>& fields) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
        particles.enable(fields[axis]);
        std::vector<double>& component = particles[fields[axis]];
        for (std::size_t i = 0; i < particles.size(); ++i)
            component[i] = column.values[3 * i + axis];
    }
}

// Phase labels: integers as remora writes them, or float64 as it wrote them before.
Column read_phases(const hdf5::Group& gas, std::size_t count, const Ids& ids) {
    const hdf5::Dataset dataset = open_per_particle(gas, "Phase", count, 1);
    Column phases{dataset.location(), 1, dataset.read_numbers()};
    require(phases, ids, is_finite, "a finite value");
    return phases;
}

// Factors from the file's units to the solver's: 1 where they agree.
struct Scales {
    double length = 1.0, mass = 1.0, velocity = 1.0, energy = 1.0;
};

Scales scales_into(const hdf5::File& input, const UnitSystem& internal) {
    const hdf5::Group root = input.open_group("/");
    if (!root.contains("Units")) return {};
    const hdf5::Group group = input.open_group("Units");
    auto unit = [&](const char* name) {
        const std::vector<double> values = group.read_double_attribute(name);
        if (values.size() != 1 || !(values[0] > 0.0) || !std::isfinite(values[0]))
            group.location().fail(std::string("attribute \"") + name +
                                  "\" must be one positive number");
        return values[0];
    };
    const double length = unit("Unit length in cgs (U_L)") / internal.length_cgs;
    const double mass = unit("Unit mass in cgs (U_M)") / internal.mass_cgs;
    const double time = unit("Unit time in cgs (U_t)") / internal.time_cgs;
    const double velocity = length / time;
    return {length, mass, velocity, velocity * velocity};
}

// InternalEnergy, or where the file has none and the reader may, u from Temperature.
Column read_energies(const hdf5::Group& gas, std::size_t count, const Ids& ids,
                     const InitialConditionsReading& reading, double factor) {
    if (gas.contains("InternalEnergy") || !reading.energy_from_temperature) {
        Column energies = read_column(gas, "InternalEnergy", count, 1, ids, factor);
        require(energies, ids, is_non_negative, "a non-negative internal energy");
        return energies;
    }
    // Temperatures are in K whatever the file's units; the rule gives solver units.
    Column temperatures = read_column(gas, "Temperature", count, 1, ids);
    require(temperatures, ids, is_non_negative, "a non-negative temperature");
    for (double& value : temperatures.values)
        value = reading.energy_from_temperature(value);
    require(temperatures, ids, is_finite, "a finite internal energy from its temperature");
    return temperatures;
}

} // namespace

Particles read_initial_conditions(const std::filesystem::path& file, const Box& box,
                                  const InitialConditionsReading& reading) {
    const hdf5::File input = hdf5::File::open(file);
    const Scales scales = scales_into(input, reading.internal_units);
    const hdf5::Group gas = input.open_group("PartType0");
    const std::size_t count = particle_count(gas.open_dataset("Coordinates"));
    Particles particles(count);
    particles.ids() = read_ids(gas, count);
    const Ids& ids = particles.ids();

    const Column positions = read_column(gas, "Coordinates", count, 3, ids, scales.length);
    require_inside_box(positions, box, ids);
    const Column velocities = read_column(gas, "Velocities", count, 3, ids, scales.velocity);
    // After the scaling, which can take a tiny positive mass to zero.
    Column masses = read_column(gas, "Masses", count, 1, ids, scales.mass);
    require(masses, ids, is_positive, "a positive mass");
    Column energies = read_energies(gas, count, ids, reading, scales.energy);

    store_vectors(particles, positions, {Field::position_x, Field::position_y, Field::position_z});
    store_vectors(particles, velocities, {Field::velocity_x, Field::velocity_y, Field::velocity_z});
    store(particles, Field::mass, std::move(masses));
    store(particles, Field::internal_energy, std::move(energies));
    // Zero is the solver's "no guess, start from the mean density"; a negative length is not
    // data, and left alone it would be silently replaced by that guess.
    if (gas.contains("SmoothingLength")) {
        Column smoothing_lengths =
            read_column(gas, "SmoothingLength", count, 1, ids, scales.length);
        require(smoothing_lengths, ids, is_non_negative, "a non-negative smoothing length");
        store(particles, Field::smoothing_length, std::move(smoothing_lengths));
    }
    if (gas.contains("Phase")) store(particles, Field::phase, read_phases(gas, count, ids));
    return particles;
}

} // namespace remora
