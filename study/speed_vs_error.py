#!/usr/bin/python3
"""results/speed_vs_error.md and its figure from the speed database (`make speed`).

  speed_vs_error.py --db results/speed/remora.sqlite --out results/speed_vs_error.md \
      --figures results/figures

Campaigns read: table2 and table3 at one seed (throughput, cost per job, cost against N),
speed_drag (R_eff of the Mach 1 cell against the reference settings) and speed_sod (L1 errors
against the exact Riemann solution). Every number is computed here from the runs.
"""
import json
from datetime import datetime
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from remora_study import loading, markdown, measurements  # noqa: E402
from remora_study.markdown import g, table  # noqa: E402

SOD_CELLS = {9.04224537037037e-06: 12, 2.6791838134430727e-06: 18, 1.1302806712962963e-06: 24}
# Issue 20's target for Tables 2 and 3 at one seed on 2 cores, in seconds.
THROUGHPUT_TARGET_S = 180


def settings_label(value):
    if isinstance(value, str):
        return value
    return ", ".join(f"{pointer.rsplit('/', 1)[-1]} = {member}" for pointer, member in value.items())


def settings_key(value):
    return json.dumps(value, sort_keys=True)


def per_update_us(run):
    return 1e-3 * run.result["ns_per_particle_update"]


def job_span_s(database, campaigns):
    """Wall time from the first job's start to the last job's end over the campaigns."""
    placeholders = ",".join("?" * len(campaigns))
    first, last, jobs, job_time = database.connection.execute(
        "SELECT MIN(j.started_at), MAX(j.finished_at), COUNT(DISTINCT j.id), "
        "SUM(j.wall_time_s) FROM jobs j WHERE j.status = 'done' AND j.id IN "
        f"(SELECT job_id FROM campaign_jobs WHERE campaign IN ({placeholders}))",
        campaigns).fetchone()
    span = (datetime.fromisoformat(last) - datetime.fromisoformat(first)).total_seconds()
    return span, jobs, job_time


def table_runs(database):
    """The distinct jobs of table2 and table3, each once, with its medium factor."""
    seen, runs = set(), []
    for campaign, axis in loading.FACTOR_AXES.items():
        for run in database.runs(campaign):
            if run.job_id in seen:
                continue
            seen.add(run.job_id)
            runs.append((campaign if run.coordinates[axis] != 1 else "x1", run, axis))
    return runs


def cost_section(database):
    span, jobs, job_time = job_span_s(database, ["table2", "table3"])
    verdict = "met" if span <= THROUGHPUT_TARGET_S else "missed"
    lines = ["## Campaign throughput: Tables 2 and 3, one seed\n",
             f"{jobs} distinct jobs (the ×1 row is shared by both tables), two at a time: "
             f"**{span:.0f} s** from the first job's start to the last one's end "
             f"({span / 60:.1f} min); {job_time:.0f} s of job time. Target (issue 20): "
             f"≤ {THROUGHPUT_TARGET_S} s, {verdict}.\n"]
    rows, groups = [], {}
    for kind, run, axis in sorted(table_runs(database),
                                  key=lambda item: (item[1].result["particles"],
                                                    item[1].coordinates["mach"])):
        coordinates = run.coordinates
        rows.append([kind if kind == "x1" else f"{kind} ×{coordinates[axis]}",
                     loading.REGIMES[coordinates["mach"]], run.result["particles"],
                     run.result["steps"], run.result["neighbour_list_builds"],
                     g(run.wall_time_s), g(per_update_us(run))])
        for table_name in ("table2", "table3"):
            if kind in ("x1", table_name):
                groups.setdefault((table_name, coordinates["mach"]), []).append(run)
    lines.append(table(["medium", "Mach", "particles", "steps", "list builds", "wall (s)",
                        "µs per particle-update"], rows))
    lines.append("\n### Cost against N\n")
    lines.append("Job wall time fitted as N^k over the ×1, ×2 and ×5 media of each regime "
                 "(three points: the error is the fit's standard error). The expectation is "
                 "k ≈ 4/3: the cost per step ∝ N, and the number of steps ∝ 1/h ∝ N^(1/3).\n\n")
    rows = []
    for (table_name, mach), runs in sorted(groups.items()):
        particles = [run.result["particles"] for run in runs]
        k_wall, k_wall_error = measurements.power_law_exponent(particles,
                                                               [r.wall_time_s for r in runs])
        k_steps, _ = measurements.power_law_exponent(particles, [r.result["steps"] for r in runs])
        rows.append([table_name, loading.REGIMES[mach], f"{k_wall:.2f} ± {k_wall_error:.2f}",
                     f"{k_steps:.2f}"])
    lines.append(table(["table", "Mach", "k (wall ∝ N^k)", "steps ∝ N^k"], rows))
    step_exponents = [float(row[3]) for row in rows]
    lines.append(f"\nThe step count grows as N^{min(step_exponents):.2f} to "
                 f"N^{max(step_exponents):.2f}, not N^(1/3): the medium's h shrinks with N, but "
                 "the clump's h sits at the floor h_min in every run, so wherever the clump's "
                 "particles set the global step it does not shrink with the medium. The cost per "
                 "step is linear in N, so the wall time grows as about N^(1 + that).\n")
    return "\n".join(lines)


