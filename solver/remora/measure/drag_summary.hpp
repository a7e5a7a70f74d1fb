#pragma once
// The drag result of a run (brief, "Measurements"), from its clump time series: R_eff by the
// documented estimator, with the columns of Tables 2 and 3 (R_eff / h_clump, / h_hot, / h_ij).
//
// Estimators. Free runs: the Eq. 8 fit of 1/V^2 over [transient, transient + (t_end -
// transient) / 1.3] (so that the +30% window of the sensitivity test fits) when it is physical;
// otherwise the early-time radius R0 over [transient, transient + early_duration], and the
// record says so and why. Constant-velocity runs: R_eff = sqrt(F / (pi rho V^2)) from the mean
// forcing force after the transient. h_clump and h_hot are time means over the same window;
// h_ij combines them under the run's symmetrisation (kernel averaging: the arithmetic mean,
// which its viscosity uses). The clump's half-mass and outermost radii are time means over the
// same window.
#include "remora/measure/clump_tracker.hpp"
#include "remora/spec/scene.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace remora::measure {

// scene in internal units; gas_density and hot_sound_speed internal. The record is in internal
// units too: express_in_output_units (spec/output_units.hpp) converts the whole result once.
nlohmann::json summarise_drag(const std::vector<ClumpSample>& samples, const Scene& scene,
                              double gas_density, double hot_sound_speed);

} // namespace remora::measure
