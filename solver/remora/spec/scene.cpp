#include "remora/spec/scene.hpp"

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

// Reads json[key] into target when present; target keeps its default otherwise.
template <class T> void read(const json& object, const char* key, T& target) {
    if (object.contains(key)) object.at(key).get_to(target);
}

template <class T> void read(const json& object, const char* key, std::optional<T>& target) {
    if (object.contains(key)) target = object.at(key).get<T>();
}

template <class T> void write(json& object, const char* key, const std::optional<T>& value) {
    if (value) object[key] = *value;
}

void read_path(const json& object, const char* key, std::optional<std::filesystem::path>& target) {
    if (object.contains(key)) target = object.at(key).get<std::string>();
}

void write_path(json& object, const char* key, const std::optional<std::filesystem::path>& value) {
    if (value) object[key] = value->string();
}

Shape shape_from_json(const json& object) {
    if (object.at("type") == "sphere")
        return SphereShape{object.at("centre").get<Vector3>(), object.at("radius").get<double>()};
    return BoxShape{object.at("min").get<Vector3>(), object.at("max").get<Vector3>()};
}

json shape_to_json(const Shape& shape) {
    if (const auto* sphere = std::get_if<SphereShape>(&shape))
        return {{"type", "sphere"}, {"centre", sphere->centre}, {"radius", sphere->radius}};
    const auto& box = std::get<BoxShape>(shape);
    return {{"type", "box"}, {"min", box.min}, {"max", box.max}};
}

VelocityField velocity_from_json(const json& value) {
    if (value.is_array()) return value.get<Vector3>();
    return RadialVelocity{value.at("centre").get<Vector3>(), value.at("speed").get<double>()};
}

json velocity_to_json(const VelocityField& velocity) {
    if (const auto* radial = std::get_if<RadialVelocity>(&velocity))
        return {{"type", "radial"}, {"centre", radial->centre}, {"speed", radial->speed}};
    return std::get<Vector3>(velocity);
}

Region region_from_json(const json& object) {
    Region region;
    region.shape = shape_from_json(object.at("shape"));
    read(object, "arrangement", region.arrangement);
    read(object, "density", region.density);
    read(object, "pressure", region.pressure);
    read(object, "internal_energy", region.internal_energy);
    if (object.contains("velocity")) region.velocity = velocity_from_json(object.at("velocity"));
    return region;
}

json region_to_json(const Region& region) {
    json object = {{"shape", shape_to_json(region.shape)},
                   {"arrangement", region.arrangement},
                   {"density", region.density},
                   {"velocity", velocity_to_json(region.velocity)}};
    write(object, "pressure", region.pressure);
    write(object, "internal_energy", region.internal_energy);
    return object;
}

const json& section(const json& object, const char* key);

DragInitialConditions drag_from_json(const json& object) {
    DragInitialConditions drag;
    read(object, "mean_molecular_weight", drag.mean_molecular_weight);
    const json& medium = section(object, "medium");
    read_path(medium, "file", drag.medium.file);
    read(medium, "particles", drag.medium.particles);
    read(medium, "overdensity", drag.medium.overdensity);
    read(medium, "temperature", drag.medium.temperature);
    const json& glass = section(medium, "glass");
    read(glass, "seed", drag.medium.glass.seed);
    read(glass, "density_scatter", drag.medium.glass.density_scatter);
    read(glass, "max_steps", drag.medium.glass.max_steps);
    const json& clump = section(object, "clump");
    read_path(clump, "file", drag.clump.file);
    read(clump, "particles", drag.clump.particles);
    read(clump, "particle_mass", drag.clump.particle_mass);
    read(clump, "temperature", drag.clump.temperature);
    read(clump, "initial_radius", drag.clump.initial_radius);
    read(clump, "position", drag.clump.position);
    read(clump, "velocity", drag.clump.velocity);
    read(clump, "seed", drag.clump.seed);
    read(clump, "relaxation_time", drag.clump.relaxation_time);
    read(clump, "preparation", drag.clump.preparation);
    read(clump, "cooling_below", drag.clump.cooling_below);
    read(clump, "profile", drag.clump.profile);
    return drag;
}

