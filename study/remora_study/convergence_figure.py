"""The convergence section's figures, from convergence_analysis.py's cells: R_eff over the
clump's outermost radius across the plane of the two resolutions, one panel per regime; and
R_eff against each resolution axis, with the fits."""
import matplotlib
import matplotlib.ticker
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

from remora_study.convergence_analysis import SPHERE_FACTOR  # noqa: E402
from remora_study.loading import REGIMES  # noqa: E402


def plane(data, path):
    """Writes the figure to path: each cell a square coloured by R_eff/R_out (log scale) and
    labelled with it, ringed where R_eff is within SPHERE_FACTOR of the solid sphere's drag
    radius; a cell not run is left blank."""
    cells = data["cells"]
    factors = sorted({c.n_hot_factor for c in cells})
    counts = sorted({c.clump_particles for c in cells} | {6400})
    ratios = [c.r_eff / c.outer_radius for c in cells]
    norm = LogNorm(vmin=min(ratios), vmax=max(ratios))
    figure, axes = plt.subplots(1, len(REGIMES), figsize=(4.2 * len(REGIMES), 3.8),
                                sharey=True, constrained_layout=True)
    for axis, regime in zip(axes, REGIMES):
        axis.set_title(f"Mach {REGIMES[regime]}")
        for c in (c for c in cells if c.regime == regime):
            x, y = factors.index(c.n_hot_factor), counts.index(c.clump_particles)
            ratio = c.r_eff / c.outer_radius
            colour = plt.cm.viridis(norm(ratio))
            axis.add_patch(plt.Rectangle((x - 0.5, y - 0.5), 1, 1, color=colour))
            axis.text(x, y, f"{ratio:.2g}", ha="center", va="center", fontsize=8,
                      color="white" if norm(ratio) < 0.6 else "black")
            sphere = c.sphere_radius(data["drag"][regime]["value"])
            if c.r_eff <= SPHERE_FACTOR * sphere:
                axis.add_patch(plt.Circle((x, y), 0.42, fill=False, color="red", lw=1.5))
        axis.set_xlim(-0.5, len(factors) - 0.5)
        axis.set_ylim(-0.5, len(counts) - 0.5)
        axis.set_xticks(range(len(factors)), [f"×{f:g}" for f in factors])
        axis.set_yticks(range(len(counts)), [str(n) for n in counts])
        axis.set_xlabel("hot particle number density (n_hot_factor)")
        axis.set_aspect("equal")
    axes[0].set_ylabel("clump particles")
    scale = plt.cm.ScalarMappable(norm=norm, cmap="viridis")
    figure.colorbar(scale, ax=axes, shrink=0.8, label="R_eff / R_out (clump's outermost radius)")
    figure.savefig(path, dpi=120)
    plt.close(figure)


def axes_figure(data, path):
    """Writes the figure to path: R_eff/h_ij against h_ij with each clump count's fit along the
    hot axis, drawn on to half the finest h_ij (left), and R_eff/R_out against the hot
    resolution, one line per clump count (right)."""
    markers = {100: "o", 800: "s", 6400: "^"}
    colours = dict(zip(REGIMES, ("tab:blue", "tab:orange", "tab:green")))
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for regime in REGIMES:
        cells = [c for c in data["cells"] if c.regime == regime]
        for count in sorted({c.clump_particles for c in cells}):
            series = sorted((c for c in cells if c.clump_particles == count),
                            key=lambda c: c.n_hot_factor)
            label = f"Mach {REGIMES[regime]}, {count}"
            left.plot([1000 * c.h_ij for c in series], [c.r_eff / c.h_ij for c in series],
                      markers[count], color=colours[regime], label=label)
            right.plot([c.n_hot_factor for c in series],
                       [c.r_eff / c.outer_radius for c in series], markers[count] + "-",
                       color=colours[regime], label=label)
            fit = data["fits"].get((regime, count))
            if fit is not None:
                h = np.geomspace(series[-1].h_ij / 2, series[0].h_ij, 100)
                left.plot(1000 * h, fit.at(h) / h, "-" if count == 100 else "--",
                          color=colours[regime], lw=1)
    left.set_xscale("log")
    left.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    left.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    left.set_xticks([15, 20, 30, 40, 50, 70])
    left.set_xlabel("h_ij (kpc)")
    left.set_ylabel("R_eff / h_ij")
    right.set_xscale("log")
    right.set_yscale("log")
    right.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    right.set_xticks([1, 2, 5, 10, 20])
    right.set_xlabel("hot particle number density (n_hot_factor)")
    right.set_ylabel("R_eff / R_out")
    left.legend(fontsize=7)
    right.legend(fontsize=7)
    figure.savefig(path, dpi=120)
    plt.close(figure)
