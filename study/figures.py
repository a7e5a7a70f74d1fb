#!/usr/bin/python3
"""The study's figures from the campaign database (`make figures`): PNGs into --out.

  figures.py --db results/remora.sqlite --out results/figures

Each figure's caption is in the report (report.py); both draw on the same data and
computations (remora_study/loading.py and measurements.py).
"""
import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from remora_study import loading, markdown, measurements  # noqa: E402

MEDIUM_LABELS = {"hot": "hot, 10$^7$ K", "very_hot": "very hot, 10$^8$ K"}
MEDIUM_COLOURS = {"hot": "tab:red", "very_hot": "tab:blue"}
# The three regimes of Table 2 as points of the Mach scan: (medium, Mach number).
REGIME_POINTS = [("very_hot", 0.33, "Mach 1/3"), ("hot", 1.0, "Mach 1"), ("hot", 2.0, "Mach 2")]


def save(figure, directory, name):
    figure.tight_layout()
    figure.savefig(directory / name, dpi=130)
    plt.close(figure)
    print(f"wrote {directory / name}")


def by_medium(points):
    media = {}
    for point in points:
        media.setdefault(point.medium, []).append(point)
    return media


def figure_drag_against_mach(points, directory):
    figure, axes = plt.subplots(figsize=(6, 4.5))
    for medium, group in by_medium(points).items():
        mach = np.array([p.mach for p in group])
        axes.errorbar(mach, [p.force for p in group], yerr=[p.force_error for p in group],
                      fmt="o", color=MEDIUM_COLOURS[medium], label=MEDIUM_LABELS[medium])
        fiducial, h_ij = measurements.fiducial_force(group)
        curve = np.geomspace(mach.min() * 0.8, mach.max() * 1.2, 100)
        axes.plot(curve, fiducial(curve), "--", color=MEDIUM_COLOURS[medium],
                  label=f"Eq. 10, R = 2 h$_{{ij}}$ = {2 * h_ij:.3f} Mpc")
    axes.set(xscale="log", yscale="log", xlabel="Mach number M = V / c$_s$",
             ylabel="drag force (dyne)", title="Drag at constant velocity")
    axes.legend(fontsize=8)
    save(figure, directory, "fig2_drag_against_mach.png")


def figure_ratio_against_mach(points, directory):
    figure, axes = plt.subplots(figsize=(6, 4.5))
    for medium, group in by_medium(points).items():
        mach = np.array([p.mach for p in group])
        ratio = np.array([p.ratio for p in group])
        error = np.array([p.ratio_error for p in group])
        axes.errorbar(mach, ratio, yerr=error, fmt="o", color=MEDIUM_COLOURS[medium],
                      label=MEDIUM_LABELS[medium])
        fit = measurements.power_law_fit(mach, ratio, error)
        curve = np.geomspace(mach.min() * 0.8, mach.max() * 1.2, 100)
        axes.plot(curve, fit.amplitude * curve ** fit.exponent, "-",
                  color=MEDIUM_COLOURS[medium],
                  label=f"{fit.amplitude:.2f}(±{fit.amplitude_error:.2f}) "
                        f"M$^{{{fit.exponent:.2f} ± {fit.exponent_error:.2f}}}$")
    axes.axhline(2.0, color="grey", lw=0.8, ls=":", label="R = 2 h$_{ij}$")
    axes.set(xscale="log", yscale="log", xlabel="Mach number M", ylabel="R$_{eff}$ / h$_{ij}$",
             title="Effective radius in units of h$_{ij}$")
    axes.legend(fontsize=8)
    save(figure, directory, "fig3_reff_over_hij_against_mach.png")


def regime_runs(points):
    found = []
    for medium, mach, label in REGIME_POINTS:
        candidates = [p for p in points if p.medium == medium and abs(p.mach - mach) < 0.05]
        if candidates:
            found.append((candidates[0], label))
    return found


def figure_temperature_change(points, directory):
    runs = regime_runs(points)
    figure, axes = plt.subplots(1, len(runs), figsize=(4.6 * len(runs), 3.8), squeeze=False)
    for ax, (point, label) in zip(axes[0], runs):
        data = measurements.clump_frame(point.run.snapshot(-1))
        temperature = point.run.medium_temperature
        x, y, change = measurements.slice_map(data, data["TemperatureChange"] / temperature,
                                       (-1.2, 0.5), (-0.6, 0.6))
        limit = max(np.nanpercentile(np.abs(change), 99), 1e-3)
        image = ax.imshow(change.T, origin="lower", extent=(x[0], x[-1], y[0], y[-1]),
                          cmap="coolwarm", vmin=-limit, vmax=limit)
        ax.plot(0, 0, "k*", ms=8)
        ax.set(xlabel="x − x$_{clump}$ (Mpc)", ylabel="y − y$_{clump}$ (Mpc)",
               title=f"{label} ({point.medium.replace('_', ' ')}, M = {point.mach:.2f})")
        figure.colorbar(image, ax=ax, label=f"ΔT / T$_{{medium}}$ ({temperature:.0e} K)",
                        shrink=0.8)
    save(figure, directory, "fig4_temperature_change.png")


