"""How the numerical drag converges (issue 21), from the convergence campaigns' runs: each
cell's R_eff beside the clump's own size and the drag radius of a solid sphere of that size,
the fits R_eff = R_phys + A h_ij^p, the resolution at which R_eff comes within a factor of 2
of the sphere, the remora shell at each resolution, and the cost against N. Numbers only: the
prose is convergence_prose.py's. Units: Mpc, Gyr, seconds, as the result records.
"""
import json
import math
from dataclasses import dataclass

import numpy as np

from remora_study.loading import REGIMES, REPOSITORY
from remora_study.measurements import mean_and_scatter, power_law_exponent

CAMPAIGNS = ("convergence", "convergence_scatter")
SPHERE_DRAG_FILE = REPOSITORY / "study" / "sphere_drag.json"
# R_eff within this factor of the solid sphere's drag radius counts as converged enough
# (issue 21).
SPHERE_FACTOR = 2.0
# The exponents the fit's profile scans.
EXPONENTS = np.arange(0.2, 4.0001, 0.01)


def sphere_drag():
    """study/sphere_drag.json's regimes: C_D and its bounds, with their sources."""
    return json.loads(SPHERE_DRAG_FILE.read_text())["regimes"]


def sphere_drag_radius(radius, drag_coefficient):
    """The R_eff of a solid sphere of that radius: C_D pi R^2 rho V^2 / 2 = pi R_eff^2 rho V^2
    (Eqs. 8-10 take the whole swept column as drag, C_D = 2)."""
    return radius * math.sqrt(drag_coefficient / 2.0)


@dataclass
class ConvergenceCell:
    regime: str
    n_hot_factor: float
    clump_particles: int
    runs: list

    def _mean(self, value):
        return mean_and_scatter([value(run) for run in self.runs])

    @property
    def seeds(self):
        return len(self.runs)

    @property
    def r_eff(self):
        return self._mean(lambda run: run.drag["r_eff"])[0]

    @property
    def r_eff_scatter(self):
        return self._mean(lambda run: run.drag["r_eff"])[1]

    def mean_of(self, key):
        return self._mean(lambda run: run.drag[key])[0]

    @property
    def h_ij(self):
        return self.mean_of("h_ij")

    @property
    def half_mass_radius(self):
        return self.mean_of("clump_half_mass_radius")

    @property
    def outer_radius(self):
        return self.mean_of("clump_outer_radius")

    @property
    def h_min(self):
        """The h floor, which bounds h_ij from below (both phases' h are at least it)."""
        return self.runs[0].scene["sph"]["h_min"]

    @property
    def remoras(self):
        return self._mean(lambda run: run.drag["remoras"]["mean"])[0]

    @property
    def hot_particles(self):
        return self.runs[0].result["particles"] - self.clump_particles

    @property
    def particles(self):
        return self.runs[0].result["particles"]

    @property
    def wall_time_s(self):
        """The lowest seed's: the cost of one run."""
        return min(self.runs, key=lambda run: run.coordinates["seed"]).wall_time_s

    def sphere_radius(self, coefficient):
        """The solid sphere's drag radius, for the clump's outermost radius."""
        return sphere_drag_radius(self.outer_radius, coefficient)


def load_cells(database):
    """The convergence cells, every seed of each (the campaigns share their x1 runs)."""
    by_job = {}
    for campaign in CAMPAIGNS:
        for run in database.runs(campaign):
            by_job.setdefault(run.job_id, run)
    grouped = {}
    for run in by_job.values():
        c = run.coordinates
        if run.drag.get("r_eff") is None or run.drag.get("clump_outer_radius") is None:
            continue
        key = (c["mach"], float(c["n_hot_factor"]), int(c["clump_particles"]))
        grouped.setdefault(key, []).append(run)
    return [ConvergenceCell(regime, factor, count, runs)
            for (regime, factor, count), runs in sorted(grouped.items(), key=order)]


def order(item):
    (regime, factor, count), _ = item
    return list(REGIMES).index(regime), count, factor


def relative_scatter(cells):
    """Per (regime, clump count): the seed-to-seed scatter of R_eff over its mean, from the
    cells run with more than one seed (the x1 ones), to weigh the single-seed cells by."""
    scatter = {}
    for cell in cells:
        if cell.seeds > 1:
            scatter[(cell.regime, cell.clump_particles)] = cell.r_eff_scatter / cell.r_eff
    return scatter


