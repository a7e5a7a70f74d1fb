#include "remora/ic/export_initial_conditions.hpp"

#include "remora/ic/initial_conditions.hpp"
#include "remora/integrate/simulation.hpp"
#include "remora/io/snapshot.hpp"
#include "remora/spec/units.hpp"

#include <algorithm>
#include <numeric>

namespace remora {

std::size_t export_initial_conditions(const Scene& user_scene, const std::filesystem::path& file) {
    const std::string resolved = nlohmann::json(user_scene).dump();
    const Scene scene = units::to_internal_units(user_scene);
    const Simulation simulation(scene, assemble_initial_conditions(scene));
    // The solver keeps particles in cell order; the file gets them in id order, the order in
    // which a scene assembles them, so that a scene built from it numbers them the same.
    Particles particles = simulation.particles();
    const auto& ids = particles.ids();
    std::vector<std::uint32_t> order(particles.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return ids[a] < ids[b]; });
    ReorderScratch scratch;
    particles.reorder(order, scratch);
    SnapshotFields extra;
    if (particles.has(Field::phase))
        extra.emplace_back("Phase", &particles[Field::phase], SnapshotStorage::int32);
    write_snapshot(file, particles, scene.box, 0.0, units::snapshot_units(scene.units), resolved,
                   extra);
    return particles.size();
}

} // namespace remora
