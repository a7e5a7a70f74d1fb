"""The study's measurements, derived from the campaign database: shared by figures.py and
report.py, so that a figure and the report's numbers come from one computation.

Everything here reads the database (`campaign --db`) and the run directories beside it
(`<db dir>/runs/<job id>/run/`); nothing is typed in. Units: Mpc, km/s, Gyr, dyne, as the
solver's result records.
"""
import argparse
import csv
import json
import math
import sqlite3
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

PAPER_DIRECTORY = Path(__file__).resolve().parents[2] / "campaign" / "specs" / "paper"
REGIMES = {"mach_1/3": "1/3", "mach_1": "1", "mach_2": "2"}
# The four force symmetrisations in the order every table lists them (not the job ids', which
# change with the scenes).
SYMMETRISATIONS = ["arithmetic", "geometric", "harmonic", "kernel_average"]
FACTOR_AXES = {"table2": "n_hot_factor", "table3": "rho_hot_factor"}


@dataclass
class Run:
    job_id: str
    campaign: str
    coordinates: dict
    result: dict
    wall_time_s: float
    directory: Path
    solver_version: str

    @property
    def drag(self):
        return self.result["drag"]

    @property
    def scene(self):
        return json.loads((self.directory / "resolved.json").read_text())

    @property
    def medium_temperature(self):
        return self.scene["initial_conditions"]["medium"]["temperature"]

    def snapshot(self, index):
        return self.directory / self.result["snapshots"][index]


def report_arguments(description, *extra, optional=()):
    """--db and --out, the two arguments of every report script, any extra ones (each
    required, as "--figures") and any optional ones."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    for name in ("--db", "--out", *extra):
        parser.add_argument(name, required=True)
    for name in optional:
        parser.add_argument(name)
    return parser.parse_args()


def g(value, digits=3):
    """A number for a Markdown table, to `digits` significant figures; a dash for none."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    return f"{value:.{digits}g}"


def pm(mean, scatter, digits=3):
    """A mean ± its scatter for a Markdown table; the mean alone where there is no scatter."""
    return g(mean, digits) if math.isnan(scatter) else f"{g(mean, digits)} ± {g(scatter, 2)}"


def table(header, rows):
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def mean_and_scatter(values):
    """The mean and the sample standard deviation (NaN for fewer than two values)."""
    scatter = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
    return float(np.mean(values)), scatter


def power_law_exponent(x, y):
    """k in y ∝ x^k by least squares in log space, with its standard error (NaN for two
    points)."""
    log_x, log_y = np.log(np.asarray(x, dtype=float)), np.log(np.asarray(y, dtype=float))
    slope, intercept = np.polyfit(log_x, log_y, 1)
    residuals = log_y - (slope * log_x + intercept)
    dof = len(log_x) - 2
    error = (math.sqrt(np.sum(residuals ** 2) / dof / np.sum((log_x - log_x.mean()) ** 2))
             if dof > 0 else math.nan)
    return float(slope), error


@dataclass
class Cell:
    """The seeds of one grid point: a mean and the sample standard deviation between them."""
    runs: list
    values: list = field(default_factory=list)

    @property
    def mean(self):
        return mean_and_scatter(self.values)[0]

    @property
    def scatter(self):
        return mean_and_scatter(self.values)[1]


class Database:
    def __init__(self, path):
        self.path = Path(path)
        if not self.path.exists():
            raise SystemExit(f"{self.path}: no such database (run `make campaigns` first)")
        self.connection = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True)
        self.runs_directory = self.path.parent / "runs"

    def runs(self, campaign):
        rows = self.connection.execute(
            "SELECT j.id, cj.coordinates_json, r.result_json, r.wall_time_s, r.solver_version "
            "FROM campaign_jobs cj JOIN jobs j ON j.id = cj.job_id "
            "JOIN results r ON r.job_id = j.id WHERE cj.campaign = ? AND j.status = 'done' "
            "ORDER BY j.id", (campaign,)).fetchall()
        return [Run(job_id, campaign, json.loads(coordinates), json.loads(result), wall,
                    self.runs_directory / job_id / "run", version)
                for job_id, coordinates, result, wall, version in rows]

    def campaign_cost(self):
        """Per campaign: jobs, summed job wall time, and the span from first start to last end."""
        rows = self.connection.execute(
            "SELECT cj.campaign, COUNT(*), SUM(j.wall_time_s), MIN(j.started_at), "
            "MAX(j.finished_at) FROM campaign_jobs cj JOIN jobs j ON j.id = cj.job_id "
            "WHERE j.status = 'done' GROUP BY cj.campaign ORDER BY cj.campaign").fetchall()
        return rows

    def failed_jobs(self):
        return self.connection.execute(
            "SELECT id, status, error_text FROM jobs WHERE status != 'done'").fetchall()


