#!/usr/bin/python3
"""What sets the drag (issue 10): the scheme-space campaigns' database as a report section, a
tornado chart and results/scheme_space.md (`make scheme-space`).

  scheme_space.py --db results/scheme_space/remora.sqlite --out results/scheme_space.md \
      --figures results/figures [--report results/REPORT.md]

With --report, the same section also replaces the report's "What sets the drag" (or is put
before its closing "Generated" line), so that the report need not be regenerated from the
study's database, and its runs, to gain it; report.py makes the same section when it is.

Campaigns read (campaign/specs/):
- scheme_space: the three x1 regimes, each switch one at a time from the paper's default, at
  three clump positions;
- scheme_space_cross: the two switches that moved R_eff most, crossed;
- scheme_space_remedies: the three remedies with and without the clump's 1e4 K floor;
- scheme_space_tables: the paper's default and the combination closest to the paper's x1
  cells over the five media of Tables 2 and 3 (the paper's 18 cells).
report.py includes the same section in results/REPORT.md. Every number is computed here from
the runs' result records; the paper's values come from campaign/specs/paper/.
"""
import json
import math
import os
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

import study
from study import g, table

REGIME_ORDER = ["mach_1/3", "mach_1", "mach_2"]
SPECS = study.PAPER_DIRECTORY.parent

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
    return json.dumps(settings, sort_keys=True)


def label_of(settings):
    if not settings:
        return "paper's default"
    return " + ".join(FIELD_LABELS.get(pointer, lambda v, p=pointer: f"{p} = {v}")(value)
                      for pointer, value in sorted(settings.items()))


class SchemeSpace:
    """The runs of the three campaigns, by regime, scheme combination and realisation."""

    def __init__(self, database):
        self.runs = {}  # (regime, combination key) -> {realisation: run}
        self.settings = {}  # combination key -> settings
        # The one-at-a-time campaign's switches, in its spec's order.
        spec = json.loads((SPECS / "scheme_space.json").read_text())
        switch_axis = next(axis for axis in spec["axes"] if axis["name"] == "switch")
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
        cross = json.loads((SPECS / "scheme_space_cross.json").read_text())
        self.cross_keys = [key_of(settings_of(value)) for axis in cross["axes"]
                           if axis["path"] == "settings" for value in axis["values"]
                           if value != "paper"]
        self.crossed = bool(database.runs("scheme_space_cross"))

    def add(self, run, settings, realisation):
        key = key_of(settings)
        self.settings[key] = settings
        self.runs.setdefault((run.coordinates["mach"], key), {})[realisation] = run

    def cell(self, regime, key):
        return self.runs.get((regime, key), {})

    def paired(self, regime, key, value, baseline=None):
        """value(run) / value(baseline run) over the realisations both have."""
        baseline = self.cell(regime, key_of({}) if baseline is None else baseline)
        cell = self.cell(regime, key)
        return [value(cell[r]) / value(baseline[r]) for r in sorted(cell) if r in baseline]


def r_eff(run):
    return run.drag["r_eff"]


def r_over_h_ij(run):
    return run.drag["r_eff_over_h_ij"]


def wall(run):
    return run.wall_time_s


def mean_pm(values, digits=3):
    if not values:
        return "—"
    mean, scatter = study.mean_and_scatter(values)
    return f"{g(mean, digits)} ± {g(scatter, 2)}" if not math.isnan(scatter) else g(mean, digits)


def change(ratios):
    """The paired change as a mean and its standard error, in percent."""
    if not ratios:
        return math.nan, math.nan
    mean, scatter = study.mean_and_scatter(ratios)
    error = scatter / math.sqrt(len(ratios)) if len(ratios) > 1 else math.nan
    return 100 * (mean - 1), 100 * error


def change_text(ratios):
    mean, error = change(ratios)
    if math.isnan(mean):
        return "—"
    return f"{mean:+.1f}%" + (f" ± {error:.1f}" if not math.isnan(error) else "")