def label_axes(axes, error_label, title):
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("wall time per run (s), 1 thread")
    axes.set_ylabel(error_label)
    axes.set_title(title)
    axes.legend(fontsize=6)


def seed_error(group, reference, seed):
    """|R_eff - R_eff of the reference| / R_eff of the reference for one seed of a group."""
    run = next(run for run in group if run.coordinates["seed"] == seed)
    expected = reference[seed].drag["r_eff"]
    return abs(run.drag["r_eff"] - expected) / expected


def drag_section(database, figure_axes):
    runs = database.runs("speed_drag")
    by_settings = {}
    for run in runs:
        by_settings.setdefault(settings_key(run.coordinates["settings"]), []).append(run)
    reference = {run.coordinates["seed"]: run for run in by_settings[settings_key("reference")]}
    reference_values = [run.drag["r_eff"] for run in reference.values()]
    ref_mean, ref_scatter = measurements.mean_and_scatter(reference_values)
    paper_wall = np.mean([run.wall_time_s for run in by_settings[settings_key("paper")]])
    lines = ["## Drag: the Mach 1 cell of Table 2 (×1, free, to 1.5 Gyr)\n",
             f"Reference (Courant 0.15, h tolerance 1e-8, periodic PM+PP gravity): R_eff = "
             f"{g(ref_mean, 4)} Mpc over seeds 1–3, seed-to-seed scatter {g(ref_scatter, 2)} Mpc "
             f"({100 * ref_scatter / ref_mean:.1f}%). Each setting's error is |R_eff − R_eff of "
             "the reference with the same seed| / R_eff of the reference, averaged over its "
             "seeds; speed-up is the paper settings' mean wall time over the setting's.\n"]
    rows, points = [], []
    for key, group in by_settings.items():
        errors = [seed_error(group, reference, run.coordinates["seed"]) for run in group]
        wall = float(np.mean([run.wall_time_s for run in group]))
        label = settings_label(group[0].coordinates["settings"])
        error = float(np.mean(errors))
        points.append((label, wall, error))
        rows.append([label, len(group), g(np.mean([run.drag["r_eff"] for run in group]), 4),
                     f"{100 * error:.2f}%", g(wall), f"{paper_wall / wall:.2f}",
                     g(np.mean([per_update_us(run) for run in group]))])
    rows.sort(key=lambda row: float(row[4]))
    lines.append(table(["settings", "seeds", "R_eff (Mpc)", "error vs reference", "wall (s)",
                        "speed-up vs paper", "µs per update"], rows))
    lines.append("\nSettings run at seed 1 only are compared with the reference's seed 1, where the "
                 "paper settings differ from the reference by "
                 f"{100 * seed_error(by_settings[settings_key('paper')], reference, 1):.2f}%; "
                 "at seeds 2 and 3 the paper settings differ by "
                 f"{100 * seed_error(by_settings[settings_key('paper')], reference, 2):.2f}% and "
                 f"{100 * seed_error(by_settings[settings_key('paper')], reference, 3):.2f}%, so "
                 "one seed understates what a setting may move.\n")
    relative_scatter = ref_scatter / ref_mean
    below = sorted([p for p in points if p[2] < relative_scatter and p[0] != "reference"],
                   key=lambda p: p[1])
    if below:
        lines.append(f"\nCheapest settings with an error below the seed scatter "
                     f"({100 * relative_scatter:.1f}%): **{below[0][0]}**, {g(below[0][1])} s "
                     f"({paper_wall / below[0][1]:.2f}× the paper settings' speed).\n")
    for label, wall, error in points:
        if label == "reference":  # its own error is zero by definition: marked by its cost
            figure_axes.axvline(wall, color="black", linestyle=":", label="reference's cost")
            continue
        figure_axes.scatter(wall, error, s=18)
        figure_axes.annotate(label, (wall, error), fontsize=6)
    figure_axes.axhline(relative_scatter, color="grey", linestyle="--", label="seed scatter")
    label_axes(figure_axes, "|ΔR_eff| / R_eff (reference)", "Mach 1 drag cell")
    return "\n".join(lines)


