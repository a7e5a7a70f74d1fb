#include "remora/measure/drag_summary.hpp"

#include "remora/measure/drag_fit.hpp"
#include "remora/measure/force_average.hpp"
#include "remora/sph/symmetrisation.hpp"

#include <algorithm>
#include <cmath>

namespace remora::measure {

namespace {

double mean_after(const std::vector<ClumpSample>& samples, double t_start,
                  double ClumpSample::*field) {
    double sum = 0.0;
    long count = 0;
    for (const auto& s : samples)
        if (s.time >= t_start) {
            sum += s.*field;
            ++count;
        }
    return count ? sum / static_cast<double>(count) : not_measured;
}

double symmetrised(Symmetrisation choice, double h_clump, double h_hot) {
    return with_symmetrisation(
        choice, [&](auto policy) { return decltype(policy)::smoothing_length(h_clump, h_hot); });
}

nlohmann::json fit_json(const SweptMassFit& fit) {
    auto number = [](double value) {
        return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
    };
    return {{"t_start", number(fit.t_start)},
            {"t_end", number(fit.t_end)},
            {"points", fit.points},
            {"v0", number(fit.v0)},
            {"t_half", number(fit.t_half)},
            {"r_eff", number(fit.r_eff)},
            {"residual_rms", number(fit.residual_rms)},
            {"lag1_autocorrelation", number(fit.lag1_autocorrelation)},
            {"physical", fit.physical},
            {"reason", fit.reason}};
}

} // namespace

nlohmann::json summarise_drag(const std::vector<ClumpSample>& samples, const Scene& scene,
                              double gas_density, double hot_sound_speed) {
    const double t_start = scene.measurement.transient;
    const double t_end = samples.back().time;
    const double clump_mass = samples.front().clump_mass;
    const double initial_speed = samples.front().speed;
    std::vector<double> time, speed, force;
    for (const auto& s : samples) {
        time.push_back(s.time);
        speed.push_back(s.speed);
        // The drag is the forcing's component along the motion.
        force.push_back(s.speed > 0.0 ? (s.forcing_force[0] * s.relative_velocity[0] +
                                         s.forcing_force[1] * s.relative_velocity[1] +
                                         s.forcing_force[2] * s.relative_velocity[2]) /
                                            s.speed
                                      : 0.0);
    }
    const double h_clump = mean_after(samples, t_start, &ClumpSample::mean_h_clump);
    const double h_hot = mean_after(samples, t_start, &ClumpSample::mean_h_hot);
    const double h_ij = symmetrised(scene.sph.symmetrisation, h_clump, h_hot);

    nlohmann::json record = {
        {"mode", scene.clump_mode == ClumpMode::free ? "free" : "constant_velocity"},
        {"mach", initial_speed / hot_sound_speed},
        {"initial_speed", initial_speed},
        {"gas_density", gas_density},
        {"clump_mass", clump_mass},
        {"h_clump", h_clump},
        {"h_hot", h_hot},
        {"h_ij", h_ij},
        {"clump_half_mass_radius", mean_after(samples, t_start, &ClumpSample::half_mass_radius)},
        {"clump_outer_radius", mean_after(samples, t_start, &ClumpSample::outer_radius)},
        {"symmetrisation", to_string(scene.sph.symmetrisation)}};

    double r_eff = not_measured;
    std::string estimator;
    if (scene.clump_mode == ClumpMode::constant_velocity) {
        const MeanWithError drag = time_average(time, force, t_start);
        r_eff = radius_from_drag(drag.mean, gas_density, initial_speed);
        estimator = "constant_velocity_force";
        record["force"] = {{"mean", drag.mean},
                           {"standard_error", drag.standard_error},
                           {"samples", drag.samples},
                           {"block_size", drag.block_size},
                           {"plateau_found", drag.plateau_found}};
    } else {
        // The nominal window ends at 1/1.3 of the data, so that a window 30% longer is still
        // inside the run.
        const double fit_end = t_start + (t_end - t_start) / 1.3;
        const WindowSensitivity fits = window_sensitivity(time, speed, t_start, fit_end, clump_mass,
                                                          gas_density, initial_speed);
        const double early = early_radius(time, speed, clump_mass, gas_density, t_start,
                                          scene.measurement.early_duration);
        std::vector<double> local;
        for (const auto& point :
             local_radius(time, speed, clump_mass, gas_density, scene.measurement.local_window))
            if (point.time >= t_start && std::isfinite(point.radius)) local.push_back(point.radius);
        std::sort(local.begin(), local.end());
        record["fit"] = fit_json(fits.nominal);
        record["fit_window_sensitivity"] = {{"shorter", fits.relative_change_shorter},
                                            {"longer", fits.relative_change_longer}};
        record["early_radius"] = std::isfinite(early) ? nlohmann::json(early) : nlohmann::json();
        record["local_radius_median"] =
            local.empty() ? nlohmann::json() : nlohmann::json(local[local.size() / 2]);
        if (fits.nominal.physical) {
            r_eff = fits.nominal.r_eff;
            estimator = "swept_mass_fit";
        } else {
            r_eff = early;
            estimator = "early_radius";
        }
    }
    record["estimator"] = estimator;
    const bool measured = std::isfinite(r_eff);
    record["r_eff"] = measured ? nlohmann::json(r_eff) : nlohmann::json();
    record["r_eff_over_h_clump"] = measured ? nlohmann::json(r_eff / h_clump) : nlohmann::json();
    record["r_eff_over_h_hot"] = measured ? nlohmann::json(r_eff / h_hot) : nlohmann::json();
    record["r_eff_over_h_ij"] = measured ? nlohmann::json(r_eff / h_ij) : nlohmann::json();
    return record;
}

} // namespace remora::measure
