"""The Markdown of "How the numerical drag converges" (issue 21), filled from
convergence_analysis.py's data into a markdown.Document. Its figure is drawn by
convergence_figure.py; here it is only linked. No number is computed here beyond the ratios
a table shows.
"""
import math

from remora_study.convergence_analysis import SPHERE_FACTOR, sphere_drag_radius
from remora_study.loading import REGIMES
from remora_study.markdown import g, pm, table

FIGURE = "convergence_plane.png"
AXES_FIGURE = "convergence_axes.png"
CSV = "results/convergence.csv"


def kpc(value):
    return g(1000.0 * value, 3)


def introduction(document, data):
    cells = data["cells"]
    counts = sorted({c.clump_particles for c in cells})
    factors = sorted({c.n_hot_factor for c in cells})
    document.add("## How the numerical drag converges\n")
    document.add(
        "Beyond the study: the drag of the same clump as the hot medium and the clump are both "
        "resolved better. Campaign `convergence.json`: the three regimes, free deceleration to "
        "1.5 Gyr, the study's scheme and h rule, over the hot medium's particle number density "
        "(Table 2's n_hot_factor, at fixed mass density) and the clump's particle count (the "
        "`clump_particles` preset). The seed scatter comes from `convergence_scatter.json`: "
        "the x1 cells over three seeds. Every number below is in "
        f"`{CSV}`, one row per cell, written with this section by `make report`.\n")
    document.add(
        "**The clump-resolution law.** The same clump mass and the same starting sphere in N "
        "particles: the particle mass as 1/N, h_min and the softening as N^(-1/3), the mean "
        "spacing of N particles in that sphere. Each clump particle then has as many others "
        "within its floor and within its softening as the study's 100-particle clump has: the "
        "clump is the same object sampled more finely, and the discretisation's lengths shrink "
        "with its spacing, as a resolution study keeps them. What that does to the relaxed "
        "clump's size is measured, not assumed: the half-mass and outermost radii below are "
        "time means over each run after the transient.\n")
    document.add(
        f"Ran here (2 cores): {len(cells)} cells, hot x{', x'.join(g(f) for f in factors)}, "
        f"clump {', '.join(str(n) for n in counts)} particles. "
        + ("The 6 400-particle cells are marked `slurm_only` in the spec and did not run here: "
           "that clump collapses inside one smoothing length of itself, so every clump "
           "particle is a neighbour of every other (6 400² pairs a step, against 800² for the "
           "800-particle clump); `campaign run convergence.json --backend slurm` runs them.\n"
           if 6400 not in counts else "\n"))


def significant(data, trend):
    """Whether a trend's change exceeds twice the seed scatter of a difference of two cells
    (√2 times the relative seed scatter of its regime and clump count)."""
    scatter = data["scatter"].get((trend.regime, trend.clump_particles))
    if scatter is None or math.isnan(scatter):
        return None
    return abs(trend.change) > 2.0 * math.sqrt(2.0) * scatter


def direction(data, trend):
    verdict = significant(data, trend)
    if verdict is None:
        return "changes (no seed scatter to judge it by)"
    if not verdict:
        return "stays within the seed scatter"
    return "falls" if trend.change < 0 else "rises"


def fit_verdict(fit):
    zero = abs(fit.r_phys) <= 2.0 * fit.r_phys_error
    exponent = (f"p = {g(fit.exponent)} ({g(fit.exponent_low)}–{g(fit.exponent_high)})"
                if fit.exponent_constrained else "p unconstrained")
    return f"{'consistent with zero' if zero else 'above zero'}, {exponent}"


def trend_text(trend, digits=3):
    return (f"{g(trend.coarse, digits)} at x{g(trend.coarse_factor)} → {g(trend.fine, digits)} "
            f"at x{g(trend.fine_factor)}")


