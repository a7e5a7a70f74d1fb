#pragma once
// The resolved scene: every field of schemas/scene.schema.json with its default filled in.
// Defaults live here, in the member initialisers, and nowhere else; the schema's "default"
// keywords document them for users (tests/unit/test_scene_defaults.cpp checks that they agree).
// Each section's keys in the scene document are listed once, in scene_fields.hpp.
#include "remora/core/box.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace remora {

using Vector3 = std::array<double, 3>;

enum class UnitSystemName { code, astro };
enum class Symmetrisation { arithmetic, geometric, harmonic, kernel_average };
enum class DensityForm { gather, symmetric };
// The pressure force's kernel: the study's symmetrised W̄_ij (sph.symmetrisation), or the split
// form of GADGET-2 and SWIFT, P_i/rho_i^2 grad W(h_i) + P_j/rho_j^2 grad W(h_j).
enum class ForceForm { symmetrised, split };
// How h follows the particles: the study's rule, exactly N_SPH other particles within 2h (h is
// half the distance to the N_SPH-th nearest); the kernel-weighted count (4 pi / 3) (2h)^3
// sum_j W = N_SPH, its smooth form; or that count's mass-weighted form (4 pi / 3) (2h)^3 rho =
// N_SPH m_i (GADGET-2's), which agrees with it when the masses are equal.
enum class SmoothingLengthRule { neighbour_count, weighted_count, mass };
// What the pressure force is built on: the density and u (the study's), or the energy density
// q_i = sum_j m_j u_j W(r_ij, h_i) of pressure-energy SPH (Saitoh & Makino 2013; Hopkins 2013).
enum class Formulation { density_energy, pressure_energy };
enum class ConductionType { none, price2008 };
enum class DecouplingType { none, pearce1999 };

struct EosConfig {
    double gamma = 5.0 / 3.0;
};

// Artificial thermal conduction (Price 2008): du_i/dt += sum_j m_j alpha_u v_u (u_i - u_j) /
// rhō_ij dW̄_ij/dr with v_u = sqrt(|P_i - P_j| / rhō_ij).
struct ConductionConfig {
    ConductionType type = ConductionType::none;
    double alpha = 1.0;
};

// Phase decoupling (Pearce et al. 1999): a particle hotter than hot_temperature leaves
// neighbours colder than cold_temperature out of its density sum. Drag scenes only (kelvin).
struct DecouplingConfig {
    DecouplingType type = DecouplingType::none;
    double hot_temperature = 1e5;
    double cold_temperature = 1.2e4;
};

struct SphConfig {
    // N_SPH: the neighbours within 2h, a whole number under the study's neighbour_count rule.
    double neighbours = 58.0;
    double h_min = 0.0;        // floor on the smoothing length
    double h_tolerance = 1e-6; // relative tolerance on the neighbour count
    int h_max_iterations = 64;
    // Verlet-list skin: lists hold pairs within 2 h + 2 skin max(h, mean h) (ListReach) and
    // are kept while no pair within 2h can be missing (verlet_list.hpp). A cost setting only:
    // results change by the rounding of a different summation order.
    double neighbour_skin = 0.2;
    // The neighbour search's cell side in units of the mean h (times 1 + skin for a Verlet
    // list's wider reach). Each cell's candidates are gathered once for all its particles:
    // larger cells share that cost more widely, smaller ones scan fewer candidates. A cost
    // setting only, like the skin; `make bench` times the choices (results/bench.md).
    double cell_size = 1.5;
    DensityForm density_form = DensityForm::gather;
    Symmetrisation symmetrisation = Symmetrisation::arithmetic;
    ForceForm force_form = ForceForm::symmetrised;
    // Springel & Hernquist (2002) grad-h factors f_i on each pressure term: split form and
    // gather density only.
    bool grad_h = false;
    SmoothingLengthRule smoothing_length_rule = SmoothingLengthRule::neighbour_count;
    Formulation formulation = Formulation::density_energy;
    ConductionConfig conduction;
    DecouplingConfig decoupling;
};