@dataclass
class PowerFit:
    """R_eff = R_phys + A h_ij^p by weighted least squares, the exponent from the profile of
    chi^2 over p (its interval where chi^2, rescaled to a reduced chi^2 of 1 where the points
    scatter more than the seeds do, rises by 1 from its minimum)."""
    points: int
    r_phys: float
    r_phys_error: float
    amplitude: float
    exponent: float
    exponent_low: float
    exponent_high: float
    reduced_chi2: float

    @property
    def exponent_constrained(self):
        """False where the exponent's interval reaches both ends of the scan."""
        return not (self.exponent_low <= EXPONENTS[0] + 1e-9 and
                    self.exponent_high >= EXPONENTS[-1] - 1e-9)

    def at(self, h_ij):
        return self.r_phys + self.amplitude * h_ij ** self.exponent


def _linear_fit(h, r, sigma, p):
    design = np.column_stack([np.ones_like(h), h ** p]) / sigma[:, None]
    coefficients, *_ = np.linalg.lstsq(design, r / sigma, rcond=None)
    chi2 = float(np.sum((design @ coefficients - r / sigma) ** 2))
    covariance = np.linalg.inv(design.T @ design)
    return coefficients, chi2, covariance


def power_fit(cells, scatter):
    """The fit over cells, each weighted by the relative seed scatter of its regime and clump
    count (else the regime's mean one); None with fewer than four cells (three parameters) or
    no scatter measured in the regime."""
    if len(cells) < 4:
        return None
    regime_scatter = [v for k, v in scatter.items() if k[0] == cells[0].regime]
    if not regime_scatter:
        return None
    fallback = float(np.mean(regime_scatter))
    h = np.array([c.h_ij for c in cells])
    r = np.array([c.r_eff for c in cells])
    sigma = np.array([scatter.get((c.regime, c.clump_particles), fallback) * c.r_eff
                      for c in cells])
    profile = [(_linear_fit(h, r, sigma, p)[1], p) for p in EXPONENTS]
    chi2_min, best = min(profile)
    dof = len(cells) - 3
    reduced = chi2_min / dof if dof > 0 else math.nan
    scale = max(reduced, 1.0) if dof > 0 else 1.0
    inside = [p for chi2, p in profile if (chi2 - chi2_min) / scale <= 1.0]
    coefficients, _, covariance = _linear_fit(h, r, sigma, best)
    return PowerFit(len(cells), float(coefficients[0]),
                    float(math.sqrt(covariance[0, 0] * scale)), float(coefficients[1]),
                    float(best), float(min(inside)), float(max(inside)), reduced)


def crossing_h_ij(fit, target):
    """The h_ij at which the fit reaches target; None where it never does (R_phys above it)."""
    if fit is None or fit.amplitude <= 0 or fit.r_phys >= target:
        return None
    return ((target - fit.r_phys) / fit.amplitude) ** (1.0 / fit.exponent)


def cost_exponent(cells):
    """k in wall time ∝ N^k over the cells' first runs, with its standard error, and the
    costliest cell."""
    slope = (power_law_exponent([c.particles for c in cells], [c.wall_time_s for c in cells])
             if len(cells) >= 3 else (math.nan, math.nan))
    return slope, max(cells, key=lambda c: c.wall_time_s)


@dataclass
class Trend:
    """A quantity at the coarsest and the finest hot resolution of one clump count."""
    regime: str
    clump_particles: int
    coarse_factor: float
    fine_factor: float
    coarse: float
    fine: float

    @property
    def change(self):
        return self.fine / self.coarse - 1.0


def trends(cells, value):
    """Per (regime, clump count) with two hot resolutions or more: value's Trend."""
    found = {}
    for regime in REGIMES:
        for count in sorted({c.clump_particles for c in cells}):
            series = sorted((c for c in cells
                             if c.regime == regime and c.clump_particles == count),
                            key=lambda c: c.n_hot_factor)
            if len(series) >= 2:
                found[(regime, count)] = Trend(regime, count, series[0].n_hot_factor,
                                               series[-1].n_hot_factor, value(series[0]),
                                               value(series[-1]))
    return found


def excess(cells):
    """Per cell of Mach 1/3 with a Mach 2 twin: (R_eff/h_ij at Mach 1/3) / (at Mach 2)."""
    by_key = {(c.regime, c.n_hot_factor, c.clump_particles): c for c in cells}
    ratios = {}
    for (regime, factor, count), c in by_key.items():
        twin = by_key.get(("mach_2", factor, count))
        if regime == "mach_1/3" and twin is not None:
            ratios[(factor, count)] = (c.r_eff / c.h_ij) / (twin.r_eff / twin.h_ij)
    return ratios


