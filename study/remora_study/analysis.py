"""The report's conclusions as data: for each section, the numbers, fits and verdicts that the
prose (prose.py) puts into words. Nothing here formats text. A section whose runs are not in
the database analyses to None, and the report leaves it out.

Units: Mpc, km/s, Gyr, dyne, as the solver's result records; ratios and exponents are
dimensionless, fractions are fractions (not percent).
"""
import math
from datetime import datetime, timezone

import numpy as np

from remora_study import loading, measurements
from remora_study.loading import FACTOR_AXES, REGIMES, SYMMETRISATIONS

# The Table 2 and 3 columns each compared with the study: the result record's key and the
# paper table's.
COLUMNS = [("r_eff", "r_eff_mpc"), ("r_eff_over_h_clump", "r_eff_over_h_clump"),
           ("r_eff_over_h_hot", "r_eff_over_h_hot"), ("r_eff_over_h_ij", "r_eff_over_h_ij")]
# A cell disagrees with the study when it lies more than this many seed scatters from it.
DISAGREEMENT_SIGMAS = 1.0
# Above this reduced chi^2, one power law does not describe R_eff/h_ij over the Mach scan.
POWER_LAW_CHI2_LIMIT = 3.0
# The Mach numbers above which the scan counts as supersonic for the remora counts.
SUPERSONIC_REMORA_MACH = 1.2
# The scan's points that stand for the three regimes of Table 2: (medium, Mach number, label).
REGIME_POINTS = (("very_hot", 0.33, "1/3"), ("hot", 1.0, "1"), ("hot", 2.0, "2"))


def timestamp(text):
    """Seconds since the epoch of the database's ISO 8601 UTC times."""
    return datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(
        tzinfo=timezone.utc).timestamp()


def header(database):
    """What made the results and what they cost: solver versions, per-campaign cost (jobs,
    summed job wall time in s, span from first start to last end in min), distinct runs and
    the jobs that did not finish."""
    campaigns = [{"campaign": campaign, "jobs": jobs, "job_time_s": job_time,
                  "span_min": ((timestamp(end) - timestamp(start)) / 60 if start and end
                               else math.nan)}
                 for campaign, jobs, job_time, start, end in database.campaign_cost()]
    runs, job_time = database.distinct_runs()
    return {"database": str(database.path), "versions": database.solver_versions(),
            "campaigns": campaigns, "distinct_runs": runs, "job_time_h": job_time / 3600,
            "failed": [{"job_id": job_id, "status": status, "error": error}
                       for job_id, status, error in database.failed_jobs()]}


def estimator_counts(runs):
    """{estimator: how many runs used it}, in order of first use."""
    counts = {}
    for run in runs:
        counts[run.drag["estimator"]] = counts.get(run.drag["estimator"], 0) + 1
    return counts


def cell_order(factor_axis):
    """Sort key of a cell's coordinates: regime, then factor."""
    return lambda item: (list(REGIMES).index(dict(item[0])["mach"]), dict(item[0])[factor_axis])


def compared_cell(name, factor_axis, coordinates, cell, paper):
    """One cell of Table 2 or 3 beside the study's: each column's study value (as the paper
    table writes it), remora's mean and seed scatter; for R_eff the relative difference and
    its distance in seed scatters."""
    c = dict(coordinates)
    label = REGIMES[c["mach"]]
    paper_row = next(row for row in paper if row["mach"] == label and
                     float(row[factor_axis]) == c[factor_axis])
    columns = {}
    for key, paper_key in COLUMNS:
        mean, scatter = measurements.mean_and_scatter(
            [r.drag[key] for r in cell.runs if r.drag[key] is not None])
        columns[key] = {"study": paper_row[paper_key], "mean": mean, "scatter": scatter}
    r_eff = columns["r_eff"]
    reference = float(r_eff["study"])
    sigmas = (abs(r_eff["mean"] - reference) / r_eff["scatter"] if r_eff["scatter"] > 0
              else math.inf)
    return {"table": name, "mach": label, "factor": c[factor_axis], "columns": columns,
            "reference": reference, "difference": (r_eff["mean"] - reference) / reference,
            "sigmas": sigmas, "seeds": len(cell.runs)}