def summary(document, data):
    document.add("### In short\n")
    lines = []
    for regime in REGIMES:
        parts = []
        for (r, count), trend in data["over_h_ij"].items():
            if r != regime:
                continue
            outer = data["over_outer_radius"][(r, count)]
            radius = data["outer_radius"][(r, count)]
            parts.append(
                f"{count}-particle clump: R_eff/h_ij {trend_text(trend)} "
                f"({direction(data, trend)}); R_eff/R_out {trend_text(outer)}, the clump's "
                f"R_out {kpc(radius.coarse)} → {kpc(radius.fine)} kpc")
            fit = data["fits"].get((r, count))
            if fit is not None:
                parts.append(f"its fit R_phys = {kpc(fit.r_phys)} ± {kpc(fit.r_phys_error)} kpc "
                             f"({fit_verdict(fit)})")
        fit = data["fits"].get(regime)
        if fit is not None:
            one_law = fit.reduced_chi2 <= 2.0
            parts.append(
                f"one law in h_ij over both clump counts {'fits' if one_law else 'does not fit'}"
                f" (χ²/dof = {g(fit.reduced_chi2, 2)}): R_eff depends on the clump's resolution"
                f" {'only through' if one_law else 'beyond'} h_ij")
        if parts:
            lines.append(f"- **Mach {REGIMES[regime]}.** " + "; ".join(parts) + ".")
    for count, trend in data["excess_trends"].items():
        lines.append(
            f"- **The subsonic excess** (Mach 1/3's R_eff/h_ij over Mach 2's), "
            f"{count}-particle clump: {trend_text(trend)}: it "
            + ("shrinks" if trend.change < -0.1 else "grows" if trend.change > 0.1 else
               "persists (within 10%)") + " as h_ij falls.")
    for (regime, count), trend in data["remora_trends"].items():
        if regime == "mach_1/3":
            lines.append(f"- **The remora shell** at Mach 1/3, {count}-particle clump: "
                         f"{trend_text(trend, 2)} trapped hot particles.")
    document.add("\n".join(lines) + "\n")


def reference(document, data):
    document.add("### The physical reference: a solid sphere of the clump's size\n")
    document.add(
        "A solid sphere of radius R feels F = C_D π R² ρ V²/2; the swept-mass model's R_eff "
        "(F = π R_eff² ρ V², Eqs. 8–10) of that sphere is R_D = R √(C_D/2). R is the clump's "
        "outermost radius (its geometric cross-section); its half-mass radius is listed beside "
        f"it. \"Converged enough\" is R_eff ≤ {g(SPHERE_FACTOR)} R_D.\n")
    rows = []
    for regime, entry in data["drag"].items():
        rows.append([REGIMES[regime], g(entry["mach"]), g(entry["value"]),
                     f"{g(entry['low'])}–{g(entry['high'])}", entry["applies"],
                     entry["source"]])
    document.add(table(["Mach", "M", "C_D", "range", "which reference, and why", "source"],
                       rows))
    document.add(
        "The measurements are of air (γ = 1.4) at a fixed Mach number; the study's gas has "
        "γ = 5/3, and a free clump slows through the run (Mach 1 into the transonic rise), "
        "so the range, not the value, is the reference's uncertainty.\n")


