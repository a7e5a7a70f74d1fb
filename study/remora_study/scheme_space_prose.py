"""The Markdown of "What sets the drag", filled from scheme_space_analysis.py's data into a
markdown.Document: the same section in results/REPORT.md and results/scheme_space.md. Its
tornado chart is drawn by scheme_space.py; here it is only linked. No number is computed here.
"""
import math
import os

from remora_study.markdown import g, table, table_title

TORNADO = "scheme_space_tornado.png"

EMPTY = "No scheme-space runs in the database (`make scheme-space`).\n"
CROSS_NOT_RUN = ("The cross of the two most influential switches has not been run "
                 "(`campaign run scheme_space_cross.json`).\n")
TABLES_NOT_RUN = "The 18 cells have not been run (`campaign run scheme_space_tables.json`).\n"
# Whether a remedy removes the excess, as the subsonic table says it.
REMEDY_VERDICT = {"baseline": "—", "removes": "yes", "keeps": "no"}


def spread_text(spread, digits=3):
    """A mean ± scatter from (mean, scatter); the mean alone for one value; a dash for none."""
    if spread is None:
        return "—"
    mean, scatter = spread
    return f"{g(mean, digits)} ± {g(scatter, 2)}" if not math.isnan(scatter) else g(mean, digits)


def change_text(change):
    """A paired change (percent) with its standard error where there is one."""
    mean, error = change
    if math.isnan(mean):
        return "—"
    return f"{mean:+.1f}%" + (f" ± {error:.1f}" if not math.isnan(error) else "")


def one_at_a_time(document, regimes):
    document.add("### Each switch alone\n")
    document.add("R_eff over the three clump positions (mean ± sample scatter); the change is "
                 "paired by position (mean ± standard error); wall time relative to the paper's "
                 "default at the same positions. Campaign `scheme_space.json`.\n")
    for regime in regimes:
        document.add(f"Mach {regime['mach']}:\n")
        document.add(table(["switch", "R_eff (Mpc)", "ΔR_eff", "R_eff/h_ij", "h_hot (Mpc)",
                            "clump r_½ (kpc)", "wall ×"],
                           [[r["label"], spread_text(r["r_eff"], 4),
                             "—" if r["change"] is None else change_text(r["change"]),
                             spread_text(r["r_eff_over_h_ij"]), g(r["h_hot"], 3),
                             g(r["clump_half_mass_kpc"], 3),
                             "—" if r["wall"] is None else g(r["wall"], 3)]
                            for r in regime["rows"]]))


def cross(document, data):
    if data["verdict"] == "not_run":
        document.add(CROSS_NOT_RUN)
        return
    document.add("### The two most influential, crossed\n")
    document.add("Mean |ΔR_eff| over the three regimes, largest first: " + ", ".join(
        f"{entry['label']} {entry['mean_change']:.1f}%" for entry in data["ranking"]) +
        ". The cross takes the first and the next that changes another part of the scheme "
        "(grad-h terms are a variant of the split form, and kernel averaging shares its "
        "two-kernel gradient).\n")
    document.add(f"A = {data['a']}, B = {data['b']} (campaign `scheme_space_cross.json`). "
                 "'A × B alone' multiplies the single changes: the difference is their "
                 "interaction.\n")
    document.add(table(["regime", "ΔR_eff A", "ΔR_eff B", "ΔR_eff A+B", "A × B alone",
                        "R_eff A+B (Mpc)"],
                       [[f"Mach {r['mach']}", change_text(r["a"]), change_text(r["b"]),
                         change_text(r["both"]), f"{r['product']:+.1f}%",
                         spread_text(r["r_eff_both"], 4)] for r in data["rows"]]))