def study_tables(database):
    """Tables 2 and 3 cell by cell against the study, each table's estimator counts, and the
    cells that disagree by more than DISAGREEMENT_SIGMAS seed scatters."""
    tables = []
    for name, factor_axis in FACTOR_AXES.items():
        runs = database.runs(name)
        if not runs:
            continue
        paper = loading.paper_table(name)
        cells = loading.cells(runs, "r_eff", lambda r: r.drag["r_eff"])
        rows = [compared_cell(name, factor_axis, coordinates, cell, paper)
                for coordinates, cell in sorted(cells.items(), key=cell_order(factor_axis))]
        tables.append({"name": name, "rows": rows, "estimators": estimator_counts(runs)})
    disagreements = [row for entry in tables for row in entry["rows"]
                     if row["sigmas"] > DISAGREEMENT_SIGMAS]
    return {"tables": tables, "disagreements": disagreements}


def estimator_check(runs):
    """How often the Eq. 8 fit was unphysical in the free runs, and where it returned a radius
    anyway, its ratio to the early-time radius R0."""
    fit_over_early = [r.drag["fit"]["r_eff"] / r.drag["early_radius"] for r in runs
                      if r.drag.get("fit", {}).get("r_eff") and r.drag.get("early_radius")]
    check = {"unphysical": sum(1 for r in runs if not r.drag.get("fit", {}).get("physical", True)),
             "runs": len(runs), "fit_over_early": None}
    if fit_over_early:
        check["fit_over_early"] = {"runs": len(fit_over_early),
                                   "median": float(np.median(fit_over_early)),
                                   "min": min(fit_over_early), "max": max(fit_over_early)}
    return check


def mixed_estimator_cells(database):
    """The cells of Tables 2 and 3 whose seeds used more than one estimator, with each seed's
    R_eff and estimator."""
    mixed = []
    for name, axis in FACTOR_AXES.items():
        for coordinates, cell in loading.cells(database.runs(name), "r_eff",
                                               lambda r: r.drag["r_eff"]).items():
            if len({r.drag["estimator"] for r in cell.runs}) > 1:
                c = dict(coordinates)
                mixed.append({"table": name, "mach": REGIMES[c["mach"]], "factor": c[axis],
                              "seeds": [{"seed": r.coordinates["seed"], "r_eff": r.drag["r_eff"],
                                         "estimator": r.drag["estimator"]} for r in cell.runs]})
    return mixed


def study_x1_difference(paper2, paper3):
    """The range of |R_eff(Table 2) / R_eff(Table 3) − 1| over the study's x1 rows, which
    describe the same setup: the study's own, unmeasured, scatter. None without x1 rows."""
    differences = [abs(float(a["r_eff_mpc"]) / float(b["r_eff_mpc"]) - 1)
                   for a, b in zip(paper2, paper3)
                   if a["n_hot_factor"] == "1" and b["rho_hot_factor"] == "1"]
    return {"min": min(differences), "max": max(differences)} if differences else None


def particle_count_trend(database, paper2, runs):
    """R_eff ∝ (×f)^k over Table 2 per regime, for remora, the study and remora's h_ij, and
    whether remora's k is shallower than both everywhere; with how close the clump's h stays
    to the h_min floor (the largest h_clump / h_min − 1). None without two factors."""
    slopes, shallower = [], True
    for regime, label in REGIMES.items():
        remora_runs = [r for r in database.runs("table2")
                       if r.coordinates["mach"] == regime and r.drag["r_eff"]]
        factors = [r.coordinates["n_hot_factor"] for r in remora_runs]
        if len(set(factors)) < 2:
            continue
        remora_slope, _ = measurements.power_law_exponent(
            factors, [r.drag["r_eff"] for r in remora_runs])
        rows = [row for row in paper2 if row["mach"] == label]
        paper_slope, _ = measurements.power_law_exponent(
            [float(row["n_hot_factor"]) for row in rows], [float(row["r_eff_mpc"]) for row in rows])
        h_slope, _ = measurements.power_law_exponent(factors,
                                                     [r.drag["h_ij"] for r in remora_runs])
        slopes.append({"mach": label, "remora": remora_slope, "study": paper_slope,
                       "h_ij": h_slope})
        shallower &= remora_slope > max(paper_slope, h_slope)
    if not slopes:
        return None
    floor = max(r.drag["h_clump"] / r.scene["sph"]["h_min"] for r in runs)
    return {"slopes": slopes, "verdict": "shallower" if shallower else "not_shallower",
            "h_clump_above_floor": floor - 1}