def cells(runs, key, value):
    """Groups runs by every coordinate except the seed: {coordinates tuple: Cell}."""
    grouped = {}
    for run in runs:
        coordinates = tuple(sorted((k, v) for k, v in run.coordinates.items() if k != "seed"))
        cell = grouped.setdefault(coordinates, Cell([]))
        cell.runs.append(run)
        measured = value(run)
        if measured is not None:
            cell.values.append(measured)
    return grouped


def table_title(name):
    """"table2" -> "Table 2"."""
    return name.replace("table", "Table ")


def paper_table(name):
    with open(PAPER_DIRECTORY / f"{name}.csv") as stream:
        return list(csv.DictReader(stream))


# --- Figs. 2-3: drag against Mach number at constant velocity --------------------------------

@dataclass
class MachPoint:
    medium: str
    mach: float
    force: float
    force_error: float
    r_eff: float
    h_ij: float
    h_hot: float
    h_clump: float
    remoras_mean: float
    remoras_max: int
    run: Run

    @property
    def ratio(self):
        return self.r_eff / self.h_ij

    @property
    def ratio_error(self):
        # R = sqrt(F / (pi rho V^2)): a relative error in F is half as large in R.
        return 0.5 * self.ratio * self.force_error / self.force


def mach_points(database, campaign="mach_scan"):
    points = []
    for run in database.runs(campaign):
        drag = run.drag
        # The scan's nominal Mach number; the record's, V / c_s, agrees to round-off.
        points.append(MachPoint(run.coordinates["medium"], float(run.coordinates["mach_number"]),
                                drag["force"]["mean"],
                                drag["force"]["standard_error"], drag["r_eff"], drag["h_ij"],
                                drag["h_hot"], drag["h_clump"], drag["remoras"]["mean"],
                                drag["remoras"]["max"], run))
    return sorted(points, key=lambda p: (p.medium, p.mach))


def fiducial_force(points):
    """Eq. 10 for R = 2 h_ij: F = pi rho (2 h_ij)^2 (M c_s)^2. pi rho c_s^2 is each run's own
    F / (R_eff M)^2, identical within a medium; h_ij is the medium's mean."""
    scale = np.mean([p.force / (p.r_eff * p.mach) ** 2 for p in points])
    h_ij = np.mean([p.h_ij for p in points])
    return lambda mach: scale * (2.0 * h_ij * np.asarray(mach)) ** 2, h_ij


@dataclass
class PowerLaw:
    amplitude: float
    amplitude_error: float
    exponent: float
    exponent_error: float
    reduced_chi2: float
    points: int


def power_law_fit(mach, ratio, ratio_error):
    """R_eff / h_ij = A M^b by weighted least squares in log space. The errors are the
    covariance's, scaled up by the reduced chi^2 when it exceeds 1 (scatter beyond the force
    errors)."""
    x = np.log(np.asarray(mach))
    y = np.log(np.asarray(ratio))
    sigma = np.asarray(ratio_error) / np.asarray(ratio)
    sigma = np.where(sigma > 0, sigma, np.min(sigma[sigma > 0]) if np.any(sigma > 0) else 1.0)
    design = np.vstack([np.ones_like(x), x]).T
    weights = 1.0 / sigma ** 2
    normal = design.T @ (design * weights[:, None])
    covariance = np.linalg.inv(normal)
    coefficients = covariance @ (design.T @ (weights * y))
    residuals = y - design @ coefficients
    dof = max(len(x) - 2, 1)
    reduced_chi2 = float(np.sum(weights * residuals ** 2) / dof)
    covariance = covariance * max(reduced_chi2, 1.0)
    amplitude = math.exp(coefficients[0])
    return PowerLaw(amplitude, amplitude * math.sqrt(covariance[0, 0]), float(coefficients[1]),
                    math.sqrt(covariance[1, 1]), reduced_chi2, len(x))


# --- Table 3: how the drag grows with the medium's density ------------------------------------

def density_exponent(database):
    """Per regime: s in drag ∝ rho^s at the initial speed, drag = pi rho R_eff^2 V^2, from a
    straight-line fit of ln(f R_eff^2) against ln f over every seed of Table 3."""
    exponents = {}
    for regime in REGIMES:
        runs = [r for r in database.runs("table3") if r.coordinates["mach"] == regime
                and r.drag["r_eff"] is not None]
        factors = np.array([r.coordinates["rho_hot_factor"] for r in runs], dtype=float)
        if len(set(factors)) < 2:
            continue
        drag = factors * np.array([r.drag["r_eff"] for r in runs]) ** 2
        exponents[regime] = (*power_law_exponent(factors, drag), len(runs))
    return exponents