json drag_to_json(const DragInitialConditions& drag) {
    const GlassConfig& glass = drag.medium.glass;
    const ClumpConfig& clump = drag.clump;
    json object = {{"type", "drag"},
                   {"mean_molecular_weight", drag.mean_molecular_weight},
                   {"medium",
                    {{"particles", drag.medium.particles},
                     {"overdensity", drag.medium.overdensity},
                     {"temperature", drag.medium.temperature},
                     {"glass",
                      {{"seed", glass.seed},
                       {"density_scatter", glass.density_scatter},
                       {"max_steps", glass.max_steps}}}}},
                   {"clump",
                    {{"particles", clump.particles},
                     {"particle_mass", clump.particle_mass},
                     {"temperature", clump.temperature},
                     {"initial_radius", clump.initial_radius},
                     {"position", clump.position},
                     {"velocity", clump.velocity},
                     {"seed", clump.seed},
                     {"relaxation_time", clump.relaxation_time},
                     {"preparation", clump.preparation},
                     {"cooling_below", clump.cooling_below},
                     {"profile", clump.profile}}}};
    write_path(object["medium"], "file", drag.medium.file);
    write_path(object["clump"], "file", clump.file);
    return object;
}

InitialConditions initial_conditions_from_json(const json& object) {
    if (object.at("type") == "drag") return drag_from_json(object);
    if (object.at("type") == "file")
        return FileInitialConditions{object.at("file").get<std::string>()};
    RegionsInitialConditions regions;
    read(object, "particle_mass", regions.particle_mass);
    for (const auto& region : object.at("regions"))
        regions.regions.push_back(region_from_json(region));
    if (object.contains("point_energy")) {
        const json& point = object.at("point_energy");
        regions.point_energy =
            PointEnergy{point.at("energy").get<double>(), point.at("centre").get<Vector3>(),
                        point.at("radius").get<double>()};
    }
    return regions;
}

json initial_conditions_to_json(const InitialConditions& initial_conditions) {
    if (const auto* drag = std::get_if<DragInitialConditions>(&initial_conditions))
        return drag_to_json(*drag);
    if (const auto* file = std::get_if<FileInitialConditions>(&initial_conditions))
        return {{"type", "file"}, {"file", file->file.string()}};
    const auto& regions = std::get<RegionsInitialConditions>(initial_conditions);
    json object = {
        {"type", "regions"}, {"particle_mass", regions.particle_mass}, {"regions", json::array()}};
    for (const auto& region : regions.regions)
        object["regions"].push_back(region_to_json(region));
    if (regions.point_energy)
        object["point_energy"] = {{"energy", regions.point_energy->energy},
                                  {"centre", regions.point_energy->centre},
                                  {"radius", regions.point_energy->radius}};
    return object;
}

const json& section(const json& object, const char* key) {
    static const json empty = json::object();
    return object.contains(key) ? object.at(key) : empty;
}

} // namespace

