#!/usr/bin/env bash
# Issue 10 item 4: two spheres pushed together at a step far too large (each moves 5.3 a per
# step across a gap of 6 a) must not pass through each other: exit 0, the pair in its original
# order and not overlapping, and steps rejected on the way (the controller's doing).
set -uo pipefail
susp=$1; dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$dir/cases/approach.ini" --out "$tmp/run" >"$tmp/log" 2>&1; rc=$?
tail -n 3 "$tmp/log"
[ $rc -eq 0 ] || { echo "expected exit 0, got $rc"; exit 1; }
/usr/bin/python3 - "$tmp/run" <<'PY' || exit 1
import sys, json, h5py, numpy as np
pos = np.asarray(h5py.File(sys.argv[1] + "/checkpoint.h5", "r")["state/pos"])
dx = pos[1, 0] - pos[0, 0]
print(f"final x1 - x0 = {dx:.6f} (started at 8, contact at 2 .. 2.1)")
assert dx > 0, f"the spheres passed through each other: x1 - x0 = {dx}"
assert 2.0 <= dx < 2.1, f"the pair is not held in contact: x1 - x0 = {dx}"
run = json.load(open(sys.argv[1] + "/summary.json"))["run"]
assert run["steps_rejected"] > 0, "no step was rejected"
print(f"{run['steps_accepted']} sub-steps accepted, {run['steps_rejected']} rejected")
PY
