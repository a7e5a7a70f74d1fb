#pragma once
// Per-step measurements of a drag scene: the clump's centre of mass, its velocity relative to
// the hot gas's bulk velocity, the forcing force, the mean smoothing length of each phase, and
// the clump's own size (its half-mass and outermost radii about the centre of mass), which the
// solid-sphere reference of the convergence study needs (issue 21).
#include "remora/core/box.hpp"
#include "remora/core/particles.hpp"
#include "remora/spec/output_units.hpp"
#include "remora/spec/scene.hpp"

#include <filesystem>
#include <fstream>
#include <vector>

namespace remora::measure {

struct ClumpSample {
    double time = 0.0;
    Vector3 position{};          // centre of mass, in [0, L)
    Vector3 velocity{};          // of the clump's centre of mass
    Vector3 relative_velocity{}; // clump minus hot-gas bulk velocity
    double speed = 0.0;          // |relative_velocity|
    Vector3 forcing_force{};     // constant-velocity mode; zero when free
    double clump_mass = 0.0;
    double mean_h_clump = 0.0;
    double mean_h_hot = 0.0;
    double half_mass_radius = 0.0; // the median clump particle's distance from the centre
    double outer_radius = 0.0;     // the outermost clump particle's
    long remoras = 0;              // filled by RemoraTracker
};

// The half-mass and outermost radii of a clump of equal-mass particles, from their distances to
// its centre: the median distance (the element at size/2 in order) and the largest.
struct ClumpSize {
    double half_mass_radius = 0.0;
    double outer_radius = 0.0;
};
ClumpSize clump_size(std::vector<double> distances);

// Needs the phase field. The clump is compact, so its centre of mass is taken with minimum-
// image offsets from its first particle.
ClumpSample sample_clump(const Particles& particles, const Box& box, double time,
                         const Vector3& forcing_force);

// Writes samples as CSV (clump.csv beside series.csv), in the output units, each column named
// with its unit (time_gyr, x_mpc, speed_km_s, forcing_fx_dyn).
class ClumpSeriesWriter {
public:
    ClumpSeriesWriter(const std::filesystem::path& file, const OutputUnits& units);
    void write(const ClumpSample& sample);
    void close();

private:
    std::filesystem::path file_;
    OutputUnits units_;
    std::ofstream stream_;
};

} // namespace remora::measure
