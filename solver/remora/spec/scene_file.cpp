#include "remora/spec/scene_file.hpp"

#include "remora/spec/schema.hpp"

namespace remora {

namespace {

[[noreturn]] void reject(const std::string& source, const std::string& pointer,
                         const std::string& reason) {
    throw SpecError(source + ": at " + pointer + ": " + reason);
}

void check_region_inside_box(const Region& region, const Box& box, const std::string& source,
                             const std::string& pointer) {
    const auto* shape = std::get_if<BoxShape>(&region.shape);
    if (!shape) return;
    for (int axis = 0; axis < 3; ++axis) {
        if (shape->min[axis] >= shape->max[axis])
            reject(source, pointer + "/shape", "min must be below max on every axis");
        if (box.periodic && (shape->min[axis] < 0.0 || shape->max[axis] > box.size[axis]))
            reject(source, pointer + "/shape", "the region must lie inside the periodic box");
    }
}

} // namespace

void check_scene(const Scene& scene, const std::string& source) {
    if (scene.integrator.t_end)
        for (std::size_t i = 0; i < scene.output.snapshot_times.size(); ++i)
            if (scene.output.snapshot_times[i] > *scene.integrator.t_end)
                reject(source, "/output/snapshot_times/" + std::to_string(i),
                       "snapshot time lies after integrator.t_end");
    // Individual steps kick each particle when its own step ends: the constant-velocity
    // forcing needs the whole clump kicked together, and the PM mesh would be recomputed
    // for all particles at every sub-step.
    if (scene.integrator.time_stepping == TimeStepping::individual) {
        if (scene.clump_mode == ClumpMode::constant_velocity)
            reject(source, "/integrator/time_steps",
                   "individual time steps need clump_mode free (the constant-velocity forcing "
                   "kicks the whole clump at once)");
        if (scene.gravity.type == GravityType::periodic)
            reject(source, "/integrator/time_steps",
                   "individual time steps need gravity type none or clump, not periodic");
    }
    if (const auto* regions = std::get_if<RegionsInitialConditions>(&scene.initial_conditions))
        for (std::size_t i = 0; i < regions->regions.size(); ++i)
            check_region_inside_box(regions->regions[i], scene.box, source,
                                    "/initial_conditions/regions/" + std::to_string(i));
}

Scene load_scene(const std::filesystem::path& file) {
    const nlohmann::json document = read_json_file(file, "scene");
    require_valid(document, "scene", file.string());
    Scene scene = document.get<Scene>();
    scene.source = file.string();
    // Files the scene names are relative to the scene file's directory.
    const std::filesystem::path directory = std::filesystem::absolute(file).parent_path();
    auto resolve = [&](std::filesystem::path& named) {
        if (named.is_relative()) named = directory / named;
    };
    if (auto* from_file = std::get_if<FileInitialConditions>(&scene.initial_conditions))
        resolve(from_file->file);
    if (auto* drag = std::get_if<DragInitialConditions>(&scene.initial_conditions)) {
        if (drag->medium.file) resolve(*drag->medium.file);
        if (drag->clump.file) resolve(*drag->clump.file);
    }
    check_scene(scene, file.string());
    return scene;
}

} // namespace remora