def sod_section(database, figure_axes):
    runs = database.runs("speed_sod")
    rows, series = [], {}
    for run in sorted(runs, key=lambda r: (settings_label(r.coordinates["settings"]),
                                           r.result["particles"])):
        label = settings_label(run.coordinates["settings"])
        cells = SOD_CELLS.get(run.coordinates["cells_across"], "?")
        errors = run.result["shock_tube"]
        rows.append([label, cells, run.result["particles"], run.result["steps"],
                     g(errors["l1_density"]), g(errors["l1_velocity"]), g(errors["l1_pressure"]),
                     g(run.wall_time_s), g(per_update_us(run))])
        series.setdefault(label, []).append((run.wall_time_s, errors["l1_density"]))
    lines = ["## Sod: L1 errors against the exact solution at t = 0.2\n",
             "solver/scenes/sod.json (N_SPH = 100, Courant 0.3) at 12, 18 and 24 dense-lattice "
             "cells across the tube; 24 cells is 62 208 particles, the size of the SWIFT "
             "comparison in issue 7 (22 s on one thread).\n"]
    lines.append(table(["settings", "cells", "particles", "steps", "L1 ρ", "L1 v", "L1 P",
                        "wall (s)", "µs per update"], rows))
    for label, values in sorted(series.items()):
        values.sort()
        figure_axes.plot([v[0] for v in values], [v[1] for v in values], marker="o",
                         markersize=3, label=label)
    label_axes(figure_axes, "L1 density error", "Sod tube, 12–24 cells across")
    return "\n".join(lines)


def failures_section(database):
    rows = database.connection.execute(
        "SELECT cj.campaign, cj.coordinates_json, j.error_text FROM jobs j JOIN campaign_jobs cj "
        "ON cj.job_id = j.id WHERE j.status = 'failed' ORDER BY cj.campaign, j.id").fetchall()
    if not rows:
        return "## Failed jobs\n\nNone.\n"
    return "## Failed jobs\n\n" + table(
        ["campaign", "point", "error"],
        [[campaign, coordinates, (error or "").strip().splitlines()[0]]
         for campaign, coordinates, error in rows])


def main():
    arguments = markdown.report_arguments(__doc__, "--figures")
    database = loading.Database(arguments.db)
    figures = Path(arguments.figures)
    figures.mkdir(parents=True, exist_ok=True)
    figure, (drag_axes, sod_axes) = plt.subplots(1, 2, figsize=(11, 4.5))
    versions = sorted({version for (version,) in database.connection.execute(
        "SELECT DISTINCT solver_version FROM results")})
    sections = ["# Speed against error\n",
                f"Generated by `study/speed_vs_error.py` from `{arguments.db}` "
                "(`make speed`). Solver " + ", ".join(versions) + ". Every job ran on one "
                "thread, two jobs at a time on the project's 2-core machine.\n",
                cost_section(database), drag_section(database, drag_axes),
                sod_section(database, sod_axes),
                failures_section(database),
                "![speed against error](figures/speed_vs_error.png)\n"]
    figure.tight_layout()
    figure.savefig(figures / "speed_vs_error.png", dpi=130)
    Path(arguments.out).write_text("\n".join(sections))


if __name__ == "__main__":
    main()
