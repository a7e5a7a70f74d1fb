"""The study's data, loaded from the campaign database (`campaign --db`) and the run
directories beside it (`<db dir>/runs/<job id>/run/`) into plain Python objects, and the
study's own values (the paper's tables). Only reading happens here: the numbers are derived in
measurements.py and analysis.py. Units: Mpc, km/s, Gyr, dyne, as the solver's result records.
"""
import csv
import json
import sqlite3
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from remora_study.measurements import mean_and_scatter

REPOSITORY = Path(__file__).resolve().parents[2]
# The campaign specs, the paper's tables among them.
CAMPAIGN_DIRECTORY = REPOSITORY / "study" / "campaigns"
PAPER_DIRECTORY = CAMPAIGN_DIRECTORY / "paper"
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
    """A campaign database, read only, and the run directories beside it."""

    def __init__(self, path):
        self.path = Path(path)
        if not self.path.exists():
            raise SystemExit(f"{self.path}: no such database (run `make campaigns` first)")
        self.connection = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True)
        self.runs_directory = self.path.parent / "runs"

    def runs(self, campaign):
        """The campaign's finished runs, in job id order."""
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
        return self.connection.execute(
            "SELECT cj.campaign, COUNT(*), SUM(j.wall_time_s), MIN(j.started_at), "
            "MAX(j.finished_at) FROM campaign_jobs cj JOIN jobs j ON j.id = cj.job_id "
            "WHERE j.status = 'done' GROUP BY cj.campaign ORDER BY cj.campaign").fetchall()

    def scenes_and_results(self):
        """(resolved scene, result record) of every result, as parsed JSON."""
        return [(json.loads(scene), json.loads(result)) for scene, result in self.connection.execute(
            "SELECT j.scene_json, r.result_json FROM jobs j JOIN results r ON r.job_id = j.id")]

    def solver_versions(self):
        """The solver versions that made the results, sorted."""
        return sorted({version for (version,) in self.connection.execute(
            "SELECT DISTINCT solver_version FROM results")})

    def distinct_runs(self):
        """How many results there are, and their summed wall time (s)."""
        return self.connection.execute("SELECT COUNT(*), SUM(wall_time_s) FROM results").fetchone()

    def failed_jobs(self):
        """(job id, status, error) of every job that did not finish."""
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



def paper_table(name):
    """The study's Table 2 or 3 (campaign specs' paper/) as rows of strings."""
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
    """The Mach scan's constant-velocity runs as MachPoints, by medium and Mach number."""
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


