#!/usr/bin/python3
"""results/REPORT.md from the campaign databases (`make report`), its one writer: every
number is computed from the runs (remora_study/analysis.py and its kin), and the prose around
them is chosen by the analysis's verdicts (remora_study/prose.py and its kin).

  report.py --db results/remora.sqlite --figures results/figures --out results/REPORT.md \
      --scheme-db results/scheme_space/remora.sqlite

The section "What sets the drag" comes from the scheme-space database (`make scheme-space`),
when it exists; a section whose runs are in neither database is left out.
"""
import sys
from datetime import datetime, timezone
from pathlib import Path

from remora_study import (analysis, loading, markdown, prose, rule_analysis, rule_prose,
                          scheme_space_analysis, scheme_space_prose)


def study_sections(document, database):
    """The sections drawn from the study's database, in the report's order."""
    prose.header(document, analysis.header(database))
    tables = analysis.study_tables(database)
    prose.study_tables(document, tables)
    prose.disagreements(document, analysis.disagreements(database, tables["disagreements"]))
    sections = ((prose.density, analysis.density), (prose.mach, analysis.mach),
                (prose.symmetrisations, analysis.symmetrisations),
                (prose.profile, analysis.profile))
    for write, analyse in sections:
        data = analyse(database)
        if data is not None:
            write(document, data)
    points = loading.mach_points(database)
    if points:
        prose.remoras(document, points, analysis.remora_counts(points))
        prose.flow(document, analysis.radial_peaks(points))
    prose.scheme_choices(document, analysis.scheme_choices(database))
    rule = rule_analysis.rule(database)
    if rule is not None:
        rule_prose.rule(document, rule)


def scheme_space_section(document, scheme_database):
    """"What sets the drag", from the scheme-space database where it exists."""
    if not Path(scheme_database).exists():
        print(f"report: no {scheme_database}, so no 'What sets the drag' section "
              "(`make scheme-space` makes it; results/scheme_space.md holds it as last made)",
              file=sys.stderr)
        return
    space = scheme_space_analysis.analyse(loading.Database(scheme_database))
    scheme_space_prose.section(document, space)


def main():
    arguments = markdown.report_arguments(__doc__, "--figures", "--scheme-db")
    document = markdown.Document(arguments.figures, arguments.out)
    study_sections(document, loading.Database(arguments.db))
    scheme_space_section(document, arguments.scheme_db)
    document.add(f"\n*Generated {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC.*")
    document.write()


if __name__ == "__main__":
    main()
