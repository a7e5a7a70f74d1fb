#include "remora/core/particles.hpp"

#include <stdexcept>
#include <string>

namespace remora {

std::vector<Field> hydro_fields() {
    return {Field::position_x,       Field::position_y,
            Field::position_z,       Field::velocity_x,
            Field::velocity_y,       Field::velocity_z,
            Field::acceleration_x,   Field::acceleration_y,
            Field::acceleration_z,   Field::mass,
            Field::smoothing_length, Field::density,
            Field::internal_energy,  Field::internal_energy_rate,
            Field::pressure,         Field::sound_speed,
            Field::neighbour_count,  Field::max_viscous_mu};
}

Particles::Particles(std::size_t count) : ids_(count) {}

void Particles::enable(Field field) {
    if (enabled_[index(field)]) return;
    enabled_[index(field)] = true;
    fields_[index(field)].assign(size(), 0.0);
}

std::vector<double>& Particles::operator[](Field field) {
    if (!enabled_[index(field)])
        throw std::logic_error("particle field '" + std::string(field_name(field)) +
                               "' is not enabled for this scene");
    return fields_[index(field)];
}

const std::vector<double>& Particles::operator[](Field field) const {
    return const_cast<Particles&>(*this)[field];
}

void Particles::resize(std::size_t count) {
    ids_.resize(count);
    for (std::size_t f = 0; f < field_count; ++f)
        if (enabled_[f]) fields_[f].resize(count, 0.0);
}

std::size_t Particles::append(std::uint64_t id) {
    const std::size_t slot = size();
    resize(slot + 1);
    ids_[slot] = id;
    return slot;
}

void Particles::reorder(const std::vector<std::uint32_t>& order, ReorderScratch& scratch) {
    for (std::size_t f = 0; f < field_count; ++f)
        if (enabled_[f]) reorder_values(order, fields_[f], scratch.values);
    reorder_values(order, ids_, scratch.ids);
}

std::vector<Field> Particles::enabled_fields() const {
    std::vector<Field> result;
    for (std::size_t f = 0; f < field_count; ++f)
        if (enabled_[f]) result.push_back(static_cast<Field>(f));
    return result;
}

} // namespace remora