def cells_table(document, data):
    document.add("### Each cell\n")
    document.add(
        "R_eff by the study's estimator (mean ± seed scatter where there are seeds), h_ij the "
        "run's symmetrised smoothing length, r_½ and R_out the clump's half-mass and outermost "
        "radii, R_D the solid sphere's drag radius for R_out and the value of C_D, remoras the "
        "time-mean count of hot particles trapped within 2 h_hot (the remora shell).\n")
    rows = []
    for c in data["cells"]:
        coefficient = data["drag"][c.regime]["value"]
        sphere = c.sphere_radius(coefficient)
        rows.append([REGIMES[c.regime], f"x{g(c.n_hot_factor)}", c.clump_particles,
                     pm(1000.0 * c.r_eff, 1000.0 * c.r_eff_scatter), kpc(c.h_ij),
                     kpc(c.half_mass_radius), kpc(c.outer_radius), g(c.r_eff / c.h_ij),
                     g(c.r_eff / c.outer_radius), kpc(sphere), g(c.r_eff / sphere),
                     g(c.r_eff / sphere_drag_radius(c.half_mass_radius, coefficient)),
                     g(c.remoras, 2)])
    document.add(table(["Mach", "hot", "N_clump", "R_eff (kpc)", "h_ij (kpc)", "r_½ (kpc)",
                        "R_out (kpc)", "R_eff/h_ij", "R_eff/R_out", "R_D (kpc)", "R_eff/R_D",
                        "R_eff/R_D(r_½)", "remoras"], rows))
    document.add(
        "R_out is the outermost clump particle's distance: where the hot gas strips particles "
        "from the clump, it is theirs and can far exceed the clump's body (R_out many times "
        "r_½ in the table), so R_D(r_½), the sphere of the half-mass radius, is given beside "
        "it as the body's own reference.\n")


def fit_row(label, fit):
    if fit is None:
        return [label, "—", "—", "—", "—", "—"]
    return [label, fit.points, f"{kpc(fit.r_phys)} ± {kpc(fit.r_phys_error)}",
            f"{g(fit.exponent)} ({g(fit.exponent_low)}–{g(fit.exponent_high)})",
            g(fit.amplitude), g(fit.reduced_chi2, 2)]


def fits(document, data):
    document.add("### R_eff = R_phys + A h_ij^p\n")
    document.add(
        "Weighted least squares, each cell weighted by the relative seed scatter of its "
        "regime's x1 cells; p from the profile of χ² over p (0.2–4), its interval where χ² "
        "rises by 1 (after scaling to a reduced χ² of 1 where the cells scatter more than the "
        "seeds do). One fit per regime over every cell, and one per clump count along the hot "
        "axis. A in Mpc^(1-p).\n")
    rows = []
    for regime in REGIMES:
        rows.append(fit_row(f"Mach {REGIMES[regime]}, all cells", data["fits"].get(regime)))
        for key, fit in data["fits"].items():
            if isinstance(key, tuple) and key[0] == regime:
                rows.append(fit_row(f"Mach {REGIMES[regime]}, {key[1]}-particle clump", fit))
    document.add(table(["cells", "points", "R_phys (kpc)", "p (interval)", "A", "χ²/dof"],
                       rows))


def crossings(document, data):
    document.add("### The resolution a user needs\n")
    document.add(
        f"Where each clump count's fit along the hot axis reaches {g(SPHERE_FACTOR)} R_D, R_D "
        "from the outermost radius of its best-resolved clump (the finest hot resolution's "
        "cell), and the cells already within that factor. h_ij ∝ n^(-1/3): halving h_ij takes "
        "8 times the hot particles. A crossing from a fit whose p is unconstrained (its "
        "interval spans the whole scan) is marked so.\n")
    rows = []
    for (regime, count), (target, fitted, h_cross) in data["crossings"].items():
        fit = data["fits"][(regime, count)]
        series = [c for c in data["cells"] if c.regime == regime and c.clump_particles == count]
        finest = min(series, key=lambda c: c.h_ij)
        within = [f"x{g(c.n_hot_factor)}" for c in series
                  if c.r_eff <= SPHERE_FACTOR * c.sphere_radius(data["drag"][regime]["value"])]
        reach = ("no fit (too few cells)" if not fitted else
                 "never (R_phys above it)" if h_cross is None
                 else f"{kpc(h_cross)} kpc, below the floor: h_ij ≥ h_min = "
                      f"{kpc(finest.h_min)} kpc at this clump count" if h_cross < finest.h_min
                 else f"{kpc(h_cross)} kpc" + (
                     f", n_hot x{g((finest.h_ij / h_cross) ** 3 * finest.n_hot_factor, 2)}"
                     if h_cross < finest.h_ij else " (inside the runs)"))
        if fitted and not fit.exponent_constrained:
            reach += "; p unconstrained"
        rows.append([REGIMES[regime], count, kpc(target), kpc(finest.h_ij), reach,
                     ", ".join(within) or "none"])
    document.add(table(["Mach", "N_clump", f"{g(SPHERE_FACTOR)} R_D (kpc)",
                        "finest h_ij run (kpc)", "fit reaches it at h_ij", "cells within"],
                       rows))
    document.add(
        "The n_hot factor of an extrapolated crossing holds the clump count fixed and assumes "
        "h_hot ∝ n^(-1/3) keeps h_ij falling; below h_min the hot gas's h is floored, so a "
        "crossing beyond the floor needs a smaller h_min as well.\n")


