#!/usr/bin/python3
"""results/REPORT.md from the campaign databases (`make report`), its one writer: every
number is computed from the runs (remora_study/analysis.py and its kin), and the prose around
them is chosen by the analysis's verdicts (remora_study/prose.py and its kin).

  report.py --db results/remora.sqlite --figures results/figures --out results/REPORT.md \
      --scheme-db results/scheme_space/remora.sqlite \
      --convergence-db results/convergence/remora.sqlite --convergence-csv results/convergence.csv

The section "What sets the drag" comes from the scheme-space database (`make scheme-space`),
and "How the numerical drag converges", with its CSV and figure, from the convergence
database (`make convergence`), each when it exists; a section whose runs are in no database
is left out.
"""
import csv
import sys
from datetime import datetime, timezone
from pathlib import Path

from remora_study import (analysis, convergence_analysis, convergence_figure,
                          convergence_prose, loading, markdown, prose, rule_analysis, rule_prose,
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


def convergence_section(document, convergence_database, csv_file):
    """"How the numerical drag converges", its CSV and its figure, from the convergence
    database where it exists."""
    if not Path(convergence_database).exists():
        print(f"report: no {convergence_database}, so no 'How the numerical drag converges' "
              "section (`make convergence` makes it)", file=sys.stderr)
        return
    data = convergence_analysis.analyse(loading.Database(convergence_database))
    if data is not None:
        with open(csv_file, "w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=convergence_analysis.CSV_COLUMNS)
            writer.writeheader()
            writer.writerows(convergence_analysis.csv_rows(data))
        print(f"wrote {csv_file}")
        document.figures.mkdir(parents=True, exist_ok=True)
        convergence_figure.plane(data, document.figures / convergence_prose.FIGURE)
        convergence_figure.axes_figure(data, document.figures / convergence_prose.AXES_FIGURE)
    convergence_prose.section(document, data)


def main():
    arguments = markdown.report_arguments(__doc__, "--figures", "--scheme-db",
                                          "--convergence-db", "--convergence-csv")
    document = markdown.Document(arguments.figures, arguments.out)
    study_sections(document, loading.Database(arguments.db))
    scheme_space_section(document, arguments.scheme_db)
    convergence_section(document, arguments.convergence_db, arguments.convergence_csv)
    document.add(f"\n*Generated {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC.*")
    document.write()


if __name__ == "__main__":
    main()
