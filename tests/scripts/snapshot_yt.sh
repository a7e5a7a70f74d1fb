#!/usr/bin/env bash
# A snapshot written by `solver run` loads in yt (GADGET HDF5 front end, with the
# units of the snapshot's Units group) and gives a density projection. Skipped, with the
# reason, where python3-yt is not installed.
set -euo pipefail
solver=$1
source_dir=$2
if ! /usr/bin/python3 -c "import yt" 2>/dev/null; then
    echo "SKIP: python3-yt is not installed (apt-get install python3-yt)"
    exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$solver" run "$source_dir/tests/fixtures/tiny_scene.json" --out "$work/run" --quiet
/usr/bin/python3 - "$work/run/snapshot_0000.hdf5" <<'PY'
import sys
import h5py
import numpy as np
import yt
yt.set_log_level(40)
snapshot = sys.argv[1]
with h5py.File(snapshot) as f:
    units = f["Units"].attrs
    length, mass, time = (float(units[f"Unit {q} in cgs (U_{s})"][()])
                          for q, s in [("length", "L"), ("mass", "M"), ("time", "t")])
    total_mass = float(np.sum(f["PartType0/Masses"][:]))
    box = float(f["Header"].attrs["BoxSize"])
ds = yt.load(snapshot, unit_base={"UnitLength_in_cm": length, "UnitMass_in_g": mass,
                                  "UnitVelocity_in_cm_per_s": length / time})
assert abs(float(ds.domain_width[0].to("cm")) - box * length) < 1e-6 * box * length
projection = yt.ProjectionPlot(ds, "z", ("gas", "density"), buff_size=(64, 64))
image = np.asarray(projection.frb[("gas", "density")].to("g/cm**2"))
assert image.shape == (64, 64) and np.all(np.isfinite(image)) and np.all(image > 0)
# The projected column density integrates to the gas mass (to the pixelisation).
column_mass = image.mean() * (box * length) ** 2
assert abs(column_mass / (total_mass * mass) - 1) < 0.05, column_mass / (total_mass * mass)
print(f"yt projected {ds} : column mass / particle mass = {column_mass / (total_mass * mass):.4f}")
PY