def figure_flow(points, directory):
    runs = regime_runs(points)
    figure, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 4), squeeze=False)
    for ax, (point, label) in zip(axes[0], runs):
        data = measurements.clump_frame(point.run.snapshot(-1))
        offset, velocity = data["offset"], data["relative_velocity"]
        shown = ~data["clump"] & (np.abs(offset[:, 2]) < 0.5 * data["h_hot"]) & \
            (np.abs(offset[:, 0]) < 0.5) & (np.abs(offset[:, 1]) < 0.5)
        # An arrow as long as 0.1 Mpc is the clump's speed.
        ax.quiver(offset[shown, 0], offset[shown, 1], velocity[shown, 0], velocity[shown, 1],
                  angles="xy", scale_units="xy", scale=point.run.drag["initial_speed"] / 0.1,
                  width=0.004, color="k")
        ax.plot(offset[data["clump"], 0], offset[data["clump"], 1], ".", color="tab:blue", ms=2)
        for radius, colour, name in ((2 * point.h_clump, "tab:orange", "2 h$_{clump}$"),
                                     (2 * point.h_hot, "tab:green", "2 h$_{hot}$")):
            ax.add_patch(plt.Circle((0, 0), radius, fill=False, color=colour, lw=1.5, label=name))
        ax.set(xlim=(-0.5, 0.5), ylim=(-0.5, 0.5), aspect="equal",
               xlabel="x − x$_{clump}$ (Mpc)", ylabel="y − y$_{clump}$ (Mpc)",
               title=f"{label}: hot gas in the clump's frame")
        ax.legend(fontsize=7, loc="upper right")
    save(figure, directory, "fig5_flow_in_clump_frame.png")


def figure_radial(points, directory):
    figure, axes = plt.subplots(figsize=(6, 4.5))
    for (point, label), colour in zip(regime_runs(points), ("tab:blue", "tab:red", "tab:purple")):
        radial = loading.read_csv(point.run.directory / "radial.csv")
        radius, correlation = measurements.rebinned(radial, 4)
        axes.plot(radius, correlation, color=colour, label=label)
        for radius, style in ((2 * point.h_ij, "--"), (2 * point.h_hot, ":")):
            axes.axvline(radius, color=colour, ls=style, lw=0.8)
    axes.axhline(1.0, color="grey", lw=0.6)
    axes.plot([], [], "k--", lw=0.8, label="2 h$_{ij}$")
    axes.plot([], [], "k:", lw=0.8, label="2 h$_{hot}$")
    axes.set(xlabel="distance from the clump's centre (Mpc)",
             ylabel="1 + ξ(r): hot particles / uniform (10 kpc shells)", xlim=(0, 0.5),
             title="Radial distribution of hot particles")
    axes.legend(fontsize=8)
    save(figure, directory, "fig6_radial_distribution.png")


def remora_run(points):
    """The scan point whose longest-trapped hot particle stayed longest, among those where it
    counts as a remora (else among all)."""
    with_path = [p for p in points if "path" in p.run.drag["remoras"]]
    remoras = [p for p in with_path if p.run.drag["remoras"]["path"]["remora"]] or with_path
    return max(remoras, key=lambda p: p.run.drag["remoras"]["path"]["longest_trap"] /
               p.run.result["time"]) if remoras else None