def disagreements(database, disagreeing):
    """What was checked where cells disagree with the study: counts below and above it, the
    estimator, mixed estimators, the study's own scatter and the trend with particle count.
    Verdict "none" (and nothing else) when every cell agrees."""
    if not disagreeing:
        return {"verdict": "none"}
    runs = database.runs("table2") + database.runs("table3")
    paper2, paper3 = loading.paper_table("table2"), loading.paper_table("table3")
    return {"verdict": "some", "cells": disagreeing,
            "below": sum(1 for d in disagreeing if d["difference"] < 0),
            "above": sum(1 for d in disagreeing if d["difference"] > 0),
            "estimator": estimator_check(runs), "mixed": mixed_estimator_cells(database),
            "study_x1_difference": study_x1_difference(paper2, paper3),
            "trend": particle_count_trend(database, paper2, runs)}


def density_exponent(database):
    """Per regime: s in drag ∝ rho^s at the initial speed, drag = pi rho R_eff^2 V^2, from a
    straight-line fit of ln(f R_eff^2) against ln f over every seed of Table 3:
    {regime: (s, its standard error, runs)}."""
    exponents = {}
    for regime in REGIMES:
        runs = [r for r in database.runs("table3") if r.coordinates["mach"] == regime
                and r.drag["r_eff"] is not None]
        factors = np.array([r.coordinates["rho_hot_factor"] for r in runs], dtype=float)
        if len(set(factors)) < 2:
            continue
        drag = factors * np.array([r.drag["r_eff"] for r in runs]) ** 2
        exponents[regime] = (*measurements.power_law_exponent(factors, drag), len(runs))
    return exponents


def study_density_exponents():
    """The same exponent through the study's Table 3, per regime."""
    paper = loading.paper_table("table3")
    implied = {}
    for regime, label in REGIMES.items():
        rows = [row for row in paper if row["mach"] == label]
        factors = np.array([float(row["rho_hot_factor"]) for row in rows])
        radii = np.array([float(row["r_eff_mpc"]) for row in rows])
        implied[regime], _ = measurements.power_law_exponent(factors, factors * radii ** 2)
    return implied


def density(database):
    """The drag-density exponent per regime against the study's Table 3 and its text's 1/3:
    the regimes (labels) within two standard errors of each."""
    exponents = density_exponent(database)
    if not exponents:
        return None
    implied = study_density_exponents()
    return {"exponents": exponents, "study": {r: implied[r] for r in exponents},
            "within_study": [REGIMES[r] for r, (s, e, _) in exponents.items()
                             if abs(s - implied[r]) <= 2 * e],
            "within_third": [REGIMES[r] for r, (s, e, _) in exponents.items()
                             if abs(s - 1 / 3) <= 2 * e]}


def mach_fit_groups(points):
    """The groups of the scan fitted with a power law: each medium, both together, and both
    below and above Mach 1; only groups of three points or more."""
    media = {}
    for p in points:
        media.setdefault(p.medium, []).append(p)
    groups = list(media.items()) + ([("both", points)] if len(media) > 1 else [])
    groups += [("both, M < 1", [p for p in points if p.mach < 1]),
               ("both, M ≥ 1", [p for p in points if p.mach >= 1])]
    return media, [(name, group) for name, group in groups if len(group) > 2]


def media_agree(points):
    """Whether both media give the same R_eff/h_ij at the same Mach number within two
    combined standard errors."""
    return all(abs(a.ratio - b.ratio) <= 2 * math.hypot(a.ratio_error, b.ratio_error)
               for a in points for b in points
               if a.medium != b.medium and abs(a.mach - b.mach) < 1e-6)


