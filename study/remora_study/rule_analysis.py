"""The analysis behind the report's "The smoothing-length rule": the study's neighbour count
(each campaign of `make reproduce`) beside the kernel-weighted count (its `*_weighted_count`
twin, study/campaigns/), cell by cell with seed scatter. Returns data; rule_prose.py writes it.
Units: Mpc and dyne as the result records, kpc where a key says so.
"""
import math

import numpy as np

from remora_study import loading, measurements
from remora_study.loading import FACTOR_AXES, REGIMES, SYMMETRISATIONS

# Each rule and the suffix of its campaigns' names.
RULES = {"neighbour_count": "", "weighted_count": "_weighted_count"}
# Two rules whose |ln(remora / study)| differ by less than this are a tie.
TIE = 0.01
# The clumps compared with the compact one of the same seed: (gravity law, clump profile).
COMPACT_CLUMP = ("spline", "compact")
PROFILE_CLUMPS = {"eq14": ("repulsive", "compact"), "diffuse_core": ("repulsive", "diffuse_core")}


def runs_by_rule(database, campaign):
    """{rule: the runs of the campaign's twin under that rule}."""
    return {rule: database.runs(campaign + suffix) for rule, suffix in RULES.items()}


def closer_rule(residuals):
    """The rule whose |ln(remora / study)| is smaller, or "tie" within TIE."""
    (first, a), (second, b) = residuals.items()
    if abs(abs(a) - abs(b)) < TIE:
        return "tie"
    return first if abs(a) < abs(b) else second


def cells_by_rule(database, name):
    """{(regime, factor): {rule: Cell}} of Table 2 or 3."""
    factor_axis = FACTOR_AXES[name]
    cells = {}
    for rule, runs in runs_by_rule(database, name).items():
        for coordinates, cell in loading.cells(runs, "r_eff", lambda r: r.drag["r_eff"]).items():
            c = dict(coordinates)
            cells.setdefault((c["mach"], c[factor_axis]), {})[rule] = cell
    return cells


def compared_cell(label, factor, paper_row, by_rule):
    """One cell under both rules: each rule's R_eff and R/h_ij (mean and seed scatter) and log
    residual against the study, the rules' relative difference and its distance in standard
    errors, and the rule closer to the study."""
    reference = float(paper_row["r_eff_mpc"])
    rules, errors = {}, {}
    for rule, cell in by_rule.items():
        ratio_mean, ratio_scatter = measurements.mean_and_scatter(
            [r.drag["r_eff_over_h_ij"] for r in cell.runs])
        rules[rule] = {"mean": cell.mean, "scatter": cell.scatter, "ratio_mean": ratio_mean,
                       "ratio_scatter": ratio_scatter,
                       "residual": math.log(cell.mean / reference)}
        errors[rule] = (cell.scatter / math.sqrt(len(cell.values)) if len(cell.values) > 1
                        else 0.0)
    neighbour, weighted = rules["neighbour_count"]["mean"], rules["weighted_count"]["mean"]
    error = math.hypot(*errors.values())
    return {"mach": label, "factor": factor, "study": paper_row["r_eff_mpc"], "rules": rules,
            "difference": neighbour / weighted - 1.0,
            "sigmas": abs(neighbour - weighted) / error if error else math.inf,
            "closer": closer_rule({rule: values["residual"] for rule, values in rules.items()}),
            "seeds": min(len(cell.values) for cell in by_rule.values())}


def compared_table(database, name):
    """Table 2 or 3 under both rules, cell by cell (cells with both rules only), with how often
    each rule is closer to the study and the rms log residual of each. None without cells."""
    factor_axis = FACTOR_AXES[name]
    paper = loading.paper_table(name)
    rows = []
    for (regime, factor), by_rule in sorted(
            cells_by_rule(database, name).items(),
            key=lambda item: (list(REGIMES).index(item[0][0]), item[0][1])):
        if len(by_rule) < len(RULES):
            continue
        label = REGIMES[regime]
        paper_row = next(row for row in paper if row["mach"] == label and
                         float(row[factor_axis]) == factor)
        rows.append(compared_cell(label, factor, paper_row, by_rule))
    if not rows:
        return None
    closer = [row["closer"] for row in rows]
    return {"name": name, "rows": rows,
            "closer": {choice: closer.count(choice) for choice in (*RULES, "tie")},
            "rms": {rule: math.sqrt(np.mean(np.square([row["rules"][rule]["residual"]
                                                       for row in rows]))) for rule in RULES}}


def force_ratio(forces, method, errors):
    """F_method / F_arithmetic with its error from the two forces' standard errors."""
    ratio = forces[method] / forces["arithmetic"]
    relative = math.hypot(errors[method] / forces[method],
                          errors["arithmetic"] / forces["arithmetic"])
    return ratio, ratio * relative


def constant_symmetrisations(database):
    """Per rule with all four methods: each method's drag and standard error (dyne), and the
    kernel, geometric and harmonic drag over the arithmetic mean's. None unless both rules
    were run."""
    constant = runs_by_rule(database, "symmetrisation")
    if not all(constant.values()):
        return None
    rows = []
    for rule, runs in constant.items():
        forces = {r.coordinates["symmetrisation"]: r.drag["force"]["mean"] for r in runs}
        errors = {r.coordinates["symmetrisation"]: r.drag["force"]["standard_error"]
                  for r in runs}
        if set(forces) != set(SYMMETRISATIONS):
            continue
        rows.append({"rule": rule,
                     "forces": {m: (forces[m], errors[m]) for m in SYMMETRISATIONS},
                     "ratios": {m: force_ratio(forces, m, errors)
                                for m in ("kernel_average", "geometric", "harmonic")}})
    return rows


