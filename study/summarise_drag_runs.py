#!/usr/bin/python3
"""Prints a Markdown table of drag runs: one row per run directory given on the command line,
from its result.json (R_eff and the Table 2/3 columns, every estimator, cost)."""
import json
import sys
from pathlib import Path


def number(value, digits=3):
    return "—" if value is None else f"{value:.{digits}g}"


print("| run | Mach | estimator | R_eff (Mpc) | /h_clump | /h_hot | /h_ij | Eq. 8 fit R (physical?) "
      "| R0 | median local R | fit window −30% / +30% | force (dyne) | remoras (max) | wall (s) | steps |")
print("| --- " * 15 + "|")
for directory in sys.argv[1:]:
    result = json.loads((Path(directory) / "result.json").read_text())
    drag = result["drag"]
    fit = drag.get("fit", {})
    fit_text = f"{number(fit.get('r_eff'))} ({'yes' if fit.get('physical') else 'no'})" if fit else "—"
    sensitivity = drag.get("fit_window_sensitivity", {})
    window = (f"{number(sensitivity.get('shorter'), 2)} / {number(sensitivity.get('longer'), 2)}"
              if sensitivity else "—")
    force = drag.get("force")
    force_text = f"{force['mean']:.3g} ± {force['standard_error']:.2g}" if force else "—"
    print(f"| {result['scene']} | {drag['mach']:.2f} | {drag['estimator']} | {number(drag['r_eff'])} "
          f"| {number(drag['r_eff_over_h_clump'])} | {number(drag['r_eff_over_h_hot'])} "
          f"| {number(drag['r_eff_over_h_ij'])} | {fit_text} | {number(drag.get('early_radius'))} "
          f"| {number(drag.get('local_radius_median'))} | {window} | {force_text} "
          f"| {drag['remoras']['max']} | {result['wall_time_s']:.1f} | {result['steps']} |")