def paper_x1(regime):
    """The paper's x1 R_eff and R_eff/h_ij for a regime: the mean of its Table 2 and Table 3
    rows, which describe the same setup."""
    values = [(float(row["r_eff_mpc"]), float(row["r_eff_over_h_ij"]))
              for name, axis in study.FACTOR_AXES.items() for row in study.paper_table(name)
              if row["mach"] == study.REGIMES[regime] and float(row[axis]) == 1]
    return tuple(float(np.mean(column)) for column in zip(*values))


def tornado(space, figures):
    """One panel per regime: the paired change of R_eff under each one-at-a-time switch."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    switches = [key for key in space.switch_order if key != key_of({})]
    figure, axes = plt.subplots(1, 3, figsize=(15, 6.5), sharex=True)
    for axis, regime in zip(axes, REGIME_ORDER):
        rows = [(change(space.paired(regime, key, r_eff)), label_of(space.settings[key]))
                for key in switches]
        rows = [row for row in rows if not math.isnan(row[0][0])]
        rows.sort(key=lambda row: abs(row[0][0]))
        means = [row[0][0] for row in rows]
        errors = [0 if math.isnan(row[0][1]) else row[0][1] for row in rows]
        colours = ["tab:red" if m > 0 else "tab:blue" for m in means]
        axis.barh(range(len(rows)), means, xerr=errors, color=colours, capsize=2)
        axis.set_yticks(range(len(rows)), [row[1] for row in rows], fontsize=8)
        axis.axvline(0, color="black", linewidth=0.8)
        axis.set_title(f"Mach {study.REGIMES[regime]}")
        axis.set_xlabel("ΔR_eff from the paper's default (%)")
    figure.suptitle("What sets the drag: each switch alone, mean of three clump positions "
                    "(error: standard error of the paired change)")
    figure.tight_layout()
    path = f"{figures}/scheme_space_tornado.png"
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return "scheme_space_tornado.png"


def one_at_a_time(space, lines):
    baseline = key_of({})
    lines.append("### Each switch alone\n")
    lines.append("R_eff over the three clump positions (mean ± sample scatter); the change is "
                 "paired by position (mean ± standard error); wall time relative to the paper's "
                 "default at the same positions. Campaign `scheme_space.json`.\n")
    for regime in REGIME_ORDER:
        rows = []
        for key in space.switch_order:
            cell = space.cell(regime, key)
            if not cell:
                continue
            runs = list(cell.values())
            costs = space.paired(regime, key, wall)
            clump = [run.result["initial_conditions"]["clump"]["half_mass_radius"] for run in runs]
            rows.append([label_of(space.settings[key]), mean_pm([r_eff(r) for r in runs], 4),
                         "—" if key == baseline else change_text(space.paired(regime, key, r_eff)),
                         mean_pm([r_over_h_ij(r) for r in runs]),
                         g(float(np.mean([r.drag["h_hot"] for r in runs])), 3),
                         g(1000 * float(np.mean(clump)), 3),
                         g(float(np.mean(costs)), 3) if costs else "—"])
        if not rows:
            continue
        lines.append(f"Mach {study.REGIMES[regime]}:\n")
        lines.append(table(["switch", "R_eff (Mpc)", "ΔR_eff", "R_eff/h_ij", "h_hot (Mpc)",
                            "clump r_½ (kpc)", "wall ×"], rows))


def most_influential(space, regime):
    """The one-at-a-time switch with the largest |ΔR_eff| in the regime, and that change."""
    best = None
    for key in space.switch_order:
        if key == key_of({}):
            continue
        mean, error = change(space.paired(regime, key, r_eff))
        if not math.isnan(mean) and (best is None or abs(mean) > abs(best[1])):
            best = (key, mean, error)
    return best


def cross_section(space, lines):
    if not space.crossed:
        lines.append("The cross of the two most influential switches has not been run "
                     "(`campaign run scheme_space_cross.json`).\n")
        return
    a, b = space.cross_keys[:2]
    both = key_of({**space.settings[a], **space.settings[b]})
    lines.append("### The two most influential, crossed\n")
    ranking = sorted(((np.mean([abs(change(space.paired(regime, key, r_eff))[0])
                                for regime in REGIME_ORDER]), key)
                      for key in space.switch_order if key != key_of({})), reverse=True)
    lines.append("Mean |ΔR_eff| over the three regimes, largest first: " + ", ".join(
        f"{label_of(space.settings[key])} {value:.1f}%" for value, key in ranking[:5]) +
        ". The cross takes the first and the next that changes another part of the scheme "
        "(grad-h terms are a variant of the split form, and kernel averaging shares its "
        "two-kernel gradient).\n")
    lines.append(f"A = {label_of(space.settings[a])}, B = {label_of(space.settings[b])} "
                 "(campaign `scheme_space_cross.json`). 'A × B alone' multiplies the single "
                 "changes: the difference is their interaction.\n")
    rows = []
    for regime in REGIME_ORDER:
        ratio = {k: space.paired(regime, k, r_eff) for k in (a, b, both)}
        if not all(ratio.values()):
            continue
        product = 100 * (np.mean(ratio[a]) * np.mean(ratio[b]) - 1)
        rows.append([f"Mach {study.REGIMES[regime]}", change_text(ratio[a]),
                     change_text(ratio[b]), change_text(ratio[both]), f"{product:+.1f}%",
                     mean_pm([r_eff(r) for r in space.cell(regime, both).values()], 4)])
    lines.append(table(["regime", "ΔR_eff A", "ΔR_eff B", "ΔR_eff A+B", "A × B alone",
                        "R_eff A+B (Mpc)"], rows))


def x1_residuals(space, key):
    """log(remora / paper) of R_eff in the three x1 regimes, over the positions' mean."""
    residuals = []
    for regime in REGIME_ORDER:
        cell = space.cell(regime, key)
        if not cell:
            return None
        residuals.append(math.log(np.mean([r_eff(r) for r in cell.values()]) / paper_x1(regime)[0]))
    return residuals


