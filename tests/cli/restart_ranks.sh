#!/usr/bin/env bash
# A run checkpointed on 1 rank and continued on 2 ranks gives the uninterrupted 1-rank run's
# state to round-off (issue 10). The FCM solve on 2 ranks (FFTW-MPI slabs) differs from 1 rank
# by round-off only (tests/mpi), so the tolerance is 1e-12 in the positions (particle
# coordinates of order 10, 37 steps) and exact equality of the step counters.
# Usage: restart_ranks.sh SUSP CASE
set -euo pipefail
susp=$1; case_file=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$case_file" --out "$tmp/full" --set time.steps=60 >/dev/null 2>&1
"$susp" run "$case_file" --out "$tmp/part" --set time.steps=23 >/dev/null 2>&1
mpiexec -n 2 "$susp" run "$case_file" --out "$tmp/rest" --set time.steps=60 \
  --restart "$tmp/part/checkpoint.h5" >/dev/null 2>&1
/usr/bin/python3 - "$tmp/full/checkpoint.h5" "$tmp/rest/restart-23/checkpoint.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
assert int(np.asarray(a["state/step"])) == int(np.asarray(b["state/step"])) == 60
for name, tol in [("state/pos", 1e-12), ("state/quat", 1e-12)]:
    x, y = np.asarray(a[name]), np.asarray(b[name])
    d = float(np.max(np.abs(x - y)))
    print(f"{name}: max |1 rank - (1 rank, then 2 ranks)| = {d:.3e} (tol {tol:g})")
    assert d <= tol, name
PY
