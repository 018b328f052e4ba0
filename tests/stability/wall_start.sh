#!/usr/bin/env bash
# Issue 10 item 12: a sphere touching the wall at start (y = a) with wall contact on, pushed
# away by its force, must start and leave the wall: exit 0 and y > a at the end.
set -uo pipefail
susp=$1; dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$dir/cases/wall_start.ini" --out "$tmp/run" >"$tmp/log" 2>&1; rc=$?
tail -n 3 "$tmp/log"
[ $rc -eq 0 ] || { echo "expected exit 0, got $rc"; cat "$tmp/log" | tail -n 20; exit 1; }
/usr/bin/python3 - "$tmp/run" <<'PY' || exit 1
import sys, h5py, numpy as np
pos = np.asarray(h5py.File(sys.argv[1] + "/checkpoint.h5", "r")["state/pos"])
y = pos[0, 1]
# the force alone moves it 10/(6 pi) * 0.2 = 0.106 a in t = 0.2; wall contact adds to that
print(f"final y = {y:.6f} (a = 1)")
assert y > 1.1, f"the sphere did not leave the wall: y = {y}"
PY
