#pragma once
// The cold clump (brief, "The scene"): particles at random in a sphere, at rest, relaxed in
// isolation under softened self-gravity at fixed temperature with damping.
//
// A diffuse_core clump (clump.profile) is that relaxed clump, made under the spline law
// whatever the run's law, with its core spread: each particle moves along its direction from
// the centre of mass to the radius at which a uniform sphere of the same outermost radius
// encloses its rank's mass. The outer radius is the compact clump's, so the clump is no larger
// (the study's Eq. 14 clump, relaxed under that law at the softening's length, ends with more
// than twice the compact half-mass radius) and only its core is flatter. Its record gives how
// near the run's Eq. 14 law, at gravity.repulsion_scale, holds that sphere in balance.
#include "remora/core/particles.hpp"
#include "remora/spec/scene.hpp"

#include <optional>

namespace remora {

struct DiffuseCoreReport {
    double compact_half_mass_radius = 0.0; // of the relaxed clump, before its core was spread
    // sum_pairs r_ij . F_ij over sum_pairs |r_ij . F_ij| for the run's Eq. 14 law: 0 in
    // balance, > 0 when the pairs push the sphere apart, < 0 when they pull it in. The clump's
    // thermal pressure (a few percent of the gravitational terms at 1e4 K) is left out.
    double virial_ratio = 0.0;
    // The gravity.repulsion_scale at which that sum vanishes; none where Eq. 14's a and n give
    // no repulsion to balance.
    std::optional<double> equilibrium_repulsion_scale;
};

struct ClumpReport {
    double radius = 0.0; // of the outermost particle, about the centre of mass
    double half_mass_radius = 0.0;
    double central_density = 0.0; // the largest SPH density
    double mean_smoothing_length = 0.0;
    long steps = 0;
    std::optional<DiffuseCoreReport> diffuse_core; // diffuse_core clumps only
};

struct RelaxedClump {
    Particles particles; // centre of mass at the origin, at rest
    ClumpReport report;
};

// The clump alone in open space, under self-gravity, with the scene's SPH scheme: the scene it
// relaxes under, also what the memory estimate sizes the relaxation by.
Scene clump_relaxation_scene(const Scene& scene, const ClumpConfig& clump);

// scene gives the SPH scheme, gamma and the softening; it and clump are in internal units.
// With show_progress, a line on stderr every few seconds gives the relaxation's step and time
// against clump.relaxation_time.
RelaxedClump make_clump(const Scene& scene, const ClumpConfig& clump, double mean_molecular_weight,
                        bool show_progress = false);

} // namespace remora
