#include "remora/spec/scene.hpp"

#include "remora/spec/scene_fields.hpp"

#include <utility>

namespace remora {

using nlohmann::json;

NLOHMANN_JSON_SERIALIZE_ENUM(Symmetrisation, {{Symmetrisation::arithmetic, "arithmetic"},
                                              {Symmetrisation::geometric, "geometric"},
                                              {Symmetrisation::harmonic, "harmonic"},
                                              {Symmetrisation::kernel_average, "kernel_average"}})
NLOHMANN_JSON_SERIALIZE_ENUM(DensityForm, {{DensityForm::gather, "gather"},
                                           {DensityForm::symmetric, "symmetric"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ForceForm,
                             {{ForceForm::symmetrised, "symmetrised"}, {ForceForm::split, "split"}})
NLOHMANN_JSON_SERIALIZE_ENUM(SmoothingLengthRule,
                             {{SmoothingLengthRule::neighbour_count, "neighbour_count"},
                              {SmoothingLengthRule::weighted_count, "weighted_count"},
                              {SmoothingLengthRule::mass, "mass"}})
NLOHMANN_JSON_SERIALIZE_ENUM(Formulation, {{Formulation::density_energy, "density_energy"},
                                           {Formulation::pressure_energy, "pressure_energy"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ConductionType, {{ConductionType::none, "none"},
                                              {ConductionType::price2008, "price2008"}})
NLOHMANN_JSON_SERIALIZE_ENUM(DecouplingType, {{DecouplingType::none, "none"},
                                              {DecouplingType::pearce1999, "pearce1999"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ViscosityType, {{ViscosityType::monaghan, "monaghan"},
                                             {ViscosityType::signal_velocity, "signal_velocity"}})
NLOHMANN_JSON_SERIALIZE_ENUM(AlphaEvolution, {{AlphaEvolution::constant, "constant"},
                                              {AlphaEvolution::cullen_dehnen, "cullen_dehnen"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ClumpPreparation,
                             {{ClumpPreparation::isothermal, "isothermal"},
                              {ClumpPreparation::adiabatic, "adiabatic"},
                              {ClumpPreparation::temperature_floor, "temperature_floor"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ClumpProfile, {{ClumpProfile::compact, "compact"},
                                            {ClumpProfile::diffuse_core, "diffuse_core"}})
NLOHMANN_JSON_SERIALIZE_ENUM(UnitSystemName,
                             {{UnitSystemName::code, "code"}, {UnitSystemName::astro, "astro"}})
NLOHMANN_JSON_SERIALIZE_ENUM(GravityType, {{GravityType::none, "none"},
                                           {GravityType::clump, "clump"},
                                           {GravityType::periodic, "periodic"}})
NLOHMANN_JSON_SERIALIZE_ENUM(SofteningLaw, {{SofteningLaw::spline, "spline"},
                                            {SofteningLaw::repulsive, "repulsive"}})
NLOHMANN_JSON_SERIALIZE_ENUM(ClumpMode, {{ClumpMode::free, "free"},
                                         {ClumpMode::constant_velocity, "constant_velocity"}})
NLOHMANN_JSON_SERIALIZE_ENUM(TimeStepping, {{TimeStepping::global, "global"},
                                            {TimeStepping::individual, "individual"}})
NLOHMANN_JSON_SERIALIZE_ENUM(Arrangement,
                             {{Arrangement::lattice, "lattice"}, {Arrangement::random, "random"}})

std::string to_string(Symmetrisation symmetrisation) {
    return json(symmetrisation).get<std::string>();
}

std::string to_string(SmoothingLengthRule rule) {
    return json(rule).get<std::string>();
}

namespace {

// A visitor that does nothing, to ask whether a type has a field list.
struct IgnoreField {
    template <class T> void operator()(const char*, T&&) const {}
};

// A section: a type with a field list in scene_fields.hpp.
template <class T>
concept Section = requires(T& section, IgnoreField visit) {
    fields(section, visit);
};

// Reads a section's keys: a key absent keeps the member's default.
class Reader {
public:
    explicit Reader(const json& object) : object_(object) {}

    template <class T> void operator()(const char* key, T&& target) const {
        if (object_.contains(key)) read_value(object_.at(key), target);
    }

    template <class T> static void read_value(const json& value, T& target) {
        if constexpr (Section<T>) {
            fields(target, Reader(value));
        } else {
            value.get_to(target);
        }
    }

    template <class T> static void read_value(const json& value, std::optional<T>& target) {
        read_value(value, target.emplace());
    }

    template <class T> static void read_value(const json& value, std::vector<T>& target) {
        target.clear();
        for (const json& element : value)
            read_value(element, target.emplace_back());
    }

    static void read_value(const json& value, std::filesystem::path& target) {
        target = value.get<std::string>();
    }

    // The variants, by their "type".
    static void read_value(const json& value, Shape& shape);
    static void read_value(const json& value, VelocityField& velocity);
    static void read_value(const json& value, InitialConditions& initial_conditions);

private:
    template <class Alternative, class Variant>
    static void read_alternative(const json& value, Variant& target) {
        Alternative alternative;
        read_value(value, alternative);
        target = std::move(alternative);
    }

    const json& object_;
};

void Reader::read_value(const json& value, Shape& shape) {
    if (value.at("type") == "sphere") return read_alternative<SphereShape>(value, shape);
    read_alternative<BoxShape>(value, shape);
}

void Reader::read_value(const json& value, VelocityField& velocity) {
    if (value.is_array()) return read_alternative<Vector3>(value, velocity);
    read_alternative<RadialVelocity>(value, velocity);
}

void Reader::read_value(const json& value, InitialConditions& initial_conditions) {
    const json& type = value.at("type");
    if (type == "drag") return read_alternative<DragInitialConditions>(value, initial_conditions);
    if (type == "file") return read_alternative<FileInitialConditions>(value, initial_conditions);
    read_alternative<RegionsInitialConditions>(value, initial_conditions);
}

// Writes a section's keys into a JSON object.
class Writer {
public:
    explicit Writer(json& object) : object_(object) {}

    template <class T> void operator()(const char* key, const T& value) const {
        object_[key] = write_value(value);
    }

    template <class T> void operator()(const char* key, const std::optional<T>& value) const {
        if (value) object_[key] = write_value(*value);
    }

    template <class T> static json write_value(const T& value) {
        if constexpr (Section<const T>) {
            json object = json::object();
            fields(value, Writer(object));
            return object;
        } else {
            return value;
        }
    }

    template <class T> static json write_value(const std::vector<T>& values) {
        json array = json::array();
        for (const T& value : values)
            array.push_back(write_value(value));
        return array;
    }

    static json write_value(const std::filesystem::path& path) { return path.string(); }

    // The variants, with their "type".
    static json write_value(const Shape& shape);
    static json write_value(const VelocityField& velocity);
    static json write_value(const InitialConditions& initial_conditions);

private:
    template <class T> static json tagged(const char* type, const T& alternative) {
        json object = write_value(alternative);
        object["type"] = type;
        return object;
    }

    json& object_;
};

json Writer::write_value(const Shape& shape) {
    if (const auto* sphere = std::get_if<SphereShape>(&shape)) return tagged("sphere", *sphere);
    return tagged("box", std::get<BoxShape>(shape));
}

json Writer::write_value(const VelocityField& velocity) {
    if (const auto* radial = std::get_if<RadialVelocity>(&velocity))
        return tagged("radial", *radial);
    return std::get<Vector3>(velocity);
}

json Writer::write_value(const InitialConditions& initial_conditions) {
    if (const auto* drag = std::get_if<DragInitialConditions>(&initial_conditions))
        return tagged("drag", *drag);
    if (const auto* from_file = std::get_if<FileInitialConditions>(&initial_conditions))
        return tagged("file", *from_file);
    return tagged("regions", std::get<RegionsInitialConditions>(initial_conditions));
}

} // namespace

void from_json(const json& object, Scene& scene) {
    Reader::read_value(object, scene);
}

void to_json(json& object, const Scene& scene) {
    object = Writer::write_value(scene);
    // An empty description is left out rather than written as "".
    if (scene.description.empty()) object.erase("description");
}

} // namespace remora
