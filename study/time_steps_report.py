#!/usr/bin/python3
"""results/time_steps.md from the time-step database (`make time-steps`).

  time_steps_report.py --db results/time_steps/remora.sqlite --out results/time_steps.md

Campaigns read: time_steps (the Table 2 x1 cells, global against individual steps, three
seeds), time_steps_sedov and time_steps_sod. Every number is computed here from the runs'
result records.
"""
import math

import numpy as np

from remora_study import loading, markdown
from remora_study.markdown import g, table

STEPPINGS = ("global", "individual")


def by_stepping(runs, key):
    """{key(run): {stepping: run}}."""
    grouped = {}
    for run in runs:
        grouped.setdefault(key(run), {})[run.coordinates["time_steps"]] = run
    return grouped


def cost(run):
    return run.result["wall_time_s"], run.result["particle_updates"], run.result["steps"]


def drag_section(database):
    runs = database.runs("time_steps")
    if not runs:
        raise SystemExit("no time_steps runs in the database (run `make time-steps`)")
    pairs = by_stepping(runs, lambda run: (run.coordinates["mach"], run.coordinates["seed"]))
    rows, speedups = [], {}
    for (regime, seed), pair in sorted(pairs.items()):
        if set(pair) != set(STEPPINGS):
            continue
        (wall_g, updates_g, steps_g), (wall_i, updates_i, steps_i) = (
            cost(pair[s]) for s in STEPPINGS)
        r_g, r_i = (pair[s].drag["r_eff"] for s in STEPPINGS)
        estimators = "/".join(dict.fromkeys(pair[s].drag["estimator"] for s in STEPPINGS))
        early_g, early_i = (pair[s].drag["early_radius"] for s in STEPPINGS)
        early_change = 100.0 * (early_i / early_g - 1.0) if early_g and early_i else math.nan
        change = 100.0 * (r_i / r_g - 1.0) if r_g and r_i else math.nan
        speedups.setdefault(regime, []).append((wall_g / wall_i, updates_g / updates_i, change))
        rows.append([loading.REGIMES[regime], seed, steps_g, steps_i, g(updates_g / updates_i),
                     g(wall_g), g(wall_i), g(wall_g / wall_i), g(r_g, 4), g(r_i, 4),
                     f"{change:+.2f}%", estimators, f"{early_change:+.2f}%"])
    lines = ["## The drag scene: Table 2 x1 cells to 1.5 Gyr\n",
             "Steps: global steps, and sub-steps with individual steps. Updates: the ratio of "
             "particle updates (force evaluations), global over individual. Wall: seconds, one "
             "job at a time. R_eff: the documented estimator (README, 'The drag scene'), Mpc; "
             "the estimator column names it, global/individual where the two differ. R0 change: "
             "the early-time radius of the two runs, the one estimator every run reports.\n",
             table(["Mach", "seed", "steps global", "sub-steps individual", "update ratio",
                    "wall global", "wall individual", "speed-up", "R_eff global",
                    "R_eff individual", "R_eff change", "estimator", "R0 change"], rows)]
    summary = []
    for regime, values in speedups.items():
        wall, updates, change = (np.array(column) for column in zip(*values))
        summary.append([loading.REGIMES[regime], len(values), g(np.mean(wall)),
                        f"{g(wall.min())}–{g(wall.max())}", g(np.mean(updates)),
                        f"{np.mean(np.abs(change)):.2f}%"])
    lines += ["Per regime (mean over seeds):\n",
              table(["Mach", "seeds", "speed-up", "range", "update ratio", "mean |R_eff change|"],
                    summary)]
    return "\n".join(lines), speedups


def shock_section(database, campaign, title, extra):
    pairs = by_stepping(database.runs(campaign), lambda run: 0).get(0, {})
    if set(pairs) != set(STEPPINGS):
        return f"## {title}\n\nNot in the database.\n"
    rows = []
    for stepping in STEPPINGS:
        run = pairs[stepping]
        wall, updates, steps = cost(run)
        rows.append([stepping, steps, g(updates), g(wall),
                     g(run.result["conservation"]["energy_relative_drift"], 2)] + extra(run))
    ratio = cost(pairs["global"])[0] / cost(pairs["individual"])[0]
    updates = cost(pairs["global"])[1] / cost(pairs["individual"])[1]
    header = ["steps", "(sub-)steps", "particle updates", "wall s", "energy drift"]
    header += ["L1 ρ", "L1 v", "L1 P"] if campaign.endswith("sod") else []
    return (f"## {title}\n\n" + table(header, rows) +
            f"\nSpeed-up {g(ratio)}, update ratio {g(updates)}.\n")


def sod_errors(run):
    errors = run.result["shock_tube"]
    return [g(errors["l1_density"]), g(errors["l1_velocity"]), g(errors["l1_pressure"])]


READING = """## Reading the tables

- The update ratio is the ceiling on the speed-up: it counts how many fewer smoothing-length
  solves, density sums and force sums individual steps make. Where it is near 1 (the subsonic
  clump, the Sod tube) the particles' limits lie within a factor of two of one another, every
  particle shares a bin, and individual steps cost what global ones do.
- The wall-time speed-up falls short of the update ratio because some work per sub-step is
  still done for every particle: the drift and prediction, the Verlet list's coverage check,
  and above all the list's rebuild, a cell search over every particle whenever any particle has
  moved by its skin (the rebuild count is set by the physical time, not by the number of
  sub-steps).
- R_eff is the documented estimator. Where the Eq. 8 fit is judged unphysical in one run and
  not in the other, the estimator differs and so does R_eff; the early-time radius R0 is the
  like-for-like comparison.
"""


def main():
    arguments = markdown.report_arguments(__doc__)
    database = loading.Database(arguments.db)
    drag, _ = drag_section(database)
    versions = sorted({run.solver_version for campaign in
                       ("time_steps", "time_steps_sedov", "time_steps_sod")
                       for run in database.runs(campaign)})
    text = ["# Individual time steps against global ones\n",
            "Generated by `make time-steps` (study/time_steps_report.py) from "
            f"{arguments.db}; solver {', '.join(versions)}. Individual steps: power-of-two "
            "bins in blocks, each particle's the longest its own limits allow, within two "
            "bins (a factor of 4) of its neighbours' (Saitoh & Makino 2009), "
            "`integrator.time_steps` in the scene.\n",
            drag,
            shock_section(database, "time_steps_sedov", "Sedov blast (32 768 particles, "
                          "t = 0.05)", lambda run: []),
            shock_section(database, "time_steps_sod", "Sod tube (26 244 particles, t = 0.2)",
                          sod_errors),
            READING]
    with open(arguments.out, "w") as out:
        out.write("\n".join(text))


if __name__ == "__main__":
    main()