# --- Compact against diffuse clump: the column density and its cross section -----------------

SOLAR_MASS_G = 1.98847e33
MPC_CM = 3.0856775814913673e24
KM_CM = 1e5


def snapshot_units(snapshot):
    """The snapshot's length, mass and velocity units in Mpc, Msun and km/s, from its Units
    group: remora wrote astro snapshots in Mpc, 1e10 Msun and km/s, and writes them in GADGET's
    kpc, 1e10 Msun and km/s."""
    units = snapshot["Units"].attrs
    length, mass, time = (float(units[f"Unit {quantity} in cgs (U_{symbol})"][()])
                          for quantity, symbol in (("length", "L"), ("mass", "M"), ("time", "t")))
    return length / MPC_CM, mass / SOLAR_MASS_G, length / time / KM_CM


def cubic_spline(q):
    """The M4 kernel times h^3 (brief, 'The SPH scheme')."""
    return np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3,
                    np.where(q < 2, 0.25 * (2 - q) ** 3, 0.0)) / math.pi


def projected_kernel_table(samples=400):
    """The M4 cubic spline integrated along the line of sight, as a function of the projected
    q = s / h, in units of 1 / h^2 (brief, 'The SPH scheme')."""
    q = np.linspace(0.0, 2.0, samples)
    z = np.linspace(0.0, 2.0, 2001)
    values = np.array([2.0 * np.trapz(cubic_spline(np.sqrt(qi ** 2 + z ** 2)), z) for qi in q])
    return q, values


def column_density(snapshot_file, h_ij, half_width=0.35, pixels=281):
    """The clump particles (Phase 1) smoothed with h_ij and projected along the motion (x) onto
    the y-z plane about their centre of mass: (grid axis, column density in Msun / Mpc^2)."""
    import h5py
    with h5py.File(snapshot_file) as snapshot:
        length, mass, _ = snapshot_units(snapshot)
        gas = snapshot["PartType0"]
        clump = gas["Phase"][:] == 1.0
        positions = gas["Coordinates"][:][clump] * length
        masses = gas["Masses"][:][clump] * mass
        box = np.atleast_1d(snapshot["Header"].attrs["BoxSize"]) * length
    box = np.resize(box, 3)
    offsets = positions - positions[0]
    offsets -= box * np.round(offsets / box)
    centre = np.average(offsets, axis=0, weights=masses)
    relative = offsets - centre
    axis = np.linspace(-half_width, half_width, pixels)
    y, z = np.meshgrid(axis, axis, indexing="ij")
    q_table, w_table = projected_kernel_table()
    sigma = np.zeros_like(y)
    for (_, py, pz), mass in zip(relative, masses):
        q = np.hypot(y - py, z - pz) / h_ij
        sigma += mass * np.interp(q, q_table, w_table, right=0.0) / h_ij ** 2
    return axis, sigma


@dataclass
class ProfilePair:
    seed: int
    compact: Run
    diffuse: Run

    @property
    def drag_ratio(self):
        """The diffuse clump's drag over the compact one's, both at constant velocity."""
        return self.diffuse.drag["force"]["mean"] / self.compact.drag["force"]["mean"]


def profile_pairs(database):
    """The compact clump and the study's Eq. 14 clump of each seed; the campaign's
    diffuse_core clumps (clump_profile coordinate) are left out."""
    runs = database.runs("clump_profile")
    by_seed = {}
    for run in runs:
        if run.coordinates.get("clump_profile", "compact") != "compact":
            continue
        by_seed.setdefault(run.coordinates["seed"], {})[run.coordinates["gravity_law"]] = run
    return [ProfilePair(seed, laws["spline"], laws["repulsive"])
            for seed, laws in sorted(by_seed.items()) if {"spline", "repulsive"} <= set(laws)]


def cross_sections(pair, snapshot_index):
    """Areas (Mpc^2) where each clump's column density exceeds 10% of the compact clump's
    peak, each smoothed with its own run's h_ij, with the maps."""
    maps = {}
    for name, run in (("compact", pair.compact), ("diffuse", pair.diffuse)):
        maps[name] = column_density(run.snapshot(snapshot_index), run.drag["h_ij"])
    axis = maps["compact"][0]
    pixel_area = (axis[1] - axis[0]) ** 2
    threshold = 0.1 * maps["compact"][1].max()
    areas = {name: float(np.sum(sigma > threshold) * pixel_area)
             for name, (_, sigma) in maps.items()}
    return areas, maps, threshold


