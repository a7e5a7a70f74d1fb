#include "remora_campaign/grid.hpp"

#include "remora/spec/ideal_gas.hpp"
#include "remora/spec/units.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

namespace remora::campaign {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const Axis& axis, const std::string& reason) {
    throw std::invalid_argument("grid axis \"" + axis.name + "\": " + reason);
}

json& existing_field(json& scene, const Axis& axis, const std::string& pointer_text) {
    json::json_pointer pointer;
    try {
        pointer = json::json_pointer(pointer_text);
    } catch (const json::parse_error&) {
        fail(axis, "\"" + pointer_text + "\" is neither a preset nor a JSON pointer");
    }
    if (!scene.contains(pointer))
        fail(axis, "pointer \"" + pointer_text + "\" is not in the base scene");
    return scene[pointer];
}

void set_field(json& scene, const Axis& axis, const std::string& pointer, const json& value) {
    existing_field(scene, axis, pointer) = value;
}

double positive_factor(const Axis& axis, const json& value) {
    if (!value.is_number() || !(value.get<double>() > 0.0))
        fail(axis, "the factor " + value.dump() + " is not a positive number");
    return value.get<double>();
}

// A particle count must stay an integer; the nearest one is the intended count.
void scale_particles(json& scene, const Axis& axis, const std::string& pointer, double factor) {
    json& particles = existing_field(scene, axis, pointer);
    particles = std::llround(particles.get<double>() * factor);
}

// The entry a named preset's value names, or a failure that lists the names there are.
template <typename Entry>
const Entry& named_entry(const std::map<std::string, Entry, std::less<>>& table, const Axis& axis,
                         const std::string& kind, const json& value) {
    const auto found = value.is_string() ? table.find(value.get<std::string>()) : table.end();
    if (found != table.end()) return found->second;
    std::string known;
    for (const auto& entry : table)
        known += (known.empty() ? "" : ", ") + entry.first;
    fail(axis, "unknown " + kind + " " + value.dump() + " (known: " + known + ")");
}

// Table 1 of the study: a clump speed and a medium temperature (the presets file's numbers),
// the clump moving along +x as the brief sets it off.
void apply_regime(const Presets& presets, json& scene, const Axis& axis, const json& value) {
    const Regime& regime = named_entry(presets.regimes, axis, "regime", value);
    set_field(scene, axis, "/initial_conditions/medium/temperature", regime.medium_temperature_k);
    set_field(scene, axis, "/initial_conditions/clump/velocity",
              json::array({regime.clump_speed_km_s, 0.0, 0.0}));
}

// The study's two media (Table 1), by temperature.
void apply_medium(const Presets& presets, json& scene, const Axis& axis, const json& value) {
    set_field(scene, axis, "/initial_conditions/medium/temperature",
              named_entry(presets.medium_temperatures_k, axis, "medium", value));
}

double sound_speed_of_medium(json& scene, const Axis& axis) {
    const double temperature =
        existing_field(scene, axis, "/initial_conditions/medium/temperature").get<double>();
    const double mu =
        existing_field(scene, axis, "/initial_conditions/mean_molecular_weight").get<double>();
    const double gamma = existing_field(scene, axis, "/eos/gamma").get<double>();
    return ideal_gas_sound_speed(gamma,
                                 units::internal_energy_from_temperature(temperature, mu, gamma));
}

void scale_time(json& time, const Axis& axis, const std::string& pointer, double factor) {
    if (!time.is_number())
        fail(axis, "the time " + time.dump() + " at " + pointer + " is not a number");
    time = time.get<double>() * factor;
}

// The presets' times of the run, each a number or an array of them, times factor.
void scale_times(const Presets& presets, json& scene, const Axis& axis, double factor) {
    for (const std::string& pointer : presets.mach_scaled_times) {
        if (!scene.contains(json::json_pointer(pointer))) continue;
        json& field = existing_field(scene, axis, pointer);
        if (!field.is_array()) {
            scale_time(field, axis, pointer, factor);
            continue;
        }
        for (auto& time : field)
            scale_time(time, axis, pointer, factor);
    }
}