def free_symmetrisations(database):
    """Per regime and rule with an arithmetic-mean run: each method's R_eff (Mpc) and its
    ratio to the arithmetic mean's. None unless both rules were run."""
    free = runs_by_rule(database, "symmetrisation_free")
    if not all(free.values()):
        return None
    rows = []
    for regime, label in REGIMES.items():
        for rule, runs in free.items():
            radii = {r.coordinates["symmetrisation"]: r.drag["r_eff"] for r in runs
                     if r.coordinates["mach"] == regime}
            if "arithmetic" not in radii:
                continue
            rows.append({"mach": label, "rule": rule,
                         "radii": {m: (radii[m], radii[m] / radii["arithmetic"]) if m in radii
                                   else None for m in SYMMETRISATIONS}})
    return rows


def mach_scan(database):
    """Power-law fits of R_eff/h_ij over the scan under each rule (all points, M < 1, M ≥ 1,
    groups of three or more) and the scan's remora counts (mean below Mach 1 and above 1.2,
    None where no point; the largest count). None unless both rules were run."""
    points = {rule: loading.mach_points(database, "mach_scan" + suffix)
              for rule, suffix in RULES.items()}
    if not all(points.values()):
        return None
    fits, remoras = [], []
    for rule, group in points.items():
        for label, selected in (("all", group), ("M < 1", [p for p in group if p.mach < 1]),
                                ("M ≥ 1", [p for p in group if p.mach >= 1])):
            if len(selected) >= 3:
                fits.append({"rule": rule, "points": label, "fit": measurements.power_law_fit(
                    [p.mach for p in selected], [p.ratio for p in selected],
                    [p.ratio_error for p in selected])})
        below = [p.remoras_mean for p in group if p.mach < 1]
        above = [p.remoras_mean for p in group if p.mach > 1.2]
        remoras.append({"rule": rule, "below": float(np.mean(below)) if below else None,
                        "above": float(np.mean(above)) if above else None,
                        "largest": max(p.remoras_max for p in group)})
    return {"fits": fits, "remoras": remoras}


def table2_remoras(database):
    """Per regime and rule, the largest remora count of each free Table 2 run, averaged over
    its runs: (mean, runs), or None without runs. None when no rule has any."""
    rows = []
    for regime, label in REGIMES.items():
        counts = {}
        for rule, runs in runs_by_rule(database, "table2").items():
            maxima = [r.drag["remoras"]["max"] for r in runs if r.coordinates["mach"] == regime]
            counts[rule] = (float(np.mean(maxima)), len(maxima)) if maxima else None
        rows.append({"mach": label, "rules": counts})
    if all(count is None for row in rows for count in row["rules"].values()):
        return None
    return rows


def profiles(database):
    """Per rule and clump (PROFILE_CLUMPS): the constant-velocity drag over the compact clump's
    of the same seed (mean and scatter), the clump's mean half-mass and outermost radius as
    placed (kpc) and the seeds. None without any."""
    rows = []
    for rule, runs in runs_by_rule(database, "clump_profile").items():
        by_seed = {}
        for run in runs:
            key = (run.coordinates["gravity_law"], run.coordinates.get("clump_profile", "compact"))
            by_seed.setdefault(run.coordinates["seed"], {})[key] = run
        for clump, key in PROFILE_CLUMPS.items():
            ratios = [clumps[key].drag["force"]["mean"] /
                      clumps[COMPACT_CLUMP].drag["force"]["mean"]
                      for clumps in by_seed.values() if key in clumps and COMPACT_CLUMP in clumps]
            placed = [clumps[key].result["initial_conditions"]["clump"]
                      for clumps in by_seed.values() if key in clumps]
            if ratios:
                rows.append({"rule": rule, "clump": clump,
                             "ratio": measurements.mean_and_scatter(ratios),
                             "half_mass_kpc": 1e3 * np.mean([c["half_mass_radius"]
                                                             for c in placed]),
                             "outer_kpc": 1e3 * np.mean([c["radius"] for c in placed]),
                             "seeds": len(ratios)})
    return rows or None


def hot_smoothing_lengths(database):
    """Per rule, the mean h_hot (Mpc) of the Table 2 x1 runs, its scatter and the runs."""
    rows = []
    for rule, runs in runs_by_rule(database, "table2").items():
        values = [r.drag["h_hot"] for r in runs if r.coordinates["n_hot_factor"] == 1]
        if values:
            rows.append({"rule": rule, "h_hot": measurements.mean_and_scatter(values),
                         "runs": len(values)})
    return rows


def rule(database):
    """The section's data, or None when no Table 2 or 3 run of either rule is in the
    database."""
    if not any(database.runs(name + suffix) for name in FACTOR_AXES for suffix in RULES.values()):
        return None
    return {"h_hot": hot_smoothing_lengths(database),
            "tables": [entry for entry in (compared_table(database, name) for name in FACTOR_AXES)
                       if entry],
            "constant_symmetrisations": constant_symmetrisations(database),
            "free_symmetrisations": free_symmetrisations(database),
            "mach_scan": mach_scan(database), "table2_remoras": table2_remoras(database),
            "profiles": profiles(database)}
