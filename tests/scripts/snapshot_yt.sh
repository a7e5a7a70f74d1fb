#!/usr/bin/env bash
# yt.load(snapshot), told nothing about units, reads remora's snapshots right (issue 18, defect
# 9): yt's GADGET front end assumes GADGET's default units (kpc, 1e10 Msun, km/s), which is what
# an astro scene's snapshots are written in. For the small drag scene it must give the scene's
# box, its gas mass and the medium density the run reports, and a density projection that
# integrates to that mass; for a code-unit scene, the scene's numbers under yt's labels. Fails,
# does not skip, where python3-yt is missing (`make deps` installs it).
set -euo pipefail
solver=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export REMORA_GLASS_CACHE="$work/glass"
"$solver" run "$source_dir/tests/fixtures/small_drag_scene.json" --out "$work/drag" --quiet
"$solver" run "$source_dir/tests/fixtures/tiny_scene.json" --out "$work/code" --quiet
/usr/bin/python3 - "$work/drag" "$work/code" <<'PY'
import json
import sys

import h5py
import numpy as np
import yt

yt.set_log_level(40)
drag_run, code_run = sys.argv[1:]
GRAMS_PER_MSUN = 1.98847e33  # remora's (solver/remora/spec/units.hpp)


def close(actual, expected, tolerance, what):
    assert abs(actual / expected - 1) < tolerance, f"{what}: {actual} against {expected}"


def read(snapshot):
    with h5py.File(snapshot) as f:
        scene = json.loads(f["Header"].attrs["RemoraScene"])
        mass_unit_msun = float(f["Units"].attrs["Unit mass in cgs (U_M)"][()]) / GRAMS_PER_MSUN
        masses = f["PartType0/Masses"][:]
    return scene, mass_unit_msun, masses


# An astro scene: the box in Mpc, masses in Msun, the time in Gyr (the scene's units).
result = json.load(open(f"{drag_run}/result.json"))
start, end = (f"{drag_run}/{name}" for name in result["snapshots"][:2])
scene, mass_unit_msun, masses = read(start)
box = scene["box"]["size"]
ds = yt.load(start)
assert np.allclose(ds.domain_width.to("Mpc").v, box, rtol=1e-9, atol=0), ds.domain_width.to("Mpc")
gas = ds.all_data()
total = float(gas["gas", "mass"].sum().to("Msun"))
close(total, float(np.sum(masses)) * mass_unit_msun, 1e-12, "gas mass against the Units group")
# The scene's own account: the medium fills the box at the reported density, plus the clump.
assert result["units"]["/initial_conditions/medium_density"] == "Msun/Mpc^3", result["units"]
medium_density = result["initial_conditions"]["medium_density"]
clump = scene["initial_conditions"]["clump"]
expected_total = medium_density * np.prod(box) + clump["particles"] * clump["particle_mass"]
close(total, expected_total, 1e-9, "gas mass against the scene")
# SPH densities of the hot gas scatter about the medium density (the glass's 1%); those next to
# the clump are raised by its mass, so compare the median.
hot_density = gas["gas", "density"].to("Msun/Mpc**3").v[gas["PartType0", "Phase"].v == 0]
close(float(np.median(hot_density)), medium_density, 0.03, "hot gas density")
close(float(yt.load(end).current_time.to("Gyr")), scene["integrator"]["t_end"], 1e-6, "time")
projection = yt.ProjectionPlot(ds, "z", ("gas", "density"), buff_size=(64, 64))
image = np.asarray(projection.frb[("gas", "density")].to("Msun/Mpc**2"))
assert image.shape == (64, 64) and np.all(np.isfinite(image)) and np.all(image > 0)
# The projected column density integrates to the gas mass (to the pixelisation).
column_mass = image.mean() * box[0] * box[1]
close(column_mass, total, 0.05, "projected column mass")
print(f"yt read {ds}: box {ds.domain_width.to('Mpc')}, gas mass {total:.6g} Msun, "
      f"hot gas median density {np.median(hot_density):.6g} Msun/Mpc^3 "
      f"(medium {medium_density:.6g}), column mass / gas mass {column_mass / total:.4f}")

# A code-unit scene: dimensionless numbers, which yt labels with its GADGET defaults.
snapshot = f"{code_run}/snapshot_0000.hdf5"
scene, _, masses = read(snapshot)
ds = yt.load(snapshot)
assert np.allclose(ds.domain_width.to("code_length").v, scene["box"]["size"], rtol=1e-12), \
    ds.domain_width
assert np.allclose(ds.domain_width.to("kpc").v, scene["box"]["size"], rtol=1e-12), ds.domain_width
gas = ds.all_data()
close(float(gas["gas", "mass"].sum().to("code_mass")), float(np.sum(masses)), 1e-12, "code mass")
region_density = scene["initial_conditions"]["regions"][0]["density"]
close(float(np.median(gas["gas", "density"].to("code_mass/code_length**3"))), region_density,
      0.03, "code density")
print(f"yt read {ds}: box {ds.domain_width} (code units), "
      f"gas mass {float(gas['gas', 'mass'].sum().to('code_mass')):.6g}")
PY
