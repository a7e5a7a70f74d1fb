#include "remora/ic/initial_conditions.hpp"

#include "remora/ic/drag_scene.hpp"
#include "remora/ic/regions.hpp"
#include "remora/io/initial_conditions_file.hpp"
#include "remora/spec/schema.hpp"
#include "remora/spec/units.hpp"

namespace remora {

Particles assemble_initial_conditions(const Scene& scene, nlohmann::json* report,
                                      bool show_progress) {
    if (const auto* file = std::get_if<FileInitialConditions>(&scene.initial_conditions)) {
        // A bad file is bad input, like a bad scene: the reader's message names the dataset.
        try {
            InitialConditionsReading reading;
            reading.internal_units = units::snapshot_units(scene.units);
            return read_initial_conditions(file->file, scene.box, reading);
        } catch (const std::runtime_error& error) {
            throw SpecError(scene.source + ": at /initial_conditions/file: " + error.what());
        }
    }
    if (std::holds_alternative<DragInitialConditions>(scene.initial_conditions)) {
        DragSceneReport made;
        Particles particles = assemble_drag_scene(scene, &made, show_progress);
        if (report) *report = to_json(made);
        return particles;
    }
    try {
        return generate_regions(std::get<RegionsInitialConditions>(scene.initial_conditions),
                                scene.box, scene.eos.gamma, scene.seed);
    } catch (const SpecError& error) {
        throw SpecError(scene.source + ": at " + error.what());
    }
}

} // namespace remora