void from_json(const json& object, Scene& scene) {
    read(object, "name", scene.name);
    read(object, "description", scene.description);
    read(object, "units", scene.units);
    read(object, "seed", scene.seed);

    const json& box = section(object, "box");
    read(box, "size", scene.box.size);
    read(box, "periodic", scene.box.periodic);

    read(section(object, "eos"), "gamma", scene.eos.gamma);

    const json& sph = section(object, "sph");
    read(sph, "neighbours", scene.sph.neighbours);
    read(sph, "h_min", scene.sph.h_min);
    read(sph, "h_tolerance", scene.sph.h_tolerance);
    read(sph, "h_max_iterations", scene.sph.h_max_iterations);
    read(sph, "neighbour_skin", scene.sph.neighbour_skin);
    read(sph, "density_form", scene.sph.density_form);
    read(sph, "symmetrisation", scene.sph.symmetrisation);
    read(sph, "force_form", scene.sph.force_form);
    read(sph, "grad_h", scene.sph.grad_h);
    read(sph, "smoothing_length_rule", scene.sph.smoothing_length_rule);
    read(sph, "formulation", scene.sph.formulation);
    const json& conduction = section(sph, "conduction");
    read(conduction, "type", scene.sph.conduction.type);
    read(conduction, "alpha", scene.sph.conduction.alpha);
    const json& decoupling = section(sph, "decoupling");
    read(decoupling, "type", scene.sph.decoupling.type);
    read(decoupling, "hot_temperature", scene.sph.decoupling.hot_temperature);
    read(decoupling, "cold_temperature", scene.sph.decoupling.cold_temperature);

    const json& viscosity = section(object, "viscosity");
    read(viscosity, "type", scene.viscosity.type);
    const json& alpha_evolution = section(viscosity, "alpha_evolution");
    read(alpha_evolution, "type", scene.viscosity.alpha_evolution.type);
    read(alpha_evolution, "minimum", scene.viscosity.alpha_evolution.minimum);
    read(alpha_evolution, "decay", scene.viscosity.alpha_evolution.decay);
    read(viscosity, "alpha", scene.viscosity.alpha);
    read(viscosity, "beta", scene.viscosity.beta);
    read(viscosity, "eta2", scene.viscosity.eta2);
    read(viscosity, "balsara", scene.viscosity.balsara);

    const json& integrator = section(object, "integrator");
    read(integrator, "t_end", scene.integrator.t_end);
    read(integrator, "max_steps", scene.integrator.max_steps);
    read(integrator, "courant", scene.integrator.courant);
    read(integrator, "acceleration_factor", scene.integrator.acceleration_factor);
    read(integrator, "energy_factor", scene.integrator.energy_factor);
    read(integrator, "dt_min", scene.integrator.dt_min);
    if (integrator.contains("time_steps")) {
        const json& steps = integrator.at("time_steps");
        read(steps, "type", scene.integrator.time_stepping);
        read(steps, "max_bin", scene.integrator.max_bin);
        read(steps, "neighbour_bins", scene.integrator.neighbour_bins);
    }

    const json& gravity = section(object, "gravity");
    read(gravity, "type", scene.gravity.type);
    read(gravity, "softening", scene.gravity.softening);
    read(gravity, "law", scene.gravity.law);
    read(gravity, "repulsion_a", scene.gravity.repulsion_a);
    read(gravity, "repulsion_n", scene.gravity.repulsion_n);
    read(gravity, "repulsion_scale", scene.gravity.repulsion_scale);
    read(gravity, "mesh", scene.gravity.mesh);
    read(object, "clump_mode", scene.clump_mode);
    read(object, "collisionless_clump", scene.collisionless_clump);
    const json& measurement = section(object, "measurement");
    read(measurement, "transient", scene.measurement.transient);
    read(measurement, "early_duration", scene.measurement.early_duration);
    read(measurement, "local_window", scene.measurement.local_window);
    read(measurement, "remora_radius", scene.measurement.remora_radius);
    read(measurement, "remora_speed_fraction", scene.measurement.remora_speed_fraction);
    if (measurement.contains("shock_tube")) {
        const json& tube = measurement.at("shock_tube");
        ShockTubeConfig config;
        read(tube, "interface", config.interface);
        read(tube, "window", config.window);
        for (auto [side, state] : {std::pair{"left", &config.left}, {"right", &config.right}}) {
            read(tube.at(side), "density", state->density);
            read(tube.at(side), "pressure", state->pressure);
        }
        scene.shock_tube = config;
    }

    scene.initial_conditions = initial_conditions_from_json(object.at("initial_conditions"));

    const json& output = section(object, "output");
    read(output, "snapshot_times", scene.output.snapshot_times);
    read(output, "final_snapshot", scene.output.final_snapshot);
}

