"""The analysis behind "What sets the drag" (issue 10), from the scheme-space database:
each scheme switch's paired change of R_eff, the two most influential crossed, the combination
closest to the paper and whether a remedy removes the excess subsonic drag. Returns data;
scheme_space_prose.py writes it and scheme_space.py draws its tornado chart.

Campaigns read (the campaign specs' folder):
- scheme_space: the three x1 regimes, each switch one at a time from the paper's default, at
  three clump positions;
- scheme_space_cross: the two switches that moved R_eff most, crossed;
- scheme_space_remedies: the three remedies with and without the clump's 1e4 K floor;
- scheme_space_tables: the paper's default and the combination closest to the paper's x1
  cells over the five media of Tables 2 and 3 (the paper's 18 cells).
Changes are in percent, as their keys say; R_eff in Mpc, radii in kpc where a key says so.
"""
import json
import math

import numpy as np

from remora_study import loading, measurements
from remora_study.loading import CAMPAIGN_DIRECTORY, FACTOR_AXES, REGIMES

REGIME_ORDER = ["mach_1/3", "mach_1", "mach_2"]
# How many switches the cross's ranking lists, and how many combinations the screen shows.
RANKING_SHOWN = 5
SCREEN_SHOWN = 6

# Short names for the switches' scene fields.
FIELD_LABELS = {
    "/sph/symmetrisation": lambda v: f"W̄ {v.replace('_', ' ')}",
    "/sph/force_form": lambda v: f"{v} force",
    "/sph/grad_h": lambda v: "grad-h" if v else "no grad-h",
    "/viscosity/type": lambda v: v.replace("_", "-") + " viscosity",
    "/viscosity/balsara": lambda v: "Balsara" if v else "no Balsara",
    "/viscosity/alpha_evolution/type": lambda v: "Cullen–Dehnen α" if v == "cullen_dehnen"
    else "constant α",
    "/sph/smoothing_length_rule": lambda v: f"{v}-weighted h",
    "/sph/neighbours": lambda v: f"N_SPH {v:g}",
    "/initial_conditions/clump/preparation": lambda v: {
        "adiabatic": "adiabatic clump", "temperature_floor": "1e4 K floor",
        "isothermal": "isothermal relaxation"}[v],
    "/sph/formulation": lambda v: v.replace("_", "–") + " SPH",
    "/sph/conduction/type": lambda v: "conduction" if v != "none" else "no conduction",
    "/sph/decoupling/type": lambda v: "phase decoupling" if v != "none" else "no decoupling",
}
# The modern remedies of the issue, by the field that switches each on, and the clump's floor
# they are also run with.
REMEDY_FIELDS = ["/sph/formulation", "/sph/conduction/type", "/sph/decoupling/type"]
FLOOR = {"/initial_conditions/clump/preparation": "temperature_floor"}


def settings_of(value):
    """A settings-axis value as a dict of JSON pointers ("paper" is the empty one)."""
    return {} if value == "paper" else dict(value)


def key_of(settings):
    """A combination of settings as a hashable, canonical key."""
    return json.dumps(settings, sort_keys=True)


BASELINE = key_of({})


def label_of(settings):
    """A combination's short name: its switches' labels joined by " + "."""
    if not settings:
        return "paper's default"
    return " + ".join(FIELD_LABELS.get(pointer, lambda v, p=pointer: f"{p} = {v}")(value)
                      for pointer, value in sorted(settings.items()))


def spec(name):
    return json.loads((CAMPAIGN_DIRECTORY / name).read_text())


