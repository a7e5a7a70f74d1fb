"""The analysis of "What sets the drag" (remora_study/scheme_space_analysis.py)."""
import math

from remora_study import loading, markdown, scheme_space_analysis, scheme_space_prose


def test_no_runs_is_the_empty_verdict(fixture_database, tmp_path):
    data = scheme_space_analysis.analyse(fixture_database.open())
    assert data == {"verdict": "empty"}
    document = markdown.Document(tmp_path, tmp_path / "scheme_space.md")
    scheme_space_prose.section(document, data)
    assert document.lines == ["## What sets the drag\n", scheme_space_prose.EMPTY]


def test_a_remedy_removes_the_excess_when_its_ratio_reaches_one(scheme_space_database):
    subsonic = scheme_space_analysis.analyse(scheme_space_database.open())["subsonic"]
    assert math.isclose(subsonic["default"], 2.0)
    rows = {row["label"]: row for row in subsonic["rows"]}
    assert rows["paper's default"]["verdict"] == "baseline"
    assert rows["pressure–energy SPH"]["verdict"] == "removes"
    assert math.isclose(rows["pressure–energy SPH"]["share_removed"], 1.0)
    assert rows["conduction"]["verdict"] == "keeps"
    assert math.isclose(rows["conduction"]["share_removed"], 0.5)
    assert math.isclose(rows["conduction"]["wall"], 1.2)


def test_switches_are_paired_by_position_and_ranked(scheme_space_database):
    data = scheme_space_analysis.analyse(scheme_space_database.open())
    # The split force changes R_eff by -10% at Mach 1/3 at every position.
    mach_third = data["one_at_a_time"][0]
    split = next(row for row in mach_third["rows"] if row["label"] == "split force")
    assert math.isclose(split["change"][0], -10.0)
    # Pressure-energy SPH (a remedy, also a switch of the one-at-a-time campaign) moves it most.
    assert data["most_influential"]["1/3"]["label"] == "pressure–energy SPH"
    assert math.isclose(data["most_influential"]["1/3"]["change"][0], -50.0)
    assert data["cross"]["verdict"] == "run"
    assert (data["cross"]["a"], data["cross"]["b"]) == ("split force", "pressure–energy SPH")
    closest = data["closest"]
    assert closest["verdict"] == "tables_run"
    assert [c["label"] for c in closest["combinations"]] == ["paper's default", "W̄ geometric"]


def test_the_section_links_the_chart_beside_the_document(scheme_space_database, tmp_path):
    data = scheme_space_analysis.analyse(scheme_space_database.open())
    document = markdown.Document(tmp_path / "figures", tmp_path / "REPORT.md")
    scheme_space_prose.section(document, data)
    assert "![What sets the drag: tornado chart](figures/scheme_space_tornado.png)\n" \
        in document.lines
    assert loading.REGIMES["mach_1/3"] == "1/3"
