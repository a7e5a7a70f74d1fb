#pragma once
// The memory a scene's run will take, estimated from the scene alone before anything is
// allocated, and the memory this process may still take (issue 18, defect 10): a scene that
// cannot fit is refused at once with both figures, instead of allocating until the kernel kills
// the process (exit 137, no message) or std::bad_alloc ends it many seconds later.
#include "remora/spec/scene.hpp"

#include <optional>
#include <string>

namespace remora {

// Bytes, and the particle count, as doubles: a scene may ask for more than any integer type
// holds (a particle mass of 1e-300), and an estimate needs three digits.
struct MemoryEstimate {
    double particles = 0.0; // in the run
    // The Particles fields fields_for(scene) enables and the ids, the integrator's state per
    // particle (half steps, time bins, reorder scratch), the measurements' per-particle arrays
    // and the snapshot writer's buffer.
    double particle_fields = 0.0;
    // The Verlet list (pairs within 2 (1 + skin) max(h_i, h_j)), the interacting pairs selected
    // from it, and the per-thread buffers both are built in.
    double neighbour_list = 0.0;
    double cells = 0.0;        // the cell grids: the neighbour search's, periodic gravity's
    double gravity_mesh = 0.0; // periodic gravity's two interlaced FFTW meshes
    // The peak of a preparation before the run (relaxing the glass or the clump), where it
    // exceeds the run's, and its name; 0 and empty otherwise.
    double preparation = 0.0;
    std::string preparation_name;

    double run() const { return particle_fields + neighbour_list + cells + gravity_mesh; }
    double total() const { return preparation > run() ? preparation : run(); }
};

// From the scene's counts and ratios only, so the scene may be in its own units or in internal
// units alike. Reads no more of a file than its particle count (the HDF5 extent of
// PartType0/Coordinates); an unreadable file counts no particles, for its reader to report.
MemoryEstimate estimate_memory(const Scene& scene);

// "41.2 GiB (particles 23.1 GiB, neighbour list 17.0 GiB, cells 1.1 GiB)", with the gravity mesh
// where there is one and the preparation where it sets the total.
std::string describe(const MemoryEstimate& estimate);

// Three significant digits in the largest binary unit below the value: "41.2 GiB", "96 B".
std::string format_bytes(double bytes);

struct MemoryLimit {
    double bytes = 0.0;
    std::string source; // which limit this is, for the refusal: "MemAvailable", "--memory-limit"
};

// The least of what this process may still take: MemAvailable (/proc/meminfo); the cgroup's
// limit less its usage (memory.max and memory.current, or cgroup v1's memory.limit_in_bytes and
// memory.usage_in_bytes), at every level of the hierarchy that sets one; RLIMIT_AS less the
// address space already mapped (ulimit -v; a campaign's memory_limit_mb sets it); and
// requested_bytes (--memory-limit), when given.
MemoryLimit memory_limit(std::optional<double> requested_bytes = std::nullopt);

// Throws SpecError when the estimate exceeds the limit: "SCENE needs an estimated E (parts) but L
// is available (source)".
void require_memory(const Scene& scene, const MemoryEstimate& estimate, const MemoryLimit& limit);

} // namespace remora