def mach(database):
    """The constant-velocity Mach scan: its points, power-law fits of R_eff/h_ij, the points
    above the Eq. 10 fiducial drag for R = 2 h_ij, the supersonic range of R_eff/h_ij and the
    subsonic Mach numbers where R_eff exceeds 2 h_hot."""
    points = loading.mach_points(database)
    if not points:
        return None
    media, groups = mach_fit_groups(points)
    fits = [{"medium": medium, "fit": measurements.power_law_fit(
        [p.mach for p in group], [p.ratio for p in group], [p.ratio_error for p in group])}
        for medium, group in groups]
    worst = max(fit["fit"].reduced_chi2 for fit in fits)
    fiducial = []
    for medium, group in media.items():
        force, h_ij = measurements.fiducial_force(group)
        fiducial.append({"medium": medium, "two_h_ij": 2 * h_ij, "points": len(group),
                         "above": [p.mach for p in group if p.force > force(p.mach)]})
    supersonic = [p.ratio for p in points if p.mach >= 1]
    return {"points": points, "fits": fits, "worst_chi2": worst,
            "power_law": "fails" if worst > POWER_LAW_CHI2_LIMIT else "holds",
            "fiducial": fiducial,
            "supersonic": {"min": min(supersonic), "max": max(supersonic)} if supersonic else None,
            "beyond_2_h_hot": sorted({p.mach for p in points
                                      if p.mach < 1 and p.r_eff > 2 * p.h_hot}),
            "media": "agree" if media_agree(points) else "differ"}


def constant_symmetrisations(runs):
    """The constant-velocity Mach 1 run of each symmetrisation, in SYMMETRISATIONS' order, and
    the drag's spread over the four relative to the arithmetic mean's (None without it)."""
    ordered = sorted(runs, key=lambda r: SYMMETRISATIONS.index(r.coordinates["symmetrisation"]))
    rows = [{"method": r.coordinates["symmetrisation"], "force": r.drag["force"]["mean"],
             "force_error": r.drag["force"]["standard_error"], "r_eff": r.drag["r_eff"],
             "h_ij": r.drag["h_ij"], "r_eff_over_h_ij": r.drag["r_eff_over_h_ij"],
             "r_eff_over_h_hot": r.drag["r_eff_over_h_hot"]} for r in ordered]
    forces = {row["method"]: row["force"] for row in rows}
    spread = None
    if "arithmetic" in forces:
        ratios = [row["r_eff_over_h_ij"] for row in rows]
        spread = {"force": (max(forces.values()) - min(forces.values())) / forces["arithmetic"],
                  "ratio_min": min(ratios), "ratio_max": max(ratios)}
    return {"rows": rows, "spread": spread}


def free_symmetrisations(runs):
    """Per regime, each symmetrisation's free run: (R_eff, R_eff/h_ij), or None where it was
    not run."""
    rows = []
    for regime, label in REGIMES.items():
        cells = {}
        for method in SYMMETRISATIONS:
            run = next((r for r in runs if r.coordinates["mach"] == regime and
                        r.coordinates["symmetrisation"] == method), None)
            cells[method] = (run.drag["r_eff"], run.drag["r_eff_over_h_ij"]) if run else None
        rows.append({"mach": label, "cells": cells})
    return rows


def symmetrisations(database):
    """The four symmetrisations at constant velocity and free; None when neither was run."""
    constant = database.runs("symmetrisation")
    free = database.runs("symmetrisation_free")
    if not constant and not free:
        return None
    return {"constant": constant_symmetrisations(constant) if constant else None,
            "free": free_symmetrisations(free) if free else None}


