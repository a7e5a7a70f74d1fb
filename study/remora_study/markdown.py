"""Markdown for the study's documents: numbers to a stated number of significant figures,
tables, and the command line every document script shares. Presentation only: no number is
computed here."""
import argparse
import math
import os
from pathlib import Path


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



def table_title(name):
    """"table2" -> "Table 2"."""
    return name.replace("table", "Table ")


class Document:
    """A Markdown document being written to `out`, whose figures live in `figures`: figure
    links are relative to the document, and a figure not made is said so in its place."""

    def __init__(self, figures, out):
        self.figures = Path(figures)
        self.out = Path(out)
        self.lines = []

    def add(self, text=""):
        self.lines.append(text)

    def add_unless_empty(self, text):
        """Adds text unless it is empty: a verdict whose template says nothing."""
        if text:
            self.add(text)

    def figure(self, file, caption):
        path = self.figures / file
        if not path.exists():
            self.add(f"*{file}: not made (its runs are not in the database).*\n")
            return
        relative = os.path.relpath(path, self.out.parent)
        self.add(f"![{caption}]({relative})\n")
        self.add(f"*{file}: {caption}*\n")

    def write(self):
        self.out.write_text("\n".join(self.lines) + "\n")
        print(f"wrote {self.out}")