def figure(document):
    document.figure(AXES_FIGURE, "R_eff/h_ij against h_ij with each clump count's fit R_phys "
                    "+ A h_ij^p along the hot axis (solid: 100 particles, dashed: 800), drawn on "
                    "to half the finest h_ij (left), and R_eff/R_out against the hot resolution, one line per "
                    "clump count (right)")
    document.figure(FIGURE, f"R_eff/R_out over the plane of the two resolutions, one panel per "
                    f"regime; a ring marks a cell within {g(SPHERE_FACTOR)} R_D of the solid "
                    "sphere")


def shell(document, data):
    document.add("### The subsonic excess and the remora shell\n")
    document.add(
        "The excess: Mach 1/3's R_eff/h_ij over Mach 2's in the same cell (the study's "
        "supersonic drag follows the swept-mass model at R_eff ≈ 1–2 h_ij; the subsonic one "
        "exceeds it). The shell: the time-mean number of remoras.\n")
    by_key = {(c.regime, c.n_hot_factor, c.clump_particles): c for c in data["cells"]}
    rows = []
    for (regime, factor, count), c in by_key.items():
        if regime != "mach_1/3":
            continue
        supersonic = by_key.get(("mach_2", factor, count))
        transonic = by_key.get(("mach_1", factor, count))
        rows.append([f"x{g(factor)}", count, kpc(c.h_ij), g(c.r_eff / c.h_ij),
                     g(data["excess"].get((factor, count))),
                     g(c.remoras, 2), g(transonic.remoras, 2) if transonic else "—",
                     g(supersonic.remoras, 2) if supersonic else "—"])
    document.add(table(["hot", "N_clump", "h_ij (kpc)", "Mach 1/3 R_eff/h_ij",
                        "excess over Mach 2", "remoras Mach 1/3", "Mach 1", "Mach 2"], rows))


def cost(document, data):
    largest = data["largest"]
    document.add("### Cost against N\n")
    document.add(
        f"Wall time ∝ N^{g(data['cost_exponent'])} ± {g(data['cost_exponent_error'], 2)} over "
        f"the cells (one core each, two at a time). The costliest run: Mach "
        f"{REGIMES[largest.regime]}, hot x{g(largest.n_hot_factor)}, "
        f"{largest.clump_particles}-particle clump, {largest.particles} particles, "
        f"{g(largest.wall_time_s, 3)} s. Along the hot axis alone, per regime and clump count "
        "(the steps grow with the hot resolution too; a clump's own pairs, N_clump² a step "
        "where the clump sits inside one smoothing length, are a cost that does not grow with "
        "N and may flatten the larger clump's slope):\n")
    document.add(table(["Mach", "N_clump", "k in wall ∝ N^k"],
                       [[REGIMES[regime], count, pm(k, error, 3)]
                        for (regime, count), (k, error) in
                        data["series_cost_exponents"].items()]))


def section(document, data):
    if data is None:
        document.add("## How the numerical drag converges\n")
        document.add("No convergence runs in the database (`make convergence`).\n")
        return
    introduction(document, data)
    summary(document, data)
    reference(document, data)
    cells_table(document, data)
    fits(document, data)
    crossings(document, data)
    figure(document)
    shell(document, data)
    cost(document, data)
