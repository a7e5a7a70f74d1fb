"""A small campaign database for the analysis tests, built through the campaign's own schema.

The schema is not copied: `schema_migrations()` reads the SQL of every migration from
campaign/remora_campaign/store_schema.cpp (its R"sql(...)sql" literals, in order) and applies
them as the campaign binary does, so the fixture has exactly the tables and columns the
loaders query (campaigns, jobs, campaign_jobs, results, ...). Rows are made by hand: a run is
a job, its link to a campaign with the grid coordinates, and a result whose JSON record holds
only the fields the analysis reads. Each run also gets the run directory the loaders expect
beside the database (`runs/<job id>/run/resolved.json`).
"""
import itertools
import json
import re
import sqlite3
import sys
from pathlib import Path

import pytest

STUDY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(STUDY))

SCHEMA_SOURCE = STUDY.parent / "campaign" / "remora_campaign" / "store_schema.cpp"
SOLVER_VERSION = "test+src.000000000000"


def schema_migrations():
    """The campaign database's migrations, in order, as SQL scripts."""
    return re.findall(r'R"sql\((.*?)\)sql"', SCHEMA_SOURCE.read_text(), flags=re.S)


def drag_record(r_eff=0.1, h_ij=0.05, h_hot=0.1, h_clump=0.03, force=1e35, force_error=1e33,
                remoras=(1.0, 1.0, 1.0, 1.0, 1.0), estimator="fit", initial_speed=500.0):
    """A result record's drag object with consistent ratios: remoras is the time-mean count
    under the rule, then under its four variants."""
    return {"r_eff": r_eff, "h_ij": h_ij, "h_hot": h_hot, "h_clump": h_clump,
            "r_eff_over_h_ij": r_eff / h_ij, "r_eff_over_h_hot": r_eff / h_hot,
            "r_eff_over_h_clump": r_eff / h_clump, "estimator": estimator,
            "initial_speed": initial_speed,
            "fit": {"r_eff": r_eff, "physical": True}, "early_radius": r_eff,
            "force": {"mean": force, "standard_error": force_error},
            "remoras": {"mean": remoras[0], "max": 3,
                        "variants": [{"mean": value} for value in remoras[1:]]}}


class FixtureDatabase:
    """A campaign database in a temporary folder, filled run by run."""

    def __init__(self, folder):
        self.path = Path(folder) / "remora.sqlite"
        self.connection = sqlite3.connect(self.path)
        for version, migration in enumerate(schema_migrations()):
            self.connection.executescript(migration)
            self.connection.execute(f"PRAGMA user_version = {version + 1}")
        self.job_numbers = itertools.count(1)

    def add_run(self, campaign, coordinates, drag=None, status="done", wall_time_s=10.0,
                job_id=None, clump=None, snapshots=(), scene=None, particles=None):
        """One run of a campaign at the given grid coordinates (and resolved scene, if given),
        its record listing the given snapshot files (for the test to write into
        run_directory); returns its job id."""
        job_id = job_id or f"job{next(self.job_numbers):04d}"
        self.connection.execute(
            "INSERT OR IGNORE INTO campaigns (name, spec_json, created_at) VALUES (?, '{}', ?)",
            (campaign, "2026-12-18T00:00:00.000Z"))
        self.connection.execute(
            "INSERT INTO jobs (id, scene_json, status, solver_version, started_at, finished_at, "
            "wall_time_s, error_text) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (job_id, json.dumps(scene or {}), status, SOLVER_VERSION, "2026-12-18T00:00:00.000Z",
             "2026-12-18T00:01:00.000Z", wall_time_s, None if status == "done" else "broken"))
        self.connection.execute(
            "INSERT INTO campaign_jobs (campaign, job_id, coordinates_json) VALUES (?, ?, ?)",
            (campaign, job_id, json.dumps(coordinates)))
        if status == "done":
            result = {"drag": drag or drag_record(), "snapshots": list(snapshots),
                      "initial_conditions": {"removed_medium_particles": 1,
                                             "clump": clump or {"half_mass_radius": 0.04,
                                                                "radius": 0.06}}}
            if particles is not None:
                result["particles"] = particles
            self.connection.execute(
                "INSERT INTO results (job_id, solver_version, result_json, wall_time_s) "
                "VALUES (?, ?, ?, ?)", (job_id, SOLVER_VERSION, json.dumps(result), wall_time_s))
            directory = self.run_directory(job_id)
            directory.mkdir(parents=True)
            (directory / "resolved.json").write_text(json.dumps(
                {"sph": {"h_min": 0.025}, "initial_conditions": {"medium": {"temperature": 1e7}}}))
        self.connection.commit()
        return job_id

    def run_directory(self, job_id):
        return self.path.parent / "runs" / job_id / "run"

    def open(self):
        """The database as the study's loaders read it."""
        from remora_study import loading
        return loading.Database(self.path)


