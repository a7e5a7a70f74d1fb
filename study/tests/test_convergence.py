"""The convergence section's analysis on a grid whose drag follows a known law: the fit must
recover it, the crossing must be where the law puts it, and the section and CSV must carry
every cell."""
import csv
import io
import math

import pytest

from conftest import drag_record
from remora_study import convergence_analysis, convergence_prose, markdown

# R_eff = R_PHYS + A h_ij^P in every regime, h_ij = H1 n^(-1/3) along the hot axis (Mpc).
R_PHYS, A, P, H1 = 0.02, 3.0, 1.5, 0.1
FACTORS = (1, 2, 5, 10, 20)
COUNTS = (100, 800)
OUTER = {100: 0.06, 800: 0.03}
# The seeds of the x1 cells scatter by +-2%: a 2% relative scatter to weigh by.
SEED_FACTORS = {1: 1.0, 2: 1.02, 3: 0.98}


def law(h_ij):
    return R_PHYS + A * h_ij ** P


def add_cell(database, regime, factor, count, seed, wall_time_s):
    h_ij = H1 * factor ** (-1.0 / 3.0) * (1.0 + 0.01 * (count == 800))
    record = drag_record(r_eff=law(h_ij) * SEED_FACTORS[seed], h_ij=h_ij)
    record["clump_half_mass_radius"] = OUTER[count] / 2
    record["clump_outer_radius"] = OUTER[count]
    campaign = "convergence_scatter" if seed > 1 else "convergence"
    database.add_run(campaign, {"mach": regime, "n_hot_factor": factor,
                                "clump_particles": count, "seed": seed}, drag=record,
                     wall_time_s=wall_time_s, particles=13000 * factor + count)


@pytest.fixture
def convergence_database(fixture_database):
    for regime in ("mach_1/3", "mach_1", "mach_2"):
        for count in COUNTS:
            for factor in FACTORS:
                # Cost as N^1.2, so that the exponent has a known answer.
                add_cell(fixture_database, regime, factor, count, 1,
                         1e-3 * (13000 * factor + count) ** 1.2)
            for seed in (2, 3):
                add_cell(fixture_database, regime, 1, count, seed, 10.0)
    return fixture_database.open()


def test_the_fit_recovers_the_law(convergence_database):
    data = convergence_analysis.analyse(convergence_database)
    assert len(data["cells"]) == 30
    assert data["scatter"][("mach_1", 100)] == pytest.approx(0.02, rel=1e-6)
    fit = data["fits"]["mach_1"]
    # The seed-1 points lie on the law; the x1 cells' seed mean is 1.0 times it, so the fit
    # is exact to the profile's grid step in p.
    assert fit.exponent == pytest.approx(P, abs=0.011)
    assert fit.r_phys == pytest.approx(R_PHYS, rel=0.02)
    assert fit.exponent_low <= P <= fit.exponent_high


def test_the_crossing_is_where_the_law_reaches_twice_the_sphere(convergence_database):
    data = convergence_analysis.analyse(convergence_database)
    coefficient = data["drag"]["mach_2"]["value"]
    target, fitted, h_cross = data["crossings"][("mach_2", 100)]
    assert fitted
    assert target == pytest.approx(2.0 * OUTER[100] * math.sqrt(coefficient / 2.0))
    assert law(h_cross) == pytest.approx(target, rel=0.02)
    # The 800-particle clump's sphere is smaller than R_phys's reach: never.
    target_800, _, never = data["crossings"][("mach_1/3", 800)]
    assert target_800 < R_PHYS and never is None


def test_the_cost_exponent(convergence_database):
    data = convergence_analysis.analyse(convergence_database)
    # The x1 seeds are not in the cost fit (a cell's cost is its first seed's run).
    assert data["cost_exponent"] == pytest.approx(1.2, abs=0.01)
    assert data["largest"].n_hot_factor == 20


def test_the_section_and_csv_carry_every_cell(convergence_database, tmp_path):
    data = convergence_analysis.analyse(convergence_database)
    stream = io.StringIO()
    writer = csv.DictWriter(stream, fieldnames=convergence_analysis.CSV_COLUMNS)
    writer.writeheader()
    writer.writerows(convergence_analysis.csv_rows(data))
    rows = list(csv.DictReader(io.StringIO(stream.getvalue())))
    assert len(rows) == 30
    assert all(column.endswith(("_mpc", "_s")) or "over" in column or column in
               {"regime", "mach", "n_hot_factor", "hot_particles", "clump_particles", "seeds",
                "sphere_drag_coefficient", "within_factor_2", "remoras_mean", "particles"}
               for column in rows[0])
    document = markdown.Document(tmp_path, tmp_path / "REPORT.md")
    convergence_prose.section(document, data)
    text = "\n".join(document.lines)
    assert "## How the numerical drag converges" in text
    assert "slurm_only" in text  # the 6 400-particle cells are not in this database
    assert text.count("| 1/3 | x") >= 10
    # The summary: a trend per regime and clump count, and the fit recovering the law.
    assert text.count("-particle clump: R_eff/h_ij") == 6
    assert f"R_phys = {1000 * R_PHYS:.3g} ±" in text


def test_the_figures_are_drawn(convergence_database, tmp_path):
    from remora_study import convergence_figure
    data = convergence_analysis.analyse(convergence_database)
    convergence_figure.plane(data, tmp_path / "plane.png")
    convergence_figure.axes_figure(data, tmp_path / "axes.png")
    assert (tmp_path / "plane.png").stat().st_size > 10000
    assert (tmp_path / "axes.png").stat().st_size > 10000