// monaghan: Pi_ij of Eq. 6's viscosity with alpha, beta and eta^2 (the study's);
// signal_velocity: Pi_ij = -(alpha / 2) v_sig w_ij / rhō_ij, v_sig = c_i + c_j - 3 w_ij,
// w_ij = v_ij . r_ij / r_ij (Monaghan 1997).
enum class ViscosityType { monaghan, signal_velocity };
enum class AlphaEvolution { constant, cullen_dehnen };

// A time-dependent alpha in the style of Cullen & Dehnen (2010), alpha_max = viscosity.alpha:
// each particle's alpha jumps to alpha_loc = alpha_max (2h)^2 A / ((2h)^2 A + c^2), with
// A = max(-d(div v)/dt, 0) where div v < 0, and otherwise decays towards it on
// tau = h / (decay c), never below minimum.
struct AlphaEvolutionConfig {
    AlphaEvolution type = AlphaEvolution::constant;
    double minimum = 0.02;
    double decay = 0.2;
};

struct ViscosityConfig {
    ViscosityType type = ViscosityType::monaghan;
    AlphaEvolutionConfig alpha_evolution;
    double alpha = 1.0;
    double beta = 2.0;
    double eta2 = 0.01; // eta^2 in units of h_ij^2
    bool balsara = false;
};

// integrator.time_steps: one step for every particle, or hierarchical power-of-two steps in
// blocks (time_bins.hpp).
enum class TimeStepping { global, individual };

struct IntegratorConfig {
    std::optional<double> t_end;
    std::optional<long> max_steps;
    double courant = 0.3;
    double acceleration_factor = 0.3;
    double energy_factor = 0.3;
    double dt_min = 1e-12;
    TimeStepping time_stepping = TimeStepping::global;
    int max_bin = 12;       // the shortest step is the block's 2^-max_bin
    int neighbour_bins = 2; // Saitoh-Makino: steps at most 2^neighbour_bins times a neighbour's
};

struct BoxShape {
    Vector3 min{};
    Vector3 max{};
};
struct SphereShape {
    Vector3 centre{};
    double radius = 0.0;
};
using Shape = std::variant<BoxShape, SphereShape>;

struct RadialVelocity {
    Vector3 centre{};
    double speed = 0.0; // positive outwards
};
using VelocityField = std::variant<Vector3, RadialVelocity>;

enum class Arrangement { lattice, random };

struct Region {
    Shape shape;
    Arrangement arrangement = Arrangement::lattice;
    double density = 0.0;
    std::optional<double> pressure; // exactly one of pressure and internal_energy
    std::optional<double> internal_energy;
    VelocityField velocity = Vector3{0.0, 0.0, 0.0};
};

struct PointEnergy {
    double energy = 0.0;
    Vector3 centre{};
    double radius = 0.0;
};

struct RegionsInitialConditions {
    double particle_mass = 0.0;
    std::vector<Region> regions;
    std::optional<PointEnergy> point_energy;
};

// The study's scene (brief, "The scene"): a glass medium and a relaxed cold clump.
struct GlassConfig {
    std::uint64_t seed = 1;
    double density_scatter = 0.01; // relax until the rms density scatter falls below this
    long max_steps = 2000;
};

struct MediumConfig {
    std::optional<std::filesystem::path> file; // instead of the glass; see the schema
    long particles = 13000;
    double overdensity = 10.0; // rho / rho_crit
    double temperature = 1e7;
    GlassConfig glass;
};

// How the clump's gas is heated and cooled: relaxed at its temperature, then adiabatic in the
// run (isothermal, the default); adiabatic in both; or held at a floor in both
// (temperature_floor: gas below cooling_below is reset to the clump's temperature after each
// step, a stand-in for the radiative cooling of the study's code).
enum class ClumpPreparation { isothermal, adiabatic, temperature_floor };

// The clump's radial profile: compact, as the relaxation leaves it (the study's); or
// diffuse_core, that relaxed clump with its particles moved along their directions from the
// centre of mass so that the enclosed mass grows as that of a uniform sphere out to the same
// outermost radius (a spread core, no larger than the compact clump). Under the spline law such
// a core falls back in, so the run holds it with the Eq. 14 law (gravity.law repulsive), whose
// length gravity.repulsion_scale sets near the sphere's equilibrium.
enum class ClumpProfile { compact, diffuse_core };