def analyse(database):
    """Everything the section reports; None where the database has no convergence runs."""
    cells = load_cells(database)
    if not cells:
        return None
    drag = sphere_drag()
    scatter = relative_scatter(cells)
    fits, crossings = {}, {}
    for regime in REGIMES:
        in_regime = [c for c in cells if c.regime == regime]
        fits[regime] = power_fit(in_regime, scatter)
        for count in sorted({c.clump_particles for c in in_regime}):
            series = [c for c in in_regime if c.clump_particles == count]
            fit = power_fit(series, scatter)
            fits[(regime, count)] = fit
            # The best-resolved clump's sphere: the finest hot resolution's cell.
            finest = min(series, key=lambda c: c.h_ij)
            target = SPHERE_FACTOR * finest.sphere_radius(drag[regime]["value"])
            crossings[(regime, count)] = (target, fit is not None, crossing_h_ij(fit, target))
    (slope, slope_error), largest = cost_exponent(cells)
    series_cost = {}
    for regime in REGIMES:
        for count in sorted({c.clump_particles for c in cells}):
            series = [c for c in cells if c.regime == regime and c.clump_particles == count]
            if len(series) >= 3:
                series_cost[(regime, count)] = cost_exponent(series)[0]
    excesses = excess(cells)
    excess_trends = {}
    for count in sorted({key[1] for key in excesses}):
        factors = sorted(f for f, n in excesses if n == count)
        if len(factors) >= 2:
            excess_trends[count] = Trend("mach_1/3", count, factors[0], factors[-1],
                                         excesses[(factors[0], count)],
                                         excesses[(factors[-1], count)])
    return {"cells": cells,
            "over_h_ij": trends(cells, lambda c: c.r_eff / c.h_ij),
            "over_outer_radius": trends(cells, lambda c: c.r_eff / c.outer_radius),
            "outer_radius": trends(cells, lambda c: c.outer_radius),
            "remora_trends": trends(cells, lambda c: c.remoras),
            "excess": excesses, "excess_trends": excess_trends, "drag": drag, "scatter": scatter, "fits": fits,
            "crossings": crossings, "cost_exponent": slope, "cost_exponent_error": slope_error,
            "series_cost_exponents": series_cost,
            "largest": largest}


CSV_COLUMNS = ["regime", "mach", "n_hot_factor", "hot_particles", "clump_particles", "seeds",
               "r_eff_mpc", "r_eff_scatter_mpc", "h_ij_mpc", "h_hot_mpc", "h_clump_mpc",
               "clump_half_mass_radius_mpc", "clump_outer_radius_mpc", "r_eff_over_h_ij",
               "r_eff_over_r_clump", "sphere_drag_coefficient", "sphere_drag_radius_mpc",
               "sphere_drag_radius_low_mpc", "sphere_drag_radius_high_mpc",
               "r_eff_over_sphere_drag_radius", "within_factor_2", "remoras_mean",
               "particles", "wall_time_s"]


def csv_rows(data):
    """results/convergence.csv: one row per cell, each column with its unit."""
    rows = []
    for c in data["cells"]:
        reference = data["drag"][c.regime]
        sphere = c.sphere_radius(reference["value"])
        rows.append({
            "regime": c.regime, "mach": REGIMES[c.regime], "n_hot_factor": f"{c.n_hot_factor:g}",
            "hot_particles": c.hot_particles, "clump_particles": c.clump_particles,
            "seeds": c.seeds, "r_eff_mpc": f"{c.r_eff:.6g}",
            "r_eff_scatter_mpc": "" if math.isnan(c.r_eff_scatter) else f"{c.r_eff_scatter:.3g}",
            "h_ij_mpc": f"{c.h_ij:.6g}", "h_hot_mpc": f"{c.mean_of('h_hot'):.6g}",
            "h_clump_mpc": f"{c.mean_of('h_clump'):.6g}",
            "clump_half_mass_radius_mpc": f"{c.half_mass_radius:.6g}",
            "clump_outer_radius_mpc": f"{c.outer_radius:.6g}",
            "r_eff_over_h_ij": f"{c.r_eff / c.h_ij:.4g}",
            "r_eff_over_r_clump": f"{c.r_eff / c.outer_radius:.4g}",
            "sphere_drag_coefficient": reference["value"],
            "sphere_drag_radius_mpc": f"{sphere:.6g}",
            "sphere_drag_radius_low_mpc": f"{c.sphere_radius(reference['low']):.6g}",
            "sphere_drag_radius_high_mpc": f"{c.sphere_radius(reference['high']):.6g}",
            "r_eff_over_sphere_drag_radius": f"{c.r_eff / sphere:.4g}",
            "within_factor_2": int(c.r_eff <= SPHERE_FACTOR * sphere),
            "remoras_mean": f"{c.remoras:.3g}", "particles": c.particles,
            "wall_time_s": f"{c.wall_time_s:.1f}"})
    return rows