class SchemeSpace:
    """The runs of the scheme-space campaigns, by regime, scheme combination and
    realisation (clump position)."""

    def __init__(self, database):
        self.runs = {}  # (regime, combination key) -> {realisation: run}
        self.settings = {}  # combination key -> settings
        # The one-at-a-time campaign's switches, in its spec's order.
        switch_axis = next(axis for axis in spec("scheme_space.json")["axes"]
                           if axis["name"] == "switch")
        self.switch_order = [key_of(settings_of(value)) for value in switch_axis["values"]]
        for value in switch_axis["values"]:
            self.settings[key_of(settings_of(value))] = settings_of(value)
        for run in database.runs("scheme_space"):
            self.add(run, settings_of(run.coordinates["switch"]),
                     tuple(run.coordinates["position"]))
        for campaign in ("scheme_space_cross", "scheme_space_remedies"):
            for run in database.runs(campaign):
                settings = {**settings_of(run.coordinates["first"]),
                            **settings_of(run.coordinates["second"])}
                self.add(run, settings, tuple(run.coordinates["position"]))
        self.tables = {}  # combination key -> {(regime, medium key): run}
        for run in database.runs("scheme_space_tables"):
            settings = settings_of(run.coordinates["combination"])
            medium = key_of(settings_of(run.coordinates["medium"]))
            self.settings[key_of(settings)] = settings
            self.tables.setdefault(key_of(settings), {})[(run.coordinates["mach"], medium)] = run
        # The crossed switches, as the cross's spec names them; shown once it has runs.
        self.cross_keys = [key_of(settings_of(value))
                           for axis in spec("scheme_space_cross.json")["axes"]
                           if axis["path"] == "settings" for value in axis["values"]
                           if value != "paper"]
        self.crossed = bool(database.runs("scheme_space_cross"))

    def add(self, run, settings, realisation):
        key = key_of(settings)
        self.settings[key] = settings
        self.runs.setdefault((run.coordinates["mach"], key), {})[realisation] = run

    def cell(self, regime, key):
        return self.runs.get((regime, key), {})

    def label(self, key):
        return label_of(self.settings[key])

    def paired(self, regime, key, value, baseline=BASELINE):
        """value(run) / value(baseline run) over the realisations both have."""
        baseline = self.cell(regime, baseline)
        cell = self.cell(regime, key)
        return [value(cell[r]) / value(baseline[r]) for r in sorted(cell) if r in baseline]


def r_eff(run):
    return run.drag["r_eff"]


def r_over_h_ij(run):
    return run.drag["r_eff_over_h_ij"]


def wall(run):
    return run.wall_time_s


def spread(values):
    """(mean, sample scatter) of values, or None without any."""
    return measurements.mean_and_scatter(values) if values else None


def change(ratios):
    """The paired change as a mean and its standard error, in percent (NaN without ratios;
    the error NaN for one)."""
    if not ratios:
        return math.nan, math.nan
    mean, scatter = measurements.mean_and_scatter(ratios)
    error = scatter / math.sqrt(len(ratios)) if len(ratios) > 1 else math.nan
    return 100 * (mean - 1), 100 * error


def rms(values):
    return math.sqrt(float(np.mean(np.square(values))))


def paper_x1(regime):
    """The paper's x1 R_eff and R_eff/h_ij for a regime: the mean of its Table 2 and Table 3
    rows, which describe the same setup."""
    values = [(float(row["r_eff_mpc"]), float(row["r_eff_over_h_ij"]))
              for name, axis in FACTOR_AXES.items() for row in loading.paper_table(name)
              if row["mach"] == REGIMES[regime] and float(row[axis]) == 1]
    return tuple(float(np.mean(column)) for column in zip(*values))


def tornado(space):
    """Per regime, each one-at-a-time switch's change of R_eff (percent, with its error, 0
    where there is none) and label, smallest |change| first."""
    panels = {}
    for regime in REGIME_ORDER:
        rows = [(change(space.paired(regime, key, r_eff)), space.label(key))
                for key in space.switch_order if key != BASELINE]
        rows = [row for row in rows if not math.isnan(row[0][0])]
        rows.sort(key=lambda row: abs(row[0][0]))
        panels[regime] = [{"change": mean, "error": 0 if math.isnan(error) else error,
                           "label": label} for (mean, error), label in rows]
    return panels


def most_influential(space, regime):
    """The one-at-a-time switch with the largest |ΔR_eff| in the regime, and that change."""
    best = None
    for key in space.switch_order:
        if key == BASELINE:
            continue
        mean, error = change(space.paired(regime, key, r_eff))
        if not math.isnan(mean) and (best is None or abs(mean) > abs(best[1])):
            best = (key, mean, error)
    return best


def one_at_a_time(space):
    """Per regime with runs: each switch's R_eff (Mpc) and R_eff/h_ij over the positions (mean
    and scatter), its paired change (None for the default), h_hot (Mpc), the clump's half-mass
    radius (kpc) and the wall time relative to the default (None without pairs)."""
    regimes = []
    for regime in REGIME_ORDER:
        rows = []
        for key in space.switch_order:
            runs = list(space.cell(regime, key).values())
            if not runs:
                continue
            costs = space.paired(regime, key, wall)
            clump = [run.result["initial_conditions"]["clump"]["half_mass_radius"] for run in runs]
            rows.append({"label": space.label(key), "r_eff": spread([r_eff(r) for r in runs]),
                         "change": None if key == BASELINE else change(
                             space.paired(regime, key, r_eff)),
                         "r_eff_over_h_ij": spread([r_over_h_ij(r) for r in runs]),
                         "h_hot": float(np.mean([r.drag["h_hot"] for r in runs])),
                         "clump_half_mass_kpc": 1000 * float(np.mean(clump)),
                         "wall": float(np.mean(costs)) if costs else None})
        if rows:
            regimes.append({"mach": REGIMES[regime], "rows": rows})
    return regimes


