"""The report's section "The smoothing-length rule": the study's neighbour count (each
campaign of `make reproduce`) beside the kernel-weighted count (its `*_weighted_count` twin,
campaign/specs/), cell by cell with seed scatter. Every number is computed here from the
database; report.py places the lines.
"""
import math

import numpy as np

import study
from study import g, pm, table

# Each rule and the suffix of its campaigns' names.
RULES = {"neighbour_count": "", "weighted_count": "_weighted_count"}
TITLES = {"neighbour_count": "neighbour count", "weighted_count": "weighted count"}
METHODS = study.SYMMETRISATIONS


def runs_by_rule(database, campaign):
    return {rule: database.runs(campaign + suffix) for rule, suffix in RULES.items()}


def closer_rule(residuals):
    """The rule whose |ln(remora / study)| is smaller, or 'tie' within 1%."""
    (first, a), (second, b) = residuals.items()
    if abs(abs(a) - abs(b)) < 0.01:
        return "tie"
    return TITLES[first] if abs(a) < abs(b) else TITLES[second]


def table_rows(database, name):
    """Per cell of Table 2 or 3: the study's R_eff and R/h_ij, each rule's mean ± seed scatter,
    the rules' difference in units of its standard error, and the rule closer to the study."""
    factor_axis = study.FACTOR_AXES[name]
    paper = study.paper_table(name)
    cells = {}
    for rule, runs in runs_by_rule(database, name).items():
        for coordinates, cell in study.cells(runs, "r_eff", lambda r: r.drag["r_eff"]).items():
            c = dict(coordinates)
            cells.setdefault((c["mach"], c[factor_axis]), {})[rule] = cell
    rows, residuals_by_rule = [], {rule: [] for rule in RULES}
    for (regime, factor), by_rule in sorted(
            cells.items(), key=lambda item: (list(study.REGIMES).index(item[0][0]), item[0][1])):
        if len(by_rule) < len(RULES):
            continue
        label = study.REGIMES[regime]
        paper_row = next(row for row in paper if row["mach"] == label and
                         float(row[factor_axis]) == factor)
        reference = float(paper_row["r_eff_mpc"])
        row = [label, g(factor), paper_row["r_eff_mpc"]]
        residuals, means, errors = {}, {}, {}
        for rule, cell in by_rule.items():
            mean, scatter = cell.mean, cell.scatter
            ratio_mean, ratio_scatter = study.mean_and_scatter(
                [r.drag["r_eff_over_h_ij"] for r in cell.runs])
            row += [pm(mean, scatter), pm(ratio_mean, ratio_scatter)]
            residuals[rule] = math.log(mean / reference)
            residuals_by_rule[rule].append(residuals[rule])
            means[rule] = mean
            errors[rule] = scatter / math.sqrt(len(cell.values)) if len(cell.values) > 1 else 0.0
        difference = means["neighbour_count"] / means["weighted_count"] - 1.0
        error = math.hypot(*errors.values())
        sigmas = abs(means["neighbour_count"] - means["weighted_count"]) / error if error else \
            math.inf
        row += [f"{difference:+.1%}", g(sigmas, 2), closer_rule(residuals),
                min(len(cell.values) for cell in by_rule.values())]
        rows.append(row)
    return rows, residuals_by_rule


def tables_part(database):
    lines = []
    summary = []
    for name in study.FACTOR_AXES:
        rows, residuals = table_rows(database, name)
        if not rows:
            continue
        lines.append(f"### {study.table_title(name)} under both rules\n")
        lines.append(table(
            ["Mach", "×f", "R_eff study", "R_eff neighbour count", "R/h_ij neighbour count",
             "R_eff weighted count", "R/h_ij weighted count", "Δ (neighbour / weighted − 1)",
             "Δ in σ", "closer to the study", "seeds"], rows))
        closer = [row[-2] for row in rows]
        rms = {rule: math.sqrt(np.mean(np.square(values))) for rule, values in residuals.items()}
        summary.append([study.table_title(name), closer.count(TITLES["neighbour_count"]),
                        closer.count(TITLES["weighted_count"]), closer.count("tie"),
                        f"{rms['neighbour_count']:.1%}", f"{rms['weighted_count']:.1%}"])
    if summary:
        lines.append("Which rule brings remora closer to the study, by |ln(remora / study)| "
                     "of the cell means (a tie within 1%); the rms of that log residual over "
                     "each table:\n")
        lines.append(table(["table", "neighbour count closer", "weighted count closer", "ties",
                            "rms residual, neighbour count", "rms residual, weighted count"],
                           summary))
    return lines


