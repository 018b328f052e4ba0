#!/usr/bin/env bash
# Issue 10 item 2 and the dt floor: two spheres pushed together without contact forces must
# overlap, so the controller halves dt to its floor and the run stops with exit 3; the checkpoint
# is the last accepted state (no overlapping pair, finite), the message names the floor and the
# hint does not suggest a larger F_ref (item 3); the checkpoint restarts (with contact on).
set -uo pipefail
susp=$1; dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$dir/cases/overlap_floor.ini" --out "$tmp/run" >"$tmp/log" 2>&1; rc=$?
grep -v "rejected with dt" "$tmp/log" | tail -n 6
[ $rc -eq 3 ] || { echo "expected exit 3, got $rc"; exit 1; }
/usr/bin/python3 - "$tmp/run" <<'PY' || exit 1
import sys, h5py, numpy as np
pos = np.asarray(h5py.File(sys.argv[1] + "/checkpoint.h5", "r")["state/pos"])
assert np.all(np.isfinite(pos)), "non-finite checkpoint"
r = np.linalg.norm(pos[1] - pos[0])
print(f"checkpoint: r = {r:.9f} (touching at 2)")
assert r >= 2.0, f"the saved 'last good state' holds an overlapping pair: r = {r}"
PY
grep -q "smallest allowed dt" "$tmp/log" || { echo "message does not name the dt floor"; exit 1; }
grep -q "rejected with dt = .*, retried with dt = " "$tmp/log" || { echo "rejections not logged"; exit 1; }
if grep -qi "increase the contact force" "$tmp/log"; then echo "hint still suggests a larger F_ref"; exit 1; fi
grep -q "add contact to scene.effects" "$tmp/log" || { echo "hint does not say what helps"; exit 1; }
/usr/bin/python3 "$dir/check_state.py" "$tmp/run" --expect-exit 3 || exit 1
"$susp" run "$dir/cases/overlap_floor.ini" --out "$tmp/cont" --restart "$tmp/run/checkpoint.h5" \
    --set scene.effects=external_force,contact --set time.steps=40 >"$tmp/log2" 2>&1 \
  || { tail -n 5 "$tmp/log2"; echo "restart with contact on failed"; exit 1; }
echo "restart from the floor checkpoint with contact on completed"