def cross(space):
    """The two most influential switches crossed: the ranking by mean |ΔR_eff| over the
    regimes, and per regime the changes under A, B and both, the product of the single
    changes (percent) and R_eff under both. Verdict "not_run" without the cross's runs."""
    if not space.crossed:
        return {"verdict": "not_run"}
    a, b = space.cross_keys[:2]
    both = key_of({**space.settings[a], **space.settings[b]})
    ranking = sorted(((np.mean([abs(change(space.paired(regime, key, r_eff))[0])
                                for regime in REGIME_ORDER]), key)
                      for key in space.switch_order if key != BASELINE), reverse=True)
    rows = []
    for regime in REGIME_ORDER:
        ratio = {k: space.paired(regime, k, r_eff) for k in (a, b, both)}
        if not all(ratio.values()):
            continue
        rows.append({"mach": REGIMES[regime], "a": change(ratio[a]), "b": change(ratio[b]),
                     "both": change(ratio[both]),
                     "product": 100 * (np.mean(ratio[a]) * np.mean(ratio[b]) - 1),
                     "r_eff_both": spread([r_eff(r) for r in space.cell(regime, both).values()])})
    return {"verdict": "run", "a": space.label(a), "b": space.label(b), "rows": rows,
            "ranking": [{"label": space.label(key), "mean_change": value}
                        for value, key in ranking[:RANKING_SHOWN]]}


def x1_residuals(space, key):
    """log(remora / paper) of R_eff in the three x1 regimes, over the positions' mean; None
    unless the combination ran in all three."""
    residuals = []
    for regime in REGIME_ORDER:
        cell = space.cell(regime, key)
        if not cell:
            return None
        residuals.append(math.log(np.mean([r_eff(r) for r in cell.values()]) / paper_x1(regime)[0]))
    return residuals


def screen(space):
    """The combinations run in all three x1 regimes ranked by the rms of log(R_eff / paper):
    the first SCREEN_SHOWN and the paper's default, with rms and per-regime residuals (as
    fractions remora / paper − 1)."""
    screened = []
    for key in space.settings:
        residuals = x1_residuals(space, key)
        if residuals is not None:
            screened.append((rms(residuals), key, residuals))
    screened.sort()
    shown = screened[:SCREEN_SHOWN] + [entry for entry in screened[SCREEN_SHOWN:]
                                       if entry[1] == BASELINE]
    return [{"label": space.label(key), "rms": value,
             "residuals": [math.exp(r) - 1 for r in residuals]}
            for value, key, residuals in shown]


def base_medium():
    """The medium of scheme_space_tables.json's base scene: (particles, overdensity)."""
    spec_file = CAMPAIGN_DIRECTORY / "scheme_space_tables.json"
    scene = json.loads((spec_file.parent / spec(spec_file.name)["base_scene"]).read_text())
    medium = scene["initial_conditions"]["medium"]
    return medium["particles"], medium["overdensity"]


def medium_settings(name, factor):
    """The settings a Table 2 or 3 medium row stands for, as scheme_space_tables.json writes
    them: the base scene's medium with its particle count (Table 2), or its count and its
    overdensity (Table 3), scaled by the factor."""
    if factor == 1:
        return {}
    particles, base_overdensity = base_medium()
    settings = {"/initial_conditions/medium/particles": round(particles * factor)}
    if name == "table3":
        # As the spec writes it: an integer where it is one.
        overdensity = base_overdensity * factor
        settings["/initial_conditions/medium/overdensity"] = (
            int(overdensity) if float(overdensity).is_integer() else overdensity)
    return settings


def paper_cells(runs):
    """A combination over the paper's 18 cells: per cell R_eff (Mpc) against the paper's
    (as the paper table writes it) and the residual remora / paper − 1, with the rms and
    mean of the log residuals."""
    rows, residuals = [], []
    for name, axis in FACTOR_AXES.items():
        for paper in loading.paper_table(name):
            regime = next(r for r, label in REGIMES.items() if label == paper["mach"])
            factor = float(paper[axis])
            run = runs.get((regime, key_of(medium_settings(name, factor))))
            if run is None:
                continue
            residual = r_eff(run) / float(paper["r_eff_mpc"]) - 1
            residuals.append(math.log(1 + residual))
            rows.append({"table": name, "mach": paper["mach"], "factor": factor,
                         "r_eff": r_eff(run), "paper": paper["r_eff_mpc"], "residual": residual})
    return {"rows": rows, "cells": len(residuals), "rms": rms(residuals),
            "mean": float(np.mean(residuals))}


