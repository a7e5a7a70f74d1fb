"""The analysis of "The smoothing-length rule" (remora_study/rule_analysis.py)."""
import math

import pytest

from conftest import drag_record
from remora_study import rule_analysis


@pytest.mark.parametrize("weighted, closer", [(-0.055, "tie"), (-0.07, "neighbour_count"),
                                              (0.03, "weighted_count")])
def test_the_closer_rule_is_a_tie_within_one_percent(weighted, closer):
    assert rule_analysis.closer_rule({"neighbour_count": 0.05, "weighted_count": weighted}) \
        == closer


def test_a_cell_under_both_rules(fixture_database):
    for campaign, radii in (("table2", (0.13, 0.14, 0.15)),
                            ("table2_weighted_count", (0.10, 0.11, 0.12))):
        for seed, r_eff in enumerate(radii, start=1):
            fixture_database.add_run(campaign, {"mach": "mach_1", "n_hot_factor": 1, "seed": seed},
                                     drag=drag_record(r_eff=r_eff))
    data = rule_analysis.rule(fixture_database.open())
    [table] = data["tables"]
    [row] = table["rows"]
    assert math.isclose(row["difference"], 0.14 / 0.11 - 1)
    # Each mean has a standard error of 0.01 / sqrt(3) Mpc; they differ by 0.03 Mpc.
    assert math.isclose(row["sigmas"], 0.03 / math.hypot(0.01, 0.01) * math.sqrt(3))
    assert row["closer"] == "neighbour_count"  # ln(0.14 / 0.13) against ln(0.11 / 0.13)
    assert table["closer"] == {"neighbour_count": 1, "weighted_count": 0, "tie": 0}
    assert [entry["rule"] for entry in data["h_hot"]] == ["neighbour_count", "weighted_count"]
    for part in ("constant_symmetrisations", "free_symmetrisations", "mach_scan", "profiles"):
        assert data[part] is None


def test_no_table_runs_under_either_rule_is_no_section(fixture_database):
    fixture_database.add_run("mach_scan", {"medium": "hot", "mach_number": 1.0})
    assert rule_analysis.rule(fixture_database.open()) is None