def rms(values):
    return math.sqrt(float(np.mean(np.square(values))))


def closest_section(space, lines):
    lines.append("### Closest to the paper\n")
    screened = []
    for key in space.settings:
        residuals = x1_residuals(space, key)
        if residuals is not None:
            screened.append((rms(residuals), key, residuals))
    screened.sort()
    lines.append("First a screen on the x1 cells: every combination run in all three regimes, "
                 "ranked by the rms of log(R_eff / paper) over Mach 1/3, 1 and 2 (the paper's "
                 "x1 value the mean of its Table 2 and Table 3 rows).\n")
    shown = screened[:6] + [entry for entry in screened[6:] if entry[1] == key_of({})]
    rows = [[label_of(space.settings[key]), f"{100 * rms_value:.1f}%"] +
            [f"{100 * (math.exp(r) - 1):+.0f}%" for r in residuals]
            for rms_value, key, residuals in shown]
    lines.append(table(["combination", "rms", "Mach 1/3", "Mach 1", "Mach 2"], rows))
    if not space.tables:
        lines.append("The 18 cells have not been run (`campaign run scheme_space_tables.json`).\n")
        return
    lines.append("Then the paper's 18 cells (Tables 2 and 3 at one realisation, campaign "
                 "`scheme_space_tables.json`) for the paper's default and for the combination "
                 "the screen put first when the campaign was written. Residual: "
                 "remora / paper − 1.\n")
    media = {key_of({}): "x1"}
    for runs in space.tables.values():
        for _, medium in runs:
            media.setdefault(medium, medium_label(json.loads(medium)))
    totals = {}
    for key, runs in space.tables.items():
        rows, residuals = [], []
        for name, axis in study.FACTOR_AXES.items():
            for paper in study.paper_table(name):
                regime = next(r for r, label in study.REGIMES.items() if label == paper["mach"])
                factor = float(paper[axis])
                medium = key_of(medium_settings(name, factor))
                run = runs.get((regime, medium))
                if run is None:
                    continue
                residual = r_eff(run) / float(paper["r_eff_mpc"]) - 1
                residuals.append(math.log(1 + residual))
                rows.append([study.table_title(name), f"Mach {paper['mach']}", f"×{factor:g}",
                             g(r_eff(run), 3), paper["r_eff_mpc"], f"{100 * residual:+.0f}%"])
        totals[key] = (rms(residuals), len(residuals))
        lines.append(f"{label_of(space.settings[key])}: rms of log(R_eff / paper) over "
                     f"{len(residuals)} cells **{100 * rms(residuals):.1f}%**, mean "
                     f"{100 * float(np.mean(residuals)):+.1f}%.\n")
        lines.append(table(["table", "regime", "medium", "R_eff (Mpc)", "paper", "residual"],
                           rows))
    best = min(totals, key=lambda key: totals[key][0])
    scatter = position_scatter(space)
    lines.append(f"Closest over the {totals[best][1]} cells: **{label_of(space.settings[best])}** "
                 f"(rms {100 * totals[best][0]:.1f}%), against "
                 + ", ".join(f"{label_of(space.settings[key])} {100 * value[0]:.1f}%"
                             for key, value in totals.items() if key != best)
                 + f". Each cell is one realisation; the clump positions of the x1 runs scatter "
                 f"R_eff by {100 * scatter:.1f}% (rms over regimes and switches), so differences "
                 "in the rms smaller than that are not resolved.\n")