def position_scatter(space):
    """The rms relative scatter of R_eff between clump positions, over every x1 cell with three."""
    relative = []
    for cell in space.runs.values():
        values = [r_eff(run) for run in cell.values()]
        if len(values) == 3:
            mean, scatter = measurements.mean_and_scatter(values)
            relative.append(scatter / mean)
    return rms(relative) if relative else math.nan


def closest(space):
    """The screen on the x1 cells, then the paper's 18 cells for each combination of
    scheme_space_tables and the closest of them, beside the scatter between clump positions
    that limits what the rms resolves. Verdict "tables_not_run" without the 18 cells."""
    data = {"screen": screen(space)}
    if not space.tables:
        return {**data, "verdict": "tables_not_run"}
    combinations = [{"label": space.label(key), **paper_cells(runs)}
                    for key, runs in space.tables.items()]
    best = min(combinations, key=lambda combination: combination["rms"])
    return {**data, "verdict": "tables_run", "combinations": combinations, "best": best,
            "others": [c for c in combinations if c is not best],
            "position_scatter": position_scatter(space)}


def excess_ratios(space, key):
    """R_eff/h_ij at Mach 1/3 over R_eff/h_ij at Mach 1, paired by clump position."""
    low, high = space.cell("mach_1/3", key), space.cell("mach_1", key)
    return [r_over_h_ij(low[p]) / r_over_h_ij(high[p]) for p in sorted(low) if p in high]


def is_remedy_row(settings):
    """The paper's default, the floor, and each remedy alone or with the floor."""
    rest = {p: v for p, v in settings.items() if FLOOR.get(p) != v}
    return len(rest) <= 1 and all(pointer in REMEDY_FIELDS for pointer in rest)


def remedy_row(space, key, default_excess):
    """A remedy's excess (mean and standard error), whether it removes the excess (within two
    standard errors of 1; "baseline" for the default), the share of the default's excess it
    removes, and its wall time relative to the default over the three regimes."""
    settings = space.settings[key]
    ratios = excess_ratios(space, key)
    mean, scatter = measurements.mean_and_scatter(ratios)
    error = scatter / math.sqrt(len(ratios)) if len(ratios) > 1 else 0.0
    costs = [c for regime in REGIME_ORDER for c in space.paired(regime, key, wall)]
    verdict = "baseline" if not settings else ("removes" if mean - 2 * error <= 1 else "keeps")
    return {"label": label_of(settings), "excess": (mean, error), "verdict": verdict,
            "share_removed": None if not settings else 1 - (mean - 1) / default_excess,
            "ratio_subsonic": spread([r_over_h_ij(r)
                                      for r in space.cell("mach_1/3", key).values()]),
            "ratio_sonic": spread([r_over_h_ij(r) for r in space.cell("mach_1", key).values()]),
            "wall": float(np.mean(costs))}


def subsonic(space):
    """Whether each remedy removes the excess subsonic drag: the paper's and the default's
    excess (R_eff/h_ij at Mach 1/3 over Mach 1) and each remedy row."""
    default = excess_ratios(space, BASELINE)
    default_excess = float(np.mean(default)) - 1 if default else math.nan
    keys = sorted((key for key in space.settings if is_remedy_row(space.settings[key])),
                  key=lambda key: (len(space.settings[key]), space.label(key)))
    return {"paper": paper_x1("mach_1/3")[1] / paper_x1("mach_1")[1],
            "default": default_excess + 1,
            "rows": [remedy_row(space, key, default_excess) for key in keys
                     if excess_ratios(space, key)]}


def versions(space):
    """{solver version: how many distinct runs it made}, sorted by version."""
    runs = {run.job_id: run for cell in space.runs.values() for run in cell.values()}
    runs.update({run.job_id: run for table in space.tables.values() for run in table.values()})
    counts = {}
    for run in runs.values():
        counts[run.solver_version] = counts.get(run.solver_version, 0) + 1
    return dict(sorted(counts.items()))


def analyse(database):
    """The section's data. Verdict "empty" (and nothing else) without scheme-space runs."""
    space = SchemeSpace(database)
    if not space.runs:
        return {"verdict": "empty"}
    influential = {}
    for regime in REGIME_ORDER:
        best = most_influential(space, regime)
        if best:
            influential[REGIMES[regime]] = {
                "label": space.label(best[0]),
                "change": change(space.paired(regime, best[0], r_eff))}
    return {"verdict": "runs", "versions": versions(space), "tornado": tornado(space),
            "most_influential": influential, "one_at_a_time": one_at_a_time(space),
            "cross": cross(space), "closest": closest(space), "subsonic": subsonic(space)}
