"""The Markdown of the report's "The smoothing-length rule", filled from rule_analysis.py's
data into a markdown.Document; no number is computed here."""
from remora_study.loading import SYMMETRISATIONS
from remora_study.markdown import g, pm, table, table_title
from remora_study.rule_analysis import RULES

# Each rule, and a tie, as the tables name them.
TITLES = {"neighbour_count": "neighbour count", "weighted_count": "weighted count", "tie": "tie"}
PROFILE_CLUMP_TITLES = {"eq14": "Eq. 14 clump (repulsive law, larger)",
                        "diffuse_core": "diffuse_core (same outer radius)"}

INTRODUCTION = (
    "The brief's rule, each particle's h enclosing N_SPH neighbours within 2h, is remora's "
    "default (`sph.smoothing_length_rule: neighbour_count`): h_i is half the distance to the "
    "N_SPH-th nearest other particle, floored at h_min. Until this rerun remora solved the "
    "kernel-weighted count (4π/3)(2h)³ Σ_j W(r_ij, h) = N_SPH instead (`weighted_count`, self "
    "included). The two agree in a uniform medium, and differ next to the clump, whose particles "
    "fall inside a hot particle's 2h: counted one by one there, weighted by W near its centre. "
    "N_SPH = 58 under both; each rule's campaigns are other jobs in one database.\n")


def compared_row(row):
    cells = [row["mach"], g(row["factor"]), row["study"]]
    for values in row["rules"].values():
        cells += [pm(values["mean"], values["scatter"]),
                  pm(values["ratio_mean"], values["ratio_scatter"])]
    return cells + [f"{row['difference']:+.1%}", g(row["sigmas"], 2), TITLES[row["closer"]],
                    row["seeds"]]


def tables(document, entries):
    for entry in entries:
        document.add(f"### {table_title(entry['name'])} under both rules\n")
        document.add(table(
            ["Mach", "×f", "R_eff study", "R_eff neighbour count", "R/h_ij neighbour count",
             "R_eff weighted count", "R/h_ij weighted count", "Δ (neighbour / weighted − 1)",
             "Δ in σ", "closer to the study", "seeds"],
            [compared_row(row) for row in entry["rows"]]))
    if entries:
        document.add("Which rule brings remora closer to the study, by |ln(remora / study)| of "
                     "the cell means (a tie within 1%); the rms of that log residual over each "
                     "table:\n")
        document.add(table(["table", "neighbour count closer", "weighted count closer", "ties",
                            "rms residual, neighbour count", "rms residual, weighted count"],
                           [[table_title(e["name"]), e["closer"]["neighbour_count"],
                             e["closer"]["weighted_count"], e["closer"]["tie"],
                             f"{e['rms']['neighbour_count']:.1%}",
                             f"{e['rms']['weighted_count']:.1%}"] for e in entries]))


def constant_symmetrisations(document, rows):
    document.add("### The four symmetrisations at constant velocity, Mach 1\n")
    document.add("Drag F (dyne) with its block-averaged standard error, and each method's drag "
                 "over the arithmetic mean's (kernel : arithmetic : harmonic is the ordering the "
                 "study discusses):\n")
    document.add(table(["rule"] + [f"F {m}" for m in SYMMETRISATIONS] +
                       ["kernel : arithmetic", "geometric : arithmetic", "harmonic : arithmetic"],
                       [[TITLES[row["rule"]]] +
                        [f"{force:.3g} ± {error:.2g}" for force, error in row["forces"].values()] +
                        [f"{ratio:.2f} ± {error:.2f}" for ratio, error in row["ratios"].values()]
                        for row in rows]))


def free_symmetrisations(document, rows):
    document.add("### The four symmetrisations, free (Table 2 ×1, seed 1)\n")
    document.add("R_eff (Mpc), and in brackets R_eff over the arithmetic mean's:\n")
    document.add(table(["Mach", "rule"] + SYMMETRISATIONS,
                       [[row["mach"], TITLES[row["rule"]]] +
                        [f"{g(cell[0])} ({cell[1]:.2f})" if cell else "—"
                         for cell in row["radii"].values()] for row in rows]))


def mach_scan(document, data):
    document.add("### The Mach-number scan under both rules\n")
    document.add("Power-law fits R_eff/h_ij = A M^b at constant velocity, both media together "
                 "(as in 'Drag against Mach number'):\n")
    document.add(table(["rule", "points", "A", "b", "χ²_red", "n"], [
        [TITLES[f["rule"]], f["points"],
         f"{f['fit'].amplitude:.3f} ± {f['fit'].amplitude_error:.3f}",
         f"{f['fit'].exponent:.3f} ± {f['fit'].exponent_error:.3f}",
         f"{f['fit'].reduced_chi2:.1f}", f["fit"].points] for f in data["fits"]]))
    document.add("Remoras in the scan (time-mean count after the transient, the README's rule):\n")
    document.add(table(["rule", "mean count, M < 1", "mean count, M > 1.2", "largest count"], [
        [TITLES[r["rule"]], "—" if r["below"] is None else g(r["below"], 2),
         "—" if r["above"] is None else g(r["above"], 2), r["largest"]]
        for r in data["remoras"]]))


def table2_remoras(document, rows):
    document.add("Remoras in the free Table 2 runs (the largest count a run saw, averaged over its "
                 "runs, every ×f and seed):\n")
    document.add(table(["Mach"] + [TITLES[rule] for rule in RULES],
                       [[row["mach"]] + [f"{count[0]:.1f} ({count[1]} runs)" if count else "—"
                                         for count in row["rules"].values()] for row in rows]))


def profiles(document, rows):
    document.add("### A diffuse clump, under both rules\n")
    document.add("Constant velocity, Mach 1: each clump's drag over the compact clump's of the "
                 "same seed (mean ± scatter over seeds), with the clump's half-mass and outermost "
                 "radius as placed (kpc). The study found that spreading the clump lowers the "
                 "drag.\n")
    document.add(table(["rule", "clump", "drag / compact drag", "half-mass radius (kpc)",
                        "outermost radius (kpc)", "seeds"],
                       [[TITLES[r["rule"]], PROFILE_CLUMP_TITLES[r["clump"]], pm(*r["ratio"]),
                         g(r["half_mass_kpc"], 3), g(r["outer_kpc"], 3), r["seeds"]]
                        for r in rows]))


def rule(document, data):
    document.add("## The smoothing-length rule\n")
    document.add(INTRODUCTION)
    if data["h_hot"]:
        document.add("The hot medium's mean h in the Table 2 ×1 runs (the brief: "
                     "0.100–0.105 Mpc):\n")
        document.add(table(["rule", "h_hot (Mpc)", "runs"],
                           [[TITLES[r["rule"]], pm(*r["h_hot"], digits=4), r["runs"]]
                            for r in data["h_hot"]]))
    tables(document, data["tables"])
    parts = ((constant_symmetrisations, "constant_symmetrisations"),
             (free_symmetrisations, "free_symmetrisations"), (mach_scan, "mach_scan"),
             (table2_remoras, "table2_remoras"), (profiles, "profiles"))
    for write, key in parts:
        if data[key] is not None:
            write(document, data[key])