// Figs. 2-3: the clump's speed set to a Mach number of the medium (as the point has it so
// far, so a medium axis goes first), along its base direction. The run's times scale by the
// ratio of the speeds, so that every point travels the distances the base scene does: the
// same transient, and the same path short of the clump's own wake.
void apply_mach_number(const Presets& presets, json& scene, const Axis& axis, const json& value) {
    const double mach = positive_factor(axis, value);
    json& velocity = existing_field(scene, axis, "/initial_conditions/clump/velocity");
    const double base_speed =
        std::hypot(velocity[0].get<double>(), velocity[1].get<double>(), velocity[2].get<double>());
    if (!(base_speed > 0.0)) fail(axis, "the base scene's clump has no direction of motion");
    const double speed = mach * sound_speed_of_medium(scene, axis);
    for (auto& component : velocity)
        component = component.get<double>() * speed / base_speed;
    scale_times(presets, scene, axis, base_speed / speed);
}

// Table 2: more, lighter hot particles at the same mass density.
void apply_n_hot_factor(const Presets&, json& scene, const Axis& axis, const json& value) {
    scale_particles(scene, axis, "/initial_conditions/medium/particles",
                    positive_factor(axis, value));
}

// Table 3: a denser medium of particles of the same mass, so the count grows with the density.
void apply_rho_hot_factor(const Presets&, json& scene, const Axis& axis, const json& value) {
    const double factor = positive_factor(axis, value);
    scale_particles(scene, axis, "/initial_conditions/medium/particles", factor);
    json& overdensity = existing_field(scene, axis, "/initial_conditions/medium/overdensity");
    overdensity = overdensity.get<double>() * factor;
}

// The convergence study's clump resolution (issue 21): the same clump (its mass and the sphere
// it starts in) in N particles. The particle mass goes as 1/N; h_min and the softening go as
// N^(-1/3), the mean spacing of N particles in that sphere, so that each clump particle has as
// many others within its floor and within its softening as at the base count. The clump is the
// same object, sampled more finely: its initial mass distribution is unchanged, and what the
// finer sampling does to the relaxed clump's size is measured by the run.
void apply_clump_particles(const Presets&, json& scene, const Axis& axis, const json& value) {
    if (!value.is_number_integer() || value.get<long>() < 1)
        fail(axis, "the clump particle count " + value.dump() + " is not a positive integer");
    json& particles = existing_field(scene, axis, "/initial_conditions/clump/particles");
    json& particle_mass = existing_field(scene, axis, "/initial_conditions/clump/particle_mass");
    const double ratio = value.get<double>() / particles.get<double>();
    const double spacing_factor = std::cbrt(1.0 / ratio);
    particle_mass = particle_mass.get<double>() / ratio;
    particles = value;
    for (const char* pointer : {"/sph/h_min", "/gravity/softening"}) {
        json& length = existing_field(scene, axis, pointer);
        length = length.get<double>() * spacing_factor;
    }
}

// One seed for every random draw, so that a seed axis gives independent realisations.
void apply_seed(const Presets&, json& scene, const Axis& axis, const json& value) {
    if (!value.is_number_integer() || value < 0)
        fail(axis, "the seed " + value.dump() + " is not a non-negative integer");
    for (const char* pointer :
         {"/seed", "/initial_conditions/medium/glass/seed", "/initial_conditions/clump/seed"})
        set_field(scene, axis, pointer, value);
}

bool is_preset_point(const json& value);

// A named group of scheme settings from the presets (the study's "paper", "reference" and
// "fast", whose reasons the presets file gives), or an object of JSON pointers -> values for
// one-at-a-time variations of them.
void apply_settings(const Presets& presets, json& scene, const Axis& axis, const json& value) {
    const json* pointers = &value;
    if (value.is_string()) {
        pointers = &named_entry(presets.settings, axis, "settings", value);
    } else if (!is_preset_point(value)) {
        fail(axis,
             "settings " + value.dump() + " are neither a name nor an object of JSON pointers");
    }
    for (const auto& [pointer, member] : pointers->items())
        set_field(scene, axis, pointer, member);
}

