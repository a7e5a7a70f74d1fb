"""The report's analysis (remora_study/analysis.py) on hand-made runs with known answers."""
import math

import numpy as np
import pytest

from conftest import drag_record
from remora_study import analysis, markdown, prose

MACH_NUMBERS = (0.33, 0.5, 1.0, 2.0)
H_IJ = 0.05  # Mpc


def add_table2_cell(database, radii, mach="mach_1", factor=1):
    for seed, r_eff in enumerate(radii, start=1):
        database.add_run("table2", {"mach": mach, "n_hot_factor": factor, "seed": seed},
                         drag=drag_record(r_eff=r_eff))


@pytest.mark.parametrize("radii, verdict, sigmas", [
    ((0.12, 0.14, 0.16), "none", 0.5),   # mean 0.14 Mpc, scatter 0.02: 0.5 from the study's 0.13
    ((0.155, 0.16, 0.165), "some", 6.0),  # mean 0.16 Mpc, scatter 0.005: 6 from it
])
def test_a_cell_disagrees_once_it_lies_over_one_scatter_from_the_study(
        fixture_database, radii, verdict, sigmas):
    add_table2_cell(fixture_database, radii)
    database = fixture_database.open()
    tables = analysis.study_tables(database)
    [row] = tables["tables"][0]["rows"]
    assert row["reference"] == 0.13  # the study's Table 2, Mach 1, x1
    assert math.isclose(row["difference"], (sum(radii) / 3 - 0.13) / 0.13)
    assert math.isclose(row["sigmas"], sigmas)
    result = analysis.disagreements(database, tables["disagreements"])
    assert result["verdict"] == verdict
    if verdict == "some":
        assert (result["below"], result["above"]) == (0, 1)
        assert result["trend"] is None  # one factor: no slope to fit


def add_mach_scan(database, ratios, relative_force_error=0.01):
    """Points whose force follows F = k (R_eff M)^2, as F = pi rho R_eff^2 V^2 does at V = M c_s."""
    for mach_number, ratio in zip(MACH_NUMBERS, ratios):
        r_eff = ratio * H_IJ
        force = 1e35 * (r_eff * mach_number) ** 2
        database.add_run("mach_scan", {"medium": "hot", "mach_number": mach_number},
                         drag=drag_record(r_eff=r_eff, h_ij=H_IJ, force=force,
                                          force_error=relative_force_error * force))


def test_the_power_law_fit_recovers_amplitude_and_exponent(fixture_database):
    add_mach_scan(fixture_database, [1.5 * m ** -0.4 for m in MACH_NUMBERS])
    result = analysis.mach(fixture_database.open())
    fit = result["fits"][0]["fit"]
    assert result["fits"][0]["medium"] == "hot"
    assert math.isclose(fit.amplitude, 1.5, rel_tol=1e-9)
    assert math.isclose(fit.exponent, -0.4, rel_tol=1e-9)
    assert result["power_law"] == "holds"
    point = result["points"][0]
    assert math.isclose(point.ratio_error, 0.5 * point.ratio * 0.01)


def test_one_power_law_fails_on_scatter_beyond_the_force_errors(fixture_database):
    add_mach_scan(fixture_database, [1.5 * m ** -0.4 * wobble
                                     for m, wobble in zip(MACH_NUMBERS, (1.3, 0.7, 1.3, 0.7))])
    result = analysis.mach(fixture_database.open())
    assert result["worst_chi2"] > analysis.POWER_LAW_CHI2_LIMIT
    assert result["power_law"] == "fails"


def test_points_above_the_fiducial_drag_are_those_with_r_eff_over_2_h_ij(fixture_database):
    # R_eff = 0.075 M^-0.4 Mpc exceeds 2 h_ij = 0.1 Mpc only below M = 0.487.
    add_mach_scan(fixture_database, [1.5 * m ** -0.4 for m in MACH_NUMBERS])
    [fiducial] = analysis.mach(fixture_database.open())["fiducial"]
    assert math.isclose(fiducial["two_h_ij"], 2 * H_IJ)
    assert fiducial["above"] == [0.33]
    assert fiducial["points"] == len(MACH_NUMBERS)