void to_json(json& object, const Scene& scene) {
    object = json::object();
    object["name"] = scene.name;
    if (!scene.description.empty()) object["description"] = scene.description;
    object["units"] = scene.units;
    object["seed"] = scene.seed;
    object["box"] = {{"size", scene.box.size}, {"periodic", scene.box.periodic}};
    object["eos"] = {{"gamma", scene.eos.gamma}};
    object["sph"] = {{"neighbours", scene.sph.neighbours},
                     {"h_min", scene.sph.h_min},
                     {"h_tolerance", scene.sph.h_tolerance},
                     {"h_max_iterations", scene.sph.h_max_iterations},
                     {"neighbour_skin", scene.sph.neighbour_skin},
                     {"density_form", scene.sph.density_form},
                     {"symmetrisation", scene.sph.symmetrisation},
                     {"force_form", scene.sph.force_form},
                     {"grad_h", scene.sph.grad_h},
                     {"smoothing_length_rule", scene.sph.smoothing_length_rule},
                     {"formulation", scene.sph.formulation},
                     {"conduction",
                      {{"type", scene.sph.conduction.type}, {"alpha", scene.sph.conduction.alpha}}},
                     {"decoupling",
                      {{"type", scene.sph.decoupling.type},
                       {"hot_temperature", scene.sph.decoupling.hot_temperature},
                       {"cold_temperature", scene.sph.decoupling.cold_temperature}}}};
    const AlphaEvolutionConfig& alpha_evolution = scene.viscosity.alpha_evolution;
    object["viscosity"] = {{"type", scene.viscosity.type},
                           {"alpha_evolution",
                            {{"type", alpha_evolution.type},
                             {"minimum", alpha_evolution.minimum},
                             {"decay", alpha_evolution.decay}}},
                           {"alpha", scene.viscosity.alpha},
                           {"beta", scene.viscosity.beta},
                           {"eta2", scene.viscosity.eta2},
                           {"balsara", scene.viscosity.balsara}};
    json integrator = {{"courant", scene.integrator.courant},
                       {"acceleration_factor", scene.integrator.acceleration_factor},
                       {"energy_factor", scene.integrator.energy_factor},
                       {"dt_min", scene.integrator.dt_min}};
    write(integrator, "t_end", scene.integrator.t_end);
    write(integrator, "max_steps", scene.integrator.max_steps);
    integrator["time_steps"] = {{"type", scene.integrator.time_stepping},
                                {"max_bin", scene.integrator.max_bin},
                                {"neighbour_bins", scene.integrator.neighbour_bins}};
    object["integrator"] = integrator;
    object["gravity"] = {{"type", scene.gravity.type},
                         {"softening", scene.gravity.softening},
                         {"law", scene.gravity.law},
                         {"repulsion_a", scene.gravity.repulsion_a},
                         {"repulsion_n", scene.gravity.repulsion_n},
                         {"repulsion_scale", scene.gravity.repulsion_scale},
                         {"mesh", scene.gravity.mesh}};
    object["clump_mode"] = scene.clump_mode;
    object["collisionless_clump"] = scene.collisionless_clump;
    object["measurement"] = {{"transient", scene.measurement.transient},
                             {"early_duration", scene.measurement.early_duration},
                             {"local_window", scene.measurement.local_window},
                             {"remora_radius", scene.measurement.remora_radius},
                             {"remora_speed_fraction", scene.measurement.remora_speed_fraction}};
    if (const auto& tube = scene.shock_tube)
        object["measurement"]["shock_tube"] = {
            {"interface", tube->interface},
            {"window", tube->window},
            {"left", {{"density", tube->left.density}, {"pressure", tube->left.pressure}}},
            {"right", {{"density", tube->right.density}, {"pressure", tube->right.pressure}}}};
    object["initial_conditions"] = initial_conditions_to_json(scene.initial_conditions);
    object["output"] = {{"snapshot_times", scene.output.snapshot_times},
                        {"final_snapshot", scene.output.final_snapshot}};
}

} // namespace remora
