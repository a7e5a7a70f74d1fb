#!/usr/bin/env bash
# A snapshot written by `solver run` opens in h5py with the GADGET/SWIFT layout intact: a
# code-unit scene's numbers as the scene gives them, with a Units group of ones; an astro
# scene's in GADGET's default units (kpc, 1e10 Msun, km/s), which its Units group states.
set -euo pipefail
solver=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$solver" run "$source_dir/tests/fixtures/tiny_scene.json" --out "$work/run" --quiet
REMORA_GLASS_CACHE="$work/glass" "$solver" run "$source_dir/tests/fixtures/small_drag_scene.json" \
    --out "$work/drag" --quiet
/usr/bin/python3 - "$work/run" "$work/drag" <<'PY'
import json, sys
import h5py
import numpy as np
run, drag = sys.argv[1:]
with h5py.File(f"{run}/snapshot_0000.hdf5") as snapshot:
    header = snapshot["Header"].attrs
    n = int(header["NumPart_ThisFile"][0])
    assert n == int(header["NumPart_Total"][0]) > 0, "particle counts"
    assert np.allclose(header["BoxSize"], [0.25, 0.25, 0.25]), "BoxSize"
    gas = snapshot["PartType0"]
    for name, shape in [("Coordinates", (n, 3)), ("Velocities", (n, 3)), ("Masses", (n,)),
                        ("SmoothingLength", (n,)), ("InternalEnergy", (n,)), ("Density", (n,)),
                        ("ParticleIDs", (n,))]:
        assert gas[name].shape == shape, f"{name} has shape {gas[name].shape}"
    assert np.all(gas["Density"][:] > 0) and np.all(gas["SmoothingLength"][:] > 0)
    assert len(np.unique(gas["ParticleIDs"][:])) == n, "ids are unique"
    scene = json.loads(header["RemoraScene"])
    assert scene["name"] == "tiny_box", "the resolved scene travels with the snapshot"
    for name in ("Unit length in cgs (U_L)", "Unit mass in cgs (U_M)", "Unit time in cgs (U_t)"):
        assert snapshot["Units"].attrs[name] == 1.0, name
with h5py.File(f"{drag}/snapshot_0000.hdf5") as snapshot:
    header, units, gas = snapshot["Header"].attrs, snapshot["Units"].attrs, snapshot["PartType0"]
    scene = json.loads(header["RemoraScene"])
    assert scene["units"] == "astro" and scene["box"]["size"] == [2.0, 2.0, 2.0]
    assert header["BoxSize"] == 2000.0, "BoxSize in kpc"
    kpc = 3.0856775814913673e21
    assert units["Unit length in cgs (U_L)"] == kpc
    assert units["Unit mass in cgs (U_M)"] == 1e10 * 1.98847e33
    assert units["Unit time in cgs (U_t)"] == kpc / 1e5
    assert np.all((gas["Coordinates"][:] >= 0) & (gas["Coordinates"][:] < 2000.0))
    assert gas["Phase"].dtype == np.int32, f"Phase is {gas['Phase'].dtype}"
    assert sorted(np.unique(gas["Phase"][:])) == [0, 1]
result = json.load(open(f"{run}/result.json"))
assert result["status"] == "completed" and result["steps"] == 2
print(f"h5py read {n} particles; result: {result['steps']} steps")
PY