def test_symmetrisations_come_in_a_fixed_order_whatever_the_job_ids(fixture_database):
    methods_by_job = {"a": "harmonic", "b": "kernel_average", "c": "arithmetic", "d": "geometric"}
    forces = {"arithmetic": 1.0e35, "geometric": 1.1e35, "harmonic": 1.2e35,
              "kernel_average": 0.9e35}
    for job_id, method in methods_by_job.items():
        fixture_database.add_run("symmetrisation", {"symmetrisation": method},
                                 drag=drag_record(force=forces[method]), job_id=job_id)
        fixture_database.add_run("symmetrisation_free",
                                 {"mach": "mach_1", "symmetrisation": method},
                                 job_id=job_id + "-free")
    result = analysis.symmetrisations(fixture_database.open())
    order = ["arithmetic", "geometric", "harmonic", "kernel_average"]
    assert [row["method"] for row in result["constant"]["rows"]] == order
    assert math.isclose(result["constant"]["spread"]["force"], 0.3)
    assert [row["mach"] for row in result["free"]] == ["1/3", "1", "2"]
    assert list(result["free"][1]["cells"]) == order
    assert result["free"][0]["cells"]["arithmetic"] is None  # no Mach 1/3 run


@pytest.mark.parametrize("below, above, ordering, strict", [
    ((4.0, 4.0, 4.0, 4.0, 2.0), (1.0, 1.0, 1.0, 1.0, 0.0), "falls", "none_trapped"),
    ((4.0, 4.0, 4.0, 0.5, 2.0), (1.0, 1.0, 1.0, 1.0, 0.5), "mixed", "some_trapped"),
])
def test_remora_verdicts_follow_the_counts(fixture_database, below, above, ordering, strict):
    for mach_number, remoras in ((0.5, below), (2.0, above)):
        fixture_database.add_run("mach_scan", {"medium": "hot", "mach_number": mach_number},
                                 drag=drag_record(remoras=remoras))
    from remora_study import loading
    counts = analysis.remora_counts(loading.mach_points(fixture_database.open()))
    assert (counts["ordering"], counts["strict"]) == (ordering, strict)
    assert counts["below"] == below[0]


def test_sections_without_their_runs_analyse_to_nothing(fixture_database):
    add_table2_cell(fixture_database, (0.12, 0.14, 0.16))
    database = fixture_database.open()
    for section in (analysis.density, analysis.mach, analysis.symmetrisations, analysis.profile):
        assert section(database) is None
    assert analysis.scheme_choices(database)["rows"] == []


def add_clump_pair(database, diffuse_force):
    """A compact clump (particles within 0.02 Mpc of its centre) and a diffuse one (within
    0.06 Mpc), each at constant velocity with a drag of 1e35 dyne and diffuse_force."""
    from conftest import write_clump_snapshot
    rng = np.random.default_rng(1)
    for law, spread, force, half_mass in (("spline", 0.02, 1e35, 0.01),
                                          ("repulsive", 0.06, diffuse_force, 0.03)):
        job_id = database.add_run("clump_profile", {"seed": 1, "gravity_law": law},
                                  drag=drag_record(force=force),
                                  clump={"half_mass_radius": half_mass, "radius": spread},
                                  snapshots=["snapshot_0000.hdf5", "snapshot_0001.hdf5"])
        offsets = rng.uniform(-spread, spread, size=(20, 3))
        for name in ("snapshot_0000.hdf5", "snapshot_0001.hdf5"):
            write_clump_snapshot(database.run_directory(job_id) / name, offsets)


@pytest.mark.parametrize("diffuse_force, verdict", [(0.8e35, "lowers"), (1.2e35, "raises")])
def test_spreading_the_clump_lowers_or_raises_the_drag_by_its_ratio(
        fixture_database, tmp_path, diffuse_force, verdict):
    add_clump_pair(fixture_database, diffuse_force)
    result = analysis.profile(fixture_database.open())
    assert result["verdict"] == verdict
    document = markdown.Document(tmp_path, tmp_path / "REPORT.md")
    prose.profile(document, result)
    assert f"Spreading the clump {verdict} the drag here." in "".join(document.lines)
    assert any(line.startswith("This disagrees with the study.")
               for line in document.lines) == (verdict == "raises")
    assert math.isclose(result["drag_ratio"][0], diffuse_force / 1e35)
    assert math.isclose(result["half_mass_growth"], 3.0)
    end = result["rows"][-1]
    assert end["snapshot"] == "end"
    assert end["areas"]["diffuse"] > end["areas"]["compact"] > 0
    assert math.isclose(end["radii"]["compact"], math.sqrt(end["areas"]["compact"] / math.pi))