def write_clump_snapshot(file, offsets_mpc, mass_msun=1e9, box_mpc=2.0):
    """A snapshot of clump particles (Phase 1) at the given offsets (Mpc) from the box centre,
    in the layout and units remora writes (a Units group in cgs; here Mpc, Msun and km/s)."""
    import h5py
    import numpy as np
    from remora_study.measurements import KM_CM, MPC_CM, SOLAR_MASS_G
    positions = np.asarray(offsets_mpc, dtype=float) + box_mpc / 2
    with h5py.File(file, "w") as snapshot:
        snapshot.create_group("Header").attrs["BoxSize"] = box_mpc
        units = snapshot.create_group("Units").attrs
        units["Unit length in cgs (U_L)"] = MPC_CM
        units["Unit mass in cgs (U_M)"] = SOLAR_MASS_G
        units["Unit time in cgs (U_t)"] = MPC_CM / KM_CM
        gas = snapshot.create_group("PartType0")
        gas["Coordinates"] = positions
        gas["Masses"] = np.full(len(positions), mass_msun)
        gas["Phase"] = np.ones(len(positions))


@pytest.fixture
def fixture_database(tmp_path):
    return FixtureDatabase(tmp_path)


# The scheme-space fixture: R_eff/h_ij by combination and regime (h_ij = 0.05 Mpc), scaled
# by each clump position's factor. The default's excess (Mach 1/3 over Mach 1) is 2; pressure-
# energy SPH takes it to 1 (removes it), conduction to 1.5 (keeps it, half removed).
POSITIONS = {(0.2, 0.9, 0.9): 0.99, (0.2, 1.0, 1.0): 1.0, (0.2, 1.1, 1.1): 1.01}
SCHEME_RATIOS = {
    "paper": {"mach_1/3": 3.0, "mach_1": 1.5, "mach_2": 1.2},
    "split": {"mach_1/3": 2.7, "mach_1": 1.35, "mach_2": 1.1},
    "geometric": {"mach_1/3": 3.1, "mach_1": 1.55, "mach_2": 1.25},
    "pressure_energy": {"mach_1/3": 1.5, "mach_1": 1.5, "mach_2": 1.2},
    "conduction": {"mach_1/3": 2.25, "mach_1": 1.5, "mach_2": 1.2},
    "split+pressure_energy": {"mach_1/3": 1.4, "mach_1": 1.4, "mach_2": 1.1},
}
SWITCHES = {"paper": "paper", "split": {"/sph/force_form": "split"},
            "geometric": {"/sph/symmetrisation": "geometric"},
            "pressure_energy": {"/sph/formulation": "pressure_energy"},
            "conduction": {"/sph/conduction/type": "price2008"}}


def scheme_drag(name, regime, factor=1.0):
    return drag_record(r_eff=SCHEME_RATIOS[name][regime] * 0.05 * factor, h_ij=0.05)


def fill_scheme_space(database):
    """The scheme-space campaigns at a few combinations: one at a time, the cross, the
    remedies and the paper's x1 and Table 2 x2 cells for two combinations."""
    for regime in SCHEME_RATIOS["paper"]:
        for position, factor in POSITIONS.items():
            for name in ("paper", "split", "geometric"):
                database.add_run("scheme_space", {"mach": regime, "switch": SWITCHES[name],
                                                  "position": list(position)},
                                 drag=scheme_drag(name, regime, factor), wall_time_s=10.0)
            for name in ("pressure_energy", "conduction"):
                database.add_run("scheme_space_remedies",
                                 {"mach": regime, "first": "paper", "second": SWITCHES[name],
                                  "position": list(position)},
                                 drag=scheme_drag(name, regime, factor), wall_time_s=12.0)
            database.add_run("scheme_space_cross",
                             {"mach": regime, "first": SWITCHES["split"],
                              "second": SWITCHES["pressure_energy"], "position": list(position)},
                             drag=scheme_drag("split+pressure_energy", regime, factor))
        for combination in ("paper", "geometric"):
            for medium, factor in (("paper", 1.0),
                                   ({"/initial_conditions/medium/particles": 26000}, 0.8)):
                database.add_run("scheme_space_tables",
                                 {"mach": regime, "combination": SWITCHES[combination],
                                  "medium": medium},
                                 drag=scheme_drag(combination, regime, factor))


@pytest.fixture
def scheme_space_database(tmp_path):
    database = FixtureDatabase(tmp_path)
    fill_scheme_space(database)
    return database
