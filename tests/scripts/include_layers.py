#!/usr/bin/python3
"""The folders of solver/remora/ form layers, and a file includes only its own folder and the
layers below it: no include cycle, and no arrow back up (issue 19). Also checks that every
folder is in a layer, so that a new folder must be placed.

  include_layers.py SOURCE_DIR
"""
import re
import sys
from pathlib import Path

# Bottom first. Folders in one layer do not include each other.
LAYERS = [
    ["core", "analytic"],  # particles, box, kernel, neighbour search; exact solutions
    ["spec"],              # what a scene means: the remora_spec library
    ["files"],             # published output directories and their digests: remora_files
    ["sph", "gravity"],    # the passes
    ["integrate"],         # the step and the step loop
    ["measure"],           # what a run measures
    ["io"],                # HDF5 snapshots and files, time series, progress
    ["ic"],                # initial conditions, which relax through the step loop
    ["app"],               # the application: run, memory estimate
]
INCLUDE = re.compile(r'#include "remora/([a-z_]+)/')


def main(source_dir):
    root = Path(source_dir) / "solver" / "remora"
    layer_of = {folder: n for n, layer in enumerate(LAYERS) for folder in layer}
    problems = []
    for folder in sorted(p.name for p in root.iterdir() if p.is_dir()):
        if folder not in layer_of:
            problems.append(f"solver/remora/{folder}/ is in no layer of {__file__}")
    for path in sorted(root.glob("*/*")):
        folder = path.parent.name
        for line_number, line in enumerate(path.read_text().splitlines(), 1):
            match = INCLUDE.match(line)
            if not match or folder not in layer_of:
                continue
            target = match.group(1)
            if target == folder:
                continue
            if target not in layer_of:
                problems.append(f"{path.relative_to(root)}:{line_number}: includes {target}/, "
                                "in no layer")
            elif layer_of[target] >= layer_of[folder]:
                problems.append(f"{path.relative_to(root)}:{line_number}: {folder}/ includes "
                                f"{target}/, which is not below it")
    for problem in problems:
        print(problem)
    if not problems:
        print("solver/remora/: every include runs down the layers "
              + " < ".join("{" + ", ".join(layer) + "}" for layer in LAYERS))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