# radial.csv and remora_path.csv columns as solvers before issue 18 named them, without their
# unit; they were already in these units (Mpc, km/s, Gyr), so only the names change.
UNNAMED_UNITS = {"radius": "radius_mpc", "time": "time_gyr", "dx": "dx_mpc", "dy": "dy_mpc",
                 "dz": "dz_mpc", "dvx": "dvx_km_s", "dvy": "dvy_km_s", "dvz": "dvz_km_s"}


def read_csv(file):
    """A run's radial.csv or remora_path.csv as arrays, keyed by the column names with their
    units (radius_mpc, time_gyr, dx_mpc, ...)."""
    with open(file) as stream:
        rows = list(csv.DictReader(stream))
    return ({UNNAMED_UNITS.get(key, key): np.array([float(row[key]) for row in rows])
             for key in rows[0]} if rows else {})


def rebinned(radial, factor):
    """radial.csv's shells merged factor at a time: 1 + xi is a count over the uniform
    expectation, which grows as the shell volume, so the merged value is the volume-weighted
    mean."""
    count = len(radial["radius_mpc"]) // factor * factor
    radius = radial["radius_mpc"][:count].reshape(-1, factor)
    volume = radius ** 2
    correlation = radial["correlation"][:count].reshape(-1, factor)
    return radius.mean(axis=1), (correlation * volume).sum(axis=1) / volume.sum(axis=1)


def clump_frame(snapshot_file):
    """Every particle in the clump's frame: offsets from its centre of mass (minimum image),
    velocities relative to its mean velocity, and the snapshot's gas fields, in Mpc, Msun and
    km/s."""
    import h5py
    with h5py.File(snapshot_file) as snapshot:
        length, mass, velocity = snapshot_units(snapshot)
        gas = snapshot["PartType0"]
        scales = {"Coordinates": length, "Velocities": velocity, "Masses": mass,
                  "Density": mass / length ** 3, "SmoothingLength": length}
        data = {name: gas[name][:] * scales.get(name, 1) for name in
                ("Phase", "Coordinates", "Velocities", "Masses", "Density", "SmoothingLength",
                 "TemperatureChange")}
        box = np.resize(np.atleast_1d(snapshot["Header"].attrs["BoxSize"]), 3) * length
    clump = data["Phase"] == 1.0
    offsets = data["Coordinates"] - data["Coordinates"][clump][0]
    offsets -= box * np.round(offsets / box)
    masses = data["Masses"]
    data["offset"] = offsets - np.average(offsets[clump], axis=0, weights=masses[clump])
    data["relative_velocity"] = data["Velocities"] - np.average(data["Velocities"][clump],
                                                                axis=0, weights=masses[clump])
    data["clump"] = clump
    data["h_hot"] = float(np.mean(data["SmoothingLength"][~clump]))
    data["h_clump"] = float(np.mean(data["SmoothingLength"][clump]))
    return data


def slice_map(data, values, x_range, y_range, pixels_per_mpc=100):
    """An SPH slice through the clump's centre (z = 0) of a hot-gas quantity, normalised by the
    kernel sum (Shepard), so that the clump's cavity does not read as zero:
    (x axis, y axis, map[x, y]; NaN where no hot particle reaches)."""
    x_axis = np.arange(x_range[0], x_range[1], 1.0 / pixels_per_mpc)
    y_axis = np.arange(y_range[0], y_range[1], 1.0 / pixels_per_mpc)
    grid_x, grid_y = np.meshgrid(x_axis, y_axis, indexing="ij")
    weighted = np.zeros_like(grid_x)
    weights = np.zeros_like(grid_x)
    hot = ~data["clump"]
    offsets, h = data["offset"][hot], data["SmoothingLength"][hot]
    volumes = data["Masses"][hot] / data["Density"][hot]
    near = np.abs(offsets[:, 2]) < 2 * h
    for (px, py, pz), hj, volume, value in zip(offsets[near], h[near], volumes[near],
                                               values[hot][near]):
        r = np.sqrt((grid_x - px) ** 2 + (grid_y - py) ** 2 + pz ** 2)
        w = volume * cubic_spline(r / hj) / hj ** 3
        weighted += w * value
        weights += w
    with np.errstate(invalid="ignore", divide="ignore"):
        return x_axis, y_axis, np.where(weights > 0, weighted / weights, np.nan)