def closest(document, data):
    document.add("### Closest to the paper\n")
    document.add("First a screen on the x1 cells: every combination run in all three regimes, "
                 "ranked by the rms of log(R_eff / paper) over Mach 1/3, 1 and 2 (the paper's "
                 "x1 value the mean of its Table 2 and Table 3 rows).\n")
    document.add(table(["combination", "rms", "Mach 1/3", "Mach 1", "Mach 2"],
                       [[entry["label"], f"{100 * entry['rms']:.1f}%"] +
                        [f"{100 * r:+.0f}%" for r in entry["residuals"]]
                        for entry in data["screen"]]))
    if data["verdict"] == "tables_not_run":
        document.add(TABLES_NOT_RUN)
        return
    document.add("Then the paper's 18 cells (Tables 2 and 3 at one realisation, campaign "
                 "`scheme_space_tables.json`) for the paper's default and for the combination "
                 "the screen put first when the campaign was written. Residual: "
                 "remora / paper − 1.\n")
    for combination in data["combinations"]:
        document.add(f"{combination['label']}: rms of log(R_eff / paper) over "
                     f"{combination['cells']} cells **{100 * combination['rms']:.1f}%**, mean "
                     f"{100 * combination['mean']:+.1f}%.\n")
        document.add(table(["table", "regime", "medium", "R_eff (Mpc)", "paper", "residual"],
                           [[table_title(r["table"]), f"Mach {r['mach']}", f"×{r['factor']:g}",
                             g(r["r_eff"], 3), r["paper"], f"{100 * r['residual']:+.0f}%"]
                            for r in combination["rows"]]))
    best = data["best"]
    document.add(f"Closest over the {best['cells']} cells: **{best['label']}** "
                 f"(rms {100 * best['rms']:.1f}%), against " +
                 ", ".join(f"{c['label']} {100 * c['rms']:.1f}%" for c in data["others"]) +
                 ". Each cell is one realisation; the clump positions of the x1 runs scatter "
                 f"R_eff by {100 * data['position_scatter']:.1f}% (rms over regimes and "
                 "switches), so differences in the rms smaller than that are not resolved.\n")


def subsonic(document, data):
    document.add("### Does a remedy remove the excess subsonic drag?\n")
    document.add("The excess is R_eff/h_ij at Mach 1/3 over R_eff/h_ij at Mach 1, paired by "
                 "clump position: a drag set by h_ij alone would give 1. The paper's x1 rows "
                 f"give {data['paper']:.2f}, remora's default {data['default']:.2f}. A remedy "
                 "removes the excess when its ratio is 1 or below within two standard errors; "
                 "'share removed' is 1 − (ratio − 1)/(default − 1). Each remedy also with the "
                 "clump's 1e4 K floor (campaign `scheme_space_remedies.json`), which phase "
                 "decoupling presumes: without it the clump heats above the decoupling's cold "
                 "threshold. Cost: wall time relative to the paper's default over the three "
                 "regimes.\n")
    document.add(table(["scheme", "excess (M1/3 : M1)", "R/h_ij Mach 1/3", "R/h_ij Mach 1",
                        "removes it", "share removed", "wall ×"],
                       [[r["label"], f"{r['excess'][0]:.2f} ± {r['excess'][1]:.2f}",
                         spread_text(r["ratio_subsonic"]), spread_text(r["ratio_sonic"]),
                         REMEDY_VERDICT[r["verdict"]],
                         "—" if r["share_removed"] is None else f"{r['share_removed']:.0%}",
                         g(r["wall"], 3)] for r in data["rows"]]))


def section(document, data):
    """The section into the document; the tornado chart linked from the document's figures."""
    document.add("## What sets the drag\n")
    if data["verdict"] == "empty":
        document.add(EMPTY)
        return
    document.add("Each SPH choice of issue 10, switched alone from the paper's default in the "
                 "three x1 regimes, free deceleration to 1.5 Gyr, three clump positions in one "
                 "glass; then the two that moved R_eff most, crossed; then the closest "
                 "combination over the paper's 18 cells. Solver versions (distinct runs): " +
                 ", ".join(f"{version} ({count})" for version, count in data["versions"].items())
                 + ".\n")
    chart = os.path.relpath(document.figures / TORNADO, document.out.parent)
    document.add(f"![What sets the drag: tornado chart]({chart})\n")
    document.add("The switch that moves R_eff most: " + "; ".join(
        f"Mach {mach}: **{best['label']}** ({change_text(best['change'])})"
        for mach, best in data["most_influential"].items()) + ".\n")
    one_at_a_time(document, data["one_at_a_time"])
    cross(document, data["cross"])
    closest(document, data["closest"])
    subsonic(document, data["subsonic"])