using Preset = std::function<void(const Presets&, json&, const Axis&, const json&)>;

const std::map<std::string, Preset, std::less<>>& preset_table() {
    static const std::map<std::string, Preset, std::less<>> table = {
        {"regime", apply_regime},
        {"medium", apply_medium},
        {"mach_number", apply_mach_number},
        {"n_hot_factor", apply_n_hot_factor},
        {"rho_hot_factor", apply_rho_hot_factor},
        {"clump_particles", apply_clump_particles},
        {"seed", apply_seed},
        {"settings", apply_settings}};
    return table;
}

bool is_preset_point(const json& value) {
    if (!value.is_object() || value.empty()) return false;
    for (const auto& [key, member] : value.items())
        if (key.empty() || key.front() != '/') return false;
    return true;
}

void apply(const Presets& presets, json& scene, const Axis& axis, const json& value) {
    if (const auto preset = preset_table().find(axis.path); preset != preset_table().end()) {
        preset->second(presets, scene, axis, value);
    } else if (is_preset_point(value)) {
        for (const auto& [pointer, member] : value.items())
            set_field(scene, axis, axis.path + pointer, member);
    } else {
        set_field(scene, axis, axis.path, value);
    }
}

void check_axes(const std::vector<Axis>& axes) {
    std::set<std::string> names;
    for (const Axis& axis : axes) {
        if (axis.values.empty()) fail(axis, "has no values");
        if (!names.insert(axis.name).second) fail(axis, "the name is used by another axis");
    }
}

std::string lengths(const std::vector<Axis>& axes) {
    std::string text;
    for (const Axis& axis : axes)
        text +=
            (text.empty() ? "" : ", ") + axis.name + " has " + std::to_string(axis.values.size());
    return text;
}

void check_zip_lengths(const std::vector<Axis>& axes) {
    for (const Axis& axis : axes)
        if (axis.values.size() != axes.front().values.size())
            throw std::invalid_argument("zipped grid axes must have equal lengths: " +
                                        lengths(axes));
}

// Which value of each axis the given point takes: a mixed-radix count, last axis fastest.
std::vector<std::size_t> cross_indices(const std::vector<Axis>& axes, std::size_t point) {
    std::vector<std::size_t> indices(axes.size());
    for (std::size_t i = axes.size(); i-- > 0;) {
        indices[i] = point % axes[i].values.size();
        point /= axes[i].values.size();
    }
    return indices;
}

GridPoint make_point(const Presets& presets, const json& base_scene, const std::vector<Axis>& axes,
                     const std::vector<std::size_t>& indices) {
    GridPoint point{json::object(), base_scene};
    for (std::size_t i = 0; i < axes.size(); ++i) {
        const json& value = axes[i].values[indices[i]];
        apply(presets, point.scene, axes[i], value);
        point.coordinates[axes[i].name] = value;
    }
    return point;
}

std::vector<GridPoint> expand_cross(const Presets& presets, const json& base_scene,
                                    const std::vector<Axis>& axes) {
    std::size_t count = 1;
    for (const Axis& axis : axes)
        count *= axis.values.size();
    std::vector<GridPoint> points;
    points.reserve(count);
    for (std::size_t point = 0; point < count; ++point)
        points.push_back(make_point(presets, base_scene, axes, cross_indices(axes, point)));
    return points;
}

std::vector<GridPoint> expand_zip(const Presets& presets, const json& base_scene,
                                  const std::vector<Axis>& axes) {
    check_zip_lengths(axes);
    const std::size_t count = axes.empty() ? 1 : axes.front().values.size();
    std::vector<GridPoint> points;
    points.reserve(count);
    for (std::size_t point = 0; point < count; ++point)
        points.push_back(
            make_point(presets, base_scene, axes, std::vector<std::size_t>(axes.size(), point)));
    return points;
}

} // namespace

std::vector<GridPoint> expand(const Presets& presets, const json& base_scene,
                              const std::vector<Axis>& axes, bool zip) {
    check_axes(axes);
    return zip ? expand_zip(presets, base_scene, axes) : expand_cross(presets, base_scene, axes);
}

} // namespace remora::campaign
