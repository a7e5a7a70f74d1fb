"""The report as assembled: which sections appear, and the wording its verdicts choose."""
from conftest import drag_record
from remora_study import markdown, prose

import report


def headings(document):
    return [line.split("\n")[0] for line in document.lines if line.startswith("## ")]


def test_a_database_with_only_table2_gives_only_its_sections(fixture_database, tmp_path):
    for seed, r_eff in enumerate((0.12, 0.14, 0.16), start=1):
        fixture_database.add_run("table2", {"mach": "mach_1", "n_hot_factor": 1, "seed": seed},
                                 drag=drag_record(r_eff=r_eff))
    document = markdown.Document(tmp_path / "figures", tmp_path / "REPORT.md")
    report.study_sections(document, fixture_database.open())
    report.scheme_space_section(document, tmp_path / "no_scheme_space.sqlite")
    assert headings(document) == [
        "## Tables 2 and 3: the study against remora, with seed scatter",
        "## Scheme choices, and how the results move with them",
        "## The smoothing-length rule"]
    assert prose.DISAGREEMENT_OPENING["none"] in document.lines
    assert "*table2_comparison.png: not made (its runs are not in the database).*\n" \
        in document.lines


def test_an_empty_verdict_template_adds_no_line(tmp_path):
    document = markdown.Document(tmp_path, tmp_path / "REPORT.md")
    document.add_unless_empty(prose.POWER_LAW_VERDICT["holds"])
    assert document.lines == []
    document.add_unless_empty(prose.POWER_LAW_VERDICT["fails"].format(worst=29.4))
    assert document.lines[0].startswith("χ²_red up to 29: one power law does not describe")