def figure_remora_path(points, directory):
    point = remora_run(points)
    if point is None:
        return
    path = loading.read_csv(point.run.directory / "remora_path.csv")
    figure, axes = plt.subplots(1, 2, figsize=(9, 4.2))
    for ax, (first, second) in zip(axes, (("dx_mpc", "dy_mpc"), ("dx_mpc", "dz_mpc"))):
        trace = ax.scatter(path[first], path[second], c=path["time_gyr"], s=4, cmap="viridis")
        ax.plot(path[first][path["remora"] == 1], path[second][path["remora"] == 1], ",",
                color="k")
        for radius, colour, name in ((2 * point.h_ij, "tab:orange", "2 h$_{ij}$"),
                                     (2 * point.h_hot, "tab:green", "2 h$_{hot}$")):
            ax.add_patch(plt.Circle((0, 0), radius, fill=False, color=colour, label=name))
        ax.plot(0, 0, "k*", ms=8)
        limit = max(0.35, 1.1 * np.max(np.abs(np.concatenate([path[first], path[second]]))))
        ax.set(xlim=(-limit, limit), ylim=(-limit, limit), aspect="equal",
               xlabel=f"{first[1]} − clump (Mpc)", ylabel=f"{second[1]} − clump (Mpc)")
        ax.legend(fontsize=7)
    figure.colorbar(trace, ax=axes, label="time (Gyr)", shrink=0.8)
    figure.suptitle(f"Hot particle {point.run.drag['remoras']['path']['particle_id']} in the "
                    f"clump's frame ({point.medium.replace('_', ' ')}, M = {point.mach:.2f})")
    figure.savefig(directory / "fig7_remora_path.png", dpi=130)
    plt.close(figure)
    print(f"wrote {directory / 'fig7_remora_path.png'}")


def figure_table(database, name, factor_axis, directory):
    runs = database.runs(name)
    if not runs:
        return
    paper = loading.paper_table(name)
    figure, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=False)
    grouped = loading.cells(runs, "r_eff", lambda r: r.drag["r_eff"])
    for ax, (regime, label) in zip(axes, loading.REGIMES.items()):
        factors, means, scatters, paper_values = [], [], [], []
        for coordinates, cell in sorted(grouped.items(), key=lambda item: str(item[0])):
            c = dict(coordinates)
            if c["mach"] != regime or not cell.values:
                continue
            factors.append(c[factor_axis])
            means.append(cell.mean)
            scatters.append(0.0 if math.isnan(cell.scatter) else cell.scatter)
            paper_values.append(next(float(row["r_eff_mpc"]) for row in paper
                                     if row["mach"] == label and
                                     float(row[factor_axis]) == c[factor_axis]))
        order = np.argsort(factors)
        factors = np.array(factors)[order]
        ax.errorbar(factors, np.array(means)[order], yerr=np.array(scatters)[order], fmt="o-",
                    capsize=3, label="remora (mean ± seed scatter)")
        ax.plot(factors, np.array(paper_values)[order], "s--", color="k", label="study")
        ax.set(xlabel=f"{factor_axis.replace('_', ' ')} ×f", ylabel="R$_{eff}$ (Mpc)",
               title=f"{markdown.table_title(name)}: Mach {label}")
        ax.set_xticks(factors, [f"{f:g}" for f in factors])
        ax.minorticks_off()
        ax.legend(fontsize=7)
    save(figure, directory, f"{name}_comparison.png")


def figure_cross_sections(database, directory):
    pairs = loading.profile_pairs(database)
    if not pairs:
        return
    pair = pairs[0]
    areas, maps, threshold = measurements.cross_sections(pair, -1)
    figure, axes = plt.subplots(1, 2, figsize=(9, 4.2))
    for ax, name in zip(axes, ("compact", "diffuse")):
        axis, sigma = maps[name]
        image = ax.imshow(np.log10(np.maximum(sigma.T, threshold * 1e-3)), origin="lower",
                          extent=(axis[0], axis[-1], axis[0], axis[-1]), cmap="magma")
        ax.contour(axis, axis, sigma.T, levels=[threshold], colors="c")
        ax.set(xlabel="y (Mpc)", ylabel="z (Mpc)",
               title=f"{name} clump: area {areas[name]:.4f} Mpc$^2$")
        figure.colorbar(image, ax=ax, label="log$_{10}$ Σ (M$_\\odot$ Mpc$^{-2}$)", shrink=0.8)
    save(figure, directory, "fig_cross_sections.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--db", required=True)
    parser.add_argument("--out", required=True)
    arguments = parser.parse_args()
    directory = Path(arguments.out)
    directory.mkdir(parents=True, exist_ok=True)
    database = loading.Database(arguments.db)
    points = loading.mach_points(database)
    if points:
        figure_drag_against_mach(points, directory)
        figure_ratio_against_mach(points, directory)
        figure_temperature_change(points, directory)
        figure_flow(points, directory)
        figure_radial(points, directory)
        figure_remora_path(points, directory)
    figure_table(database, "table2", "n_hot_factor", directory)
    figure_table(database, "table3", "rho_hot_factor", directory)
    figure_cross_sections(database, directory)


if __name__ == "__main__":
    main()