struct ClumpConfig {
    std::optional<std::filesystem::path> file; // instead of making one; see the schema
    long particles = 100;
    double particle_mass = 1.7e9; // Msun in astro units
    double temperature = 1e4;
    double initial_radius = 0.075;   // the random sphere before relaxation
    Vector3 position{0.2, 1.0, 1.0}; // centre of mass after placement
    Vector3 velocity{500.0, 0.0, 0.0};
    std::uint64_t seed = 1;
    double relaxation_time = 3.0; // Gyr in isolation under self-gravity, with damping
    ClumpPreparation preparation = ClumpPreparation::isothermal;
    double cooling_below = 1e5; // K, temperature_floor only
    ClumpProfile profile = ClumpProfile::compact;
};

struct DragInitialConditions {
    MediumConfig medium;
    ClumpConfig clump;
    double mean_molecular_weight = 0.6;
};

struct FileInitialConditions {
    std::filesystem::path file; // resolved against the scene file's directory
};

using InitialConditions =
    std::variant<RegionsInitialConditions, FileInitialConditions, DragInitialConditions>;

enum class GravityType { none, clump, periodic };
enum class SofteningLaw { spline, repulsive };

// Gravity is a module the scene switches on: "none" costs nothing.
struct GravityConfig {
    GravityType type = GravityType::none;
    double softening = 0.075; // Plummer-equivalent epsilon
    SofteningLaw law = SofteningLaw::spline;
    double repulsion_a = 0.2; // Eq. 14 of the brief
    double repulsion_n = 2.0;
    // Eq. 14's length in units of softening, x = r / (repulsion_scale softening): 1 is the
    // study's law; a diffuse_core clump needs the smaller length that balances its sphere.
    double repulsion_scale = 1.0;
    int mesh = 64; // periodic: particle-mesh cells per side
};

enum class ClumpMode { free, constant_velocity };

// How a drag scene's result is measured (brief, "Measurements"). Times in the scene's units.
struct DragMeasurementConfig {
    double transient = 0.2;             // skipped at the start of every fit and average
    double early_duration = 0.5;        // the early-time radius R0 uses [transient, + this]
    double local_window = 0.5;          // sliding window of the model-free R(t)
    double remora_radius = 2.0;         // remoras are trapped within this x h_hot
    double remora_speed_fraction = 1.0; // and move with the clump to within this x V on average
};

// A shock tube measured against its exact solution at the end of the run
// (measure/shock_tube_errors.hpp): the initial discontinuity, the window compared, and the
// two states.
struct ShockTubeState {
    double density = 1.0;
    double pressure = 1.0;
};
struct ShockTubeConfig {
    double interface = 0.0;
    std::array<double, 2> window{};
    ShockTubeState left, right;
};

struct OutputConfig {
    std::vector<double> snapshot_times;
    bool final_snapshot = true;
};

struct Scene {
    // The file the scene was read from, for error messages; not part of the resolved spec.
    std::string source = "scene";
    std::string name;
    std::string description;
    UnitSystemName units = UnitSystemName::code;
    std::uint64_t seed = 1;
    Box box;
    EosConfig eos;
    SphConfig sph;
    ViscosityConfig viscosity;
    IntegratorConfig integrator;
    GravityConfig gravity;
    ClumpMode clump_mode = ClumpMode::free; // drag scenes only
    DragMeasurementConfig measurement;      // drag scenes only
    std::optional<ShockTubeConfig> shock_tube;
    bool collisionless_clump = false; // drag scenes: no hydro between clump and gas
    InitialConditions initial_conditions;
    OutputConfig output;
};

void from_json(const nlohmann::json& json, Scene& scene);
void to_json(nlohmann::json& json, const Scene& scene);

std::string to_string(Symmetrisation symmetrisation);
std::string to_string(SmoothingLengthRule rule);

} // namespace remora