def position_scatter(space):
    """The rms relative scatter of R_eff between clump positions, over every x1 cell with three."""
    relative = []
    for cell in space.runs.values():
        values = [r_eff(run) for run in cell.values()]
        if len(values) == 3:
            mean, scatter = study.mean_and_scatter(values)
            relative.append(scatter / mean)
    return rms(relative) if relative else math.nan


def base_medium():
    """The medium of scheme_space_tables.json's base scene: (particles, overdensity)."""
    spec_file = SPECS / "scheme_space_tables.json"
    spec = json.loads(spec_file.read_text())
    scene = json.loads((spec_file.parent / spec["base_scene"]).read_text())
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


def medium_label(settings):
    return ", ".join(f"{pointer.rsplit('/', 1)[1]} {value:g}" for pointer, value in settings.items())


def excess_ratios(space, key):
    """R_eff/h_ij at Mach 1/3 over R_eff/h_ij at Mach 1, paired by clump position."""
    low, high = space.cell("mach_1/3", key), space.cell("mach_1", key)
    return [r_over_h_ij(low[p]) / r_over_h_ij(high[p]) for p in sorted(low) if p in high]


def is_remedy_row(settings):
    """The paper's default, the floor, and each remedy alone or with the floor."""
    rest = {p: v for p, v in settings.items() if FLOOR.get(p) != v}
    return len(rest) <= 1 and all(pointer in REMEDY_FIELDS for pointer in rest)


def subsonic_section(space, lines):
    lines.append("### Does a remedy remove the excess subsonic drag?\n")
    paper = paper_x1("mach_1/3")[1] / paper_x1("mach_1")[1]
    default = excess_ratios(space, key_of({}))
    default_excess = float(np.mean(default)) - 1 if default else math.nan
    lines.append("The excess is R_eff/h_ij at Mach 1/3 over R_eff/h_ij at Mach 1, paired by clump "
                 "position: a drag set by h_ij alone would give 1. The paper's x1 rows give "
                 f"{paper:.2f}, remora's default {default_excess + 1:.2f}. A remedy removes the "
                 "excess when its ratio is 1 or below within two standard errors; 'share "
                 "removed' is 1 − (ratio − 1)/(default − 1). Each remedy also with the clump's "
                 "1e4 K floor (campaign `scheme_space_remedies.json`), which phase decoupling "
                 "presumes: without it the clump heats above the decoupling's cold threshold. "
                 "Cost: wall time relative to the paper's default over the three regimes.\n")
    rows = []
    keys = sorted((key for key in space.settings if is_remedy_row(space.settings[key])),
                  key=lambda key: (len(space.settings[key]), label_of(space.settings[key])))
    for key in keys:
        settings = space.settings[key]
        ratios = excess_ratios(space, key)
        if not ratios:
            continue
        mean, scatter = study.mean_and_scatter(ratios)
        error = scatter / math.sqrt(len(ratios)) if len(ratios) > 1 else 0.0
        verdict = "—" if not settings else ("yes" if mean - 2 * error <= 1 else "no")
        removed = "—" if not settings else f"{1 - (mean - 1) / default_excess:.0%}"
        costs = [c for regime in REGIME_ORDER for c in space.paired(regime, key, wall)]
        rows.append([label_of(settings), f"{mean:.2f} ± {error:.2f}",
                     mean_pm([r_over_h_ij(r) for r in space.cell("mach_1/3", key).values()]),
                     mean_pm([r_over_h_ij(r) for r in space.cell("mach_1", key).values()]),
                     verdict, removed, g(float(np.mean(costs)), 3)])
    lines.append(table(["scheme", "excess (M1/3 : M1)", "R/h_ij Mach 1/3", "R/h_ij Mach 1",
                        "removes it", "share removed", "wall ×"], rows))