def force_ratio(forces, method, errors):
    """F_method / F_arithmetic with its error from the two forces' standard errors."""
    ratio = forces[method] / forces["arithmetic"]
    relative = math.hypot(errors[method] / forces[method],
                          errors["arithmetic"] / forces["arithmetic"])
    return ratio, ratio * relative


def symmetrisation_part(database):
    lines = []
    constant = runs_by_rule(database, "symmetrisation")
    if all(constant.values()):
        lines.append("### The four symmetrisations at constant velocity, Mach 1\n")
        lines.append("Drag F (dyne) with its block-averaged standard error, and each method's "
                     "drag over the arithmetic mean's (kernel : arithmetic : harmonic is the "
                     "ordering the study discusses):\n")
        rows = []
        for rule, runs in constant.items():
            forces = {r.coordinates["symmetrisation"]: r.drag["force"]["mean"] for r in runs}
            errors = {r.coordinates["symmetrisation"]: r.drag["force"]["standard_error"]
                      for r in runs}
            if set(forces) != set(METHODS):
                continue
            row = [TITLES[rule]] + [f"{forces[m]:.3g} ± {errors[m]:.2g}" for m in METHODS]
            for method in ("kernel_average", "geometric", "harmonic"):
                ratio, error = force_ratio(forces, method, errors)
                row.append(f"{ratio:.2f} ± {error:.2f}")
            rows.append(row)
        lines.append(table(["rule"] + [f"F {m}" for m in METHODS] +
                           ["kernel : arithmetic", "geometric : arithmetic",
                            "harmonic : arithmetic"], rows))
    free = runs_by_rule(database, "symmetrisation_free")
    if all(free.values()):
        lines.append("### The four symmetrisations, free (Table 2 ×1, seed 1)\n")
        lines.append("R_eff (Mpc), and in brackets R_eff over the arithmetic mean's:\n")
        rows = []
        for regime, label in study.REGIMES.items():
            for rule, runs in free.items():
                radii = {r.coordinates["symmetrisation"]: r.drag["r_eff"] for r in runs
                         if r.coordinates["mach"] == regime}
                if "arithmetic" not in radii:
                    continue
                rows.append([label, TITLES[rule]] + [
                    f"{g(radii[m])} ({radii[m] / radii['arithmetic']:.2f})" if m in radii else "—"
                    for m in METHODS])
        lines.append(table(["Mach", "rule"] + METHODS, rows))
    return lines


def mach_part(database):
    points = {rule: study.mach_points(database, "mach_scan" + suffix)
              for rule, suffix in RULES.items()}
    if not all(points.values()):
        return []
    lines = ["### The Mach-number scan under both rules\n",
             "Power-law fits R_eff/h_ij = A M^b at constant velocity, both media together "
             "(as in 'Drag against Mach number'):\n"]
    rows = []
    for rule, group in points.items():
        for label, selected in (("all", group), ("M < 1", [p for p in group if p.mach < 1]),
                                ("M ≥ 1", [p for p in group if p.mach >= 1])):
            if len(selected) < 3:
                continue
            fit = study.power_law_fit([p.mach for p in selected], [p.ratio for p in selected],
                                      [p.ratio_error for p in selected])
            rows.append([TITLES[rule], label, f"{fit.amplitude:.3f} ± {fit.amplitude_error:.3f}",
                         f"{fit.exponent:.3f} ± {fit.exponent_error:.3f}",
                         f"{fit.reduced_chi2:.1f}", fit.points])
    lines.append(table(["rule", "points", "A", "b", "χ²_red", "n"], rows))
    lines.append("Remoras in the scan (time-mean count after the transient, the README's rule):\n")
    rows = []
    for rule, group in points.items():
        below = [p.remoras_mean for p in group if p.mach < 1]
        above = [p.remoras_mean for p in group if p.mach > 1.2]
        rows.append([TITLES[rule], g(np.mean(below), 2) if below else "—",
                     g(np.mean(above), 2) if above else "—",
                     max(p.remoras_max for p in group)])
    lines.append(table(["rule", "mean count, M < 1", "mean count, M > 1.2", "largest count"],
                       rows))
    return lines