def profile(database):
    """The compact against the Eq. 14 clump per seed: cross sections (Mpc^2) at the first and
    last snapshot, R_eff and the drag ratio; whether spreading the clump lowers or raises the
    drag, and where it raises it, the drag per cross section and the spread of the clump."""
    pairs = loading.profile_pairs(database)
    if not pairs:
        return None
    rows, drag_ratios, area_ratios = [], [], []
    for pair in pairs:
        drag_ratios.append(pair.drag_ratio)
        for snapshot, index in (("start", 0), ("end", -1)):
            areas, _, _ = measurements.cross_sections(pair, index)
            if snapshot == "end":
                area_ratios.append(areas["diffuse"] / areas["compact"] if areas["compact"]
                                   else math.nan)
            rows.append({"seed": pair.seed, "snapshot": snapshot, "areas": areas,
                         "radii": {name: math.sqrt(area / math.pi) for name, area in areas.items()},
                         "r_eff_compact": pair.compact.drag["r_eff"],
                         "r_eff_diffuse": pair.diffuse.drag["r_eff"],
                         "drag_ratio": pair.drag_ratio})
    half_mass = [(p.compact.result["initial_conditions"]["clump"]["half_mass_radius"],
                  p.diffuse.result["initial_conditions"]["clump"]["half_mass_radius"])
                 for p in pairs]
    lowers = np.mean(drag_ratios) < 1
    return {"rows": rows, "seeds": len(pairs), "half_mass": half_mass,
            "drag_ratio": measurements.mean_and_scatter(drag_ratios),
            "area_ratio": measurements.mean_and_scatter(area_ratios),
            "verdict": "lowers" if lowers else "raises",
            "drag_per_area": np.mean(drag_ratios) / np.mean(area_ratios),
            "half_mass_growth": np.mean([b / a for a, b in half_mass])}


def remora_counts(points):
    """The mean remora count below Mach 1 and above SUPERSONIC_REMORA_MACH, under the rule and
    with twice the dwell (variant 3); whether the count falls from sub- to supersonic under
    the rule and every variant, and whether anything stays trapped for two crossing times
    above. None without points on both sides."""
    below = [p for p in points if p.mach < 1]
    above = [p for p in points if p.mach > SUPERSONIC_REMORA_MACH]
    if not below or not above:
        return None

    def mean_count(group, variant=None):
        remoras = [p.run.drag["remoras"] for p in group]
        return float(np.mean([r["mean"] if variant is None else r["variants"][variant]["mean"]
                              for r in remoras]))

    falls = all(mean_count(below, k) > mean_count(above, k) for k in range(4))
    counts = {"below": mean_count(below), "above": mean_count(above),
              "strict_below": mean_count(below, 3), "strict_above": mean_count(above, 3)}
    counts["ordering"] = "falls" if falls and counts["below"] > counts["above"] else "mixed"
    counts["strict"] = "none_trapped" if counts["strict_above"] == 0 else "some_trapped"
    return counts


def radial_peaks(points):
    """The densest shell of hot particles (radial.csv in 10 kpc shells) in each regime's scan
    point: its radius (Mpc), over 2 h_ij and 2 h_hot, and 1 + xi there."""
    peaks = []
    for medium, mach_number, label in REGIME_POINTS:
        point = next((p for p in points if p.medium == medium and
                      abs(p.mach - mach_number) < 0.05), None)
        if point is None:
            continue
        radial = loading.read_csv(point.run.directory / "radial.csv")
        radius, correlation = measurements.rebinned(radial, 4)
        peak = int(np.argmax(correlation))
        peaks.append({"mach": label, "radius": radius[peak],
                      "over_2_h_ij": radius[peak] / (2 * point.h_ij),
                      "over_2_h_hot": radius[peak] / (2 * point.h_hot),
                      "correlation": correlation[peak]})
    return peaks


def scheme_choices(database):
    """The scheme_choices runs (N_SPH and density form at constant velocity) with R_eff's
    change from N_SPH 58 and the gather form, and the range of medium particles the overlap
    rule removed in Table 2 (None without its runs)."""
    runs = database.runs("scheme_choices")
    base = next((r for r in runs if r.coordinates["neighbours"] == 58 and
                 r.coordinates["density_form"] == "gather"), None)
    rows = [{"neighbours": r.coordinates["neighbours"],
             "density_form": r.coordinates["density_form"], "h_hot": r.drag["h_hot"],
             "h_ij": r.drag["h_ij"], "r_eff": r.drag["r_eff"],
             "change": (r.drag["r_eff"] / base.drag["r_eff"] - 1) if base else math.nan,
             "r_eff_over_h_ij": r.drag["r_eff_over_h_ij"],
             "r_eff_over_h_hot": r.drag["r_eff_over_h_hot"]}
            for r in sorted(runs, key=lambda r: (r.coordinates["density_form"],
                                                 r.coordinates["neighbours"]))]
    removed = [r.result["initial_conditions"]["removed_medium_particles"]
               for r in database.runs("table2")]
    return {"rows": rows,
            "removed": {"min": min(removed), "max": max(removed)} if removed else None}
