#!/usr/bin/env bash
# A restart from a checkpoint written after steps were rejected (reduced dt, controller state
# saved) reproduces the uninterrupted run bit for bit: positions, history, clock, dt level and
# counts. Usage: restart_rejection.sh SUSP CASE STEPS K [--set ...]
set -euo pipefail
susp=$1; case_file=$2; steps=$3; k=$4; shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$case_file" --out "$tmp/full" --set time.steps=$steps "$@" >/dev/null 2>&1
"$susp" run "$case_file" --out "$tmp/part" --set time.steps=$k "$@" >/dev/null 2>&1
"$susp" run "$case_file" --out "$tmp/rest" --set time.steps=$steps "$@" \
    --restart "$tmp/part/checkpoint.h5" >/dev/null 2>&1
/usr/bin/python3 - "$tmp/full/checkpoint.h5" "$tmp/rest/restart-$k/checkpoint.h5" "$tmp/part/checkpoint.h5" <<'PY'
import sys, h5py, numpy as np
a, b, p = (h5py.File(x, "r") for x in sys.argv[1:4])
rej = int(np.asarray(p["state/rejected"]))
print(f"at the restart point: {rej} sub-steps rejected, level {int(np.asarray(p['state/level']))}")
assert rej > 0, "no step was rejected before the restart point: the test tests nothing"
names = ["state/pos", "state/quat", "state/hist_vel", "state/hist_qdot", "state/step",
         "state/substep", "state/level", "state/since_change", "state/accepted", "state/rejected",
         "state/time0", "state/step0", "state/nhist"]
if "backend/warm_start" in a:
    names.append("backend/warm_start")
for name in names:
    x, y = np.asarray(a[name]), np.asarray(b[name])
    if x.shape != y.shape or x.tobytes() != y.tobytes():
        d = np.max(np.abs(x - y)) if x.shape == y.shape else float("nan")
        sys.exit(f"restart differs from the uninterrupted run in {name}: max |diff| = {d}")
print(f"bit-identical after the restart ({int(np.asarray(a['state/rejected']))} rejected in all)")
PY
