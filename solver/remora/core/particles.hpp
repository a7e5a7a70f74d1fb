#pragma once
// Particle storage as one array per field (structure of arrays). Only the fields a scene
// enables are allocated, so an idle physics module costs no memory.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace remora {

enum class Field : std::size_t {
    position_x,
    position_y,
    position_z,
    velocity_x,
    velocity_y,
    velocity_z,
    acceleration_x,
    acceleration_y,
    acceleration_z,
    mass,
    smoothing_length,
    density,
    internal_energy,
    internal_energy_rate,
    pressure,
    sound_speed,
    neighbour_count,
    max_viscous_mu,          // max_j |mu_ij|, for the Courant condition
    velocity_divergence,     // Balsara switch only
    velocity_curl,           // Balsara switch only
    balsara_factor,          // Balsara switch only
    phase,                   // drag scenes only: 0 for the medium, 1 for the clump
    initial_internal_energy, // drag scenes only: u at t = 0, for the heating of the medium
    grad_h_factor,           // sph.grad_h only: f_i of Springel & Hernquist (2002)
    energy_density,          // pressure-energy SPH only: q_i = sum_j m_j u_j W_ij
    viscosity_alpha,         // time-dependent alpha only: each particle's alpha
    previous_divergence,     // time-dependent alpha only: div v at the particle's last update
    alpha_update_time,       // time-dependent alpha only: the time of that update
    count
};

inline constexpr std::size_t field_count = static_cast<std::size_t>(Field::count);

// Name table, in the order of Field.
inline constexpr std::array<std::string_view, field_count> field_names = {"position_x",
                                                                          "position_y",
                                                                          "position_z",
                                                                          "velocity_x",
                                                                          "velocity_y",
                                                                          "velocity_z",
                                                                          "acceleration_x",
                                                                          "acceleration_y",
                                                                          "acceleration_z",
                                                                          "mass",
                                                                          "smoothing_length",
                                                                          "density",
                                                                          "internal_energy",
                                                                          "internal_energy_rate",
                                                                          "pressure",
                                                                          "sound_speed",
                                                                          "neighbour_count",
                                                                          "max_viscous_mu",
                                                                          "velocity_divergence",
                                                                          "velocity_curl",
                                                                          "balsara_factor",
                                                                          "phase",
                                                                          "initial_internal_energy",
                                                                          "grad_h_factor",
                                                                          "energy_density",
                                                                          "viscosity_alpha",
                                                                          "previous_divergence",
                                                                          "alpha_update_time"};

constexpr std::string_view field_name(Field field) {
    return field_names[static_cast<std::size_t>(field)];
}

// The fields every hydro scene needs.
std::vector<Field> hydro_fields();

struct ReorderScratch {
    std::vector<double> values;
    std::vector<std::uint64_t> ids;
};

// values[k] becomes values[order[k]], through scratch.
template <class Value>
void reorder_values(const std::vector<std::uint32_t>& order, std::vector<Value>& values,
                    std::vector<Value>& scratch) {
    scratch.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        scratch[k] = values[order[k]];
    values.swap(scratch);
}

class Particles {
public:
    explicit Particles(std::size_t count = 0);

    std::size_t size() const { return ids_.size(); }

    // Allocates the field (zero-filled) if it is not yet enabled.
    void enable(Field field);
    bool has(Field field) const { return enabled_[index(field)]; }

    // Throws std::logic_error if the field is not enabled: a module that reads a field the
    // scene did not switch on is a programming error.
    std::vector<double>& operator[](Field field);
    const std::vector<double>& operator[](Field field) const;
    double* data(Field field) { return (*this)[field].data(); }
    const double* data(Field field) const { return (*this)[field].data(); }

    std::vector<std::uint64_t>& ids() { return ids_; }
    const std::vector<std::uint64_t>& ids() const { return ids_; }

    // Resizes every enabled field and the ids.
    void resize(std::size_t count);

    // Appends one particle: enabled fields are zero except those set by the caller afterwards.
    std::size_t append(std::uint64_t id);

    std::vector<Field> enabled_fields() const;

    // Puts particle order[k] at slot k in every enabled field and the ids; scratch is reused,
    // so that a reorder in the step loop allocates nothing once sized.
    void reorder(const std::vector<std::uint32_t>& order, ReorderScratch& scratch);

private:
    static constexpr std::size_t index(Field field) { return static_cast<std::size_t>(field); }
    std::array<std::vector<double>, field_count> fields_{};
    std::array<bool, field_count> enabled_{};
    std::vector<std::uint64_t> ids_;
};

} // namespace remora