def versions(space):
    """{solver version: how many distinct runs it made}."""
    runs = {run.job_id: run for cell in space.runs.values() for run in cell.values()}
    runs.update({run.job_id: run for table in space.tables.values() for run in table.values()})
    counts = {}
    for run in runs.values():
        counts[run.solver_version] = counts.get(run.solver_version, 0) + 1
    return counts


def section(space, figures, out, heading="##"):
    """The "What sets the drag" section of a SchemeSpace as Markdown lines, for a document
    written to out."""
    lines = [f"{heading} What sets the drag\n"]
    if not space.runs:
        lines.append("No scheme-space runs in the database (`make scheme-space`).\n")
        return lines
    lines.append("Each SPH choice of issue 10, switched alone from the paper's default in the "
                 "three x1 regimes, free deceleration to 1.5 Gyr, three clump positions in one "
                 "glass; then the two that moved R_eff most, crossed; then the closest "
                 "combination over the paper's 18 cells. Solver versions (distinct runs): "
                 + ", ".join(f"{version} ({count})"
                             for version, count in sorted(versions(space).items())) + ".\n")
    chart = Path(figures) / tornado(space, figures)
    lines.append(f"![What sets the drag: tornado chart]({os.path.relpath(chart, Path(out).parent)})"
                 "\n")
    summary = []
    for regime in REGIME_ORDER:
        best = most_influential(space, regime)
        if best:
            summary.append(f"Mach {study.REGIMES[regime]}: **{label_of(space.settings[best[0]])}"
                           f"** ({change_text(space.paired(regime, best[0], r_eff))})")
    lines.append("The switch that moves R_eff most: " + "; ".join(summary) + ".\n")
    one_at_a_time(space, lines)
    cross_section(space, lines)
    closest_section(space, lines)
    subsonic_section(space, lines)
    return lines


HEADING = "## What sets the drag"


def splice(report, lines):
    """The report's text with its "What sets the drag" section replaced by lines."""
    text = Path(report).read_text().split("\n")
    end = next((i for i, line in enumerate(text) if line.startswith("*Generated")), len(text))
    start = next((i for i, line in enumerate(text) if line == HEADING), end)
    after = next((i for i in range(start + 1, end) if text[i].startswith("## ")), end)
    stamp = (f"*This section: `results/scripts/scheme_space.py`, "
             f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC.*\n")
    return "\n".join(text[:start] + lines + [stamp] + text[after:])


def main():
    arguments = study.report_arguments(__doc__, "--figures", optional=("--report",))
    space = SchemeSpace(study.Database(arguments.db))
    lines = ["# The scheme space\n",
             "Generated by `results/scripts/scheme_space.py` from "
             f"`{arguments.db}` (`make scheme-space`); the same section is in REPORT.md.\n"]
    lines += section(space, arguments.figures, arguments.out)
    Path(arguments.out).write_text("\n".join(lines))
    if arguments.report:
        Path(arguments.report).write_text(
            splice(arguments.report, section(space, arguments.figures, arguments.report)))


if __name__ == "__main__":
    main()