def remora_table_part(database):
    """The remora counts of the free Table 2 runs, per regime and rule."""
    rows = []
    for regime, label in study.REGIMES.items():
        row = [label]
        for rule, runs in runs_by_rule(database, "table2").items():
            counts = [r.drag["remoras"]["max"] for r in runs if r.coordinates["mach"] == regime]
            row.append(f"{np.mean(counts):.1f} ({len(counts)} runs)" if counts else "—")
        rows.append(row)
    if all(cell == "—" for row in rows for cell in row[1:]):
        return []
    return ["Remoras in the free Table 2 runs (the largest count a run saw, averaged over its "
            "runs, every ×f and seed):\n",
            table(["Mach"] + [TITLES[rule] for rule in RULES], rows)]


def profile_part(database):
    """Each clump's constant-velocity drag over the compact clump's of the same seed, per rule:
    the study's Eq. 14 clump (larger than the compact one) and the diffuse_core clump (its core
    spread inside the compact clump's outermost radius)."""
    rows = []
    for rule, runs in runs_by_rule(database, "clump_profile").items():
        by_seed = {}
        for run in runs:
            key = (run.coordinates["gravity_law"], run.coordinates.get("clump_profile", "compact"))
            by_seed.setdefault(run.coordinates["seed"], {})[key] = run
        compact = ("spline", "compact")
        for label, key in (("Eq. 14 clump (repulsive law, larger)", ("repulsive", "compact")),
                           ("diffuse_core (same outer radius)", ("repulsive", "diffuse_core"))):
            ratios = [clumps[key].drag["force"]["mean"] / clumps[compact].drag["force"]["mean"]
                      for clumps in by_seed.values() if key in clumps and compact in clumps]
            radii = [(clumps[key].result["initial_conditions"]["clump"]["half_mass_radius"],
                      clumps[key].result["initial_conditions"]["clump"]["radius"])
                     for clumps in by_seed.values() if key in clumps]
            if ratios:
                rows.append([TITLES[rule], label, pm(*study.mean_and_scatter(ratios)),
                             g(np.mean([r[0] for r in radii]) * 1e3, 3),
                             g(np.mean([r[1] for r in radii]) * 1e3, 3), len(ratios)])
    if not rows:
        return []
    return ["### A diffuse clump, under both rules\n",
            "Constant velocity, Mach 1: each clump's drag over the compact clump's of the same "
            "seed (mean ± scatter over seeds), with the clump's half-mass and outermost radius "
            "as placed (kpc). The study found that spreading the clump lowers the drag.\n",
            table(["rule", "clump", "drag / compact drag", "half-mass radius (kpc)",
                   "outermost radius (kpc)", "seeds"], rows)]


def section(database):
    """The section's Markdown lines, or none when no run of either rule is in the database."""
    if not any(database.runs(name + suffix) for name in study.FACTOR_AXES
               for suffix in RULES.values()):
        return []
    lines = ["## The smoothing-length rule\n",
             "The brief's rule, each particle's h enclosing N_SPH neighbours within 2h, is "
             "remora's default (`sph.smoothing_length_rule: neighbour_count`): h_i is half the "
             "distance to the N_SPH-th nearest other particle, floored at h_min. Until this "
             "rerun remora solved the kernel-weighted count (4π/3)(2h)³ Σ_j W(r_ij, h) = N_SPH "
             "instead (`weighted_count`, self included). The two agree in a uniform medium, and "
             "differ next to the clump, whose particles fall inside a hot particle's 2h: counted "
             "one by one there, weighted by W near its centre. N_SPH = 58 under both; each "
             "rule's campaigns are other jobs in one database.\n"]
    h_hot = []
    for rule, runs in runs_by_rule(database, "table2").items():
        values = [r.drag["h_hot"] for r in runs if r.coordinates["n_hot_factor"] == 1]
        if values:
            h_hot.append([TITLES[rule], pm(*study.mean_and_scatter(values), digits=4),
                          len(values)])
    if h_hot:
        lines.append("The hot medium's mean h in the Table 2 ×1 runs (the brief: "
                     "0.100–0.105 Mpc):\n")
        lines.append(table(["rule", "h_hot (Mpc)", "runs"], h_hot))
    for part in (tables_part, symmetrisation_part, mach_part, remora_table_part, profile_part):
        lines += part(database)
    return lines
