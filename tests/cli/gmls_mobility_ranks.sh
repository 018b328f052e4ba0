#!/usr/bin/env bash
# The same GMLS mobility case on 1 and 2 MPI ranks: velocities and angular velocities agree (max
# difference below 1e-12 of the largest). Usage: gmls_mobility_ranks.sh SUSP MPIEXEC CASE [--set ...]
set -euo pipefail
susp=$1; mpiexec=$2; case_file=$3; shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for np in 1 2; do
  "$mpiexec" -n $np "$susp" mobility "$case_file" "$@" >"$tmp/np$np.json" 2>"$tmp/np$np.err" \
    || { echo "np $np failed"; cat "$tmp/np$np.err"; exit 1; }
done
/usr/bin/python3 - "$tmp/np1.json" "$tmp/np2.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
va = [x for k in ("velocity", "angular_velocity") for row in a[k] for x in row]
vb = [x for k in ("velocity", "angular_velocity") for row in b[k] for x in row]
scale = max(abs(x) for x in va)
diff = max(abs(x - y) for x, y in zip(va, vb)) / scale
print(f"max difference of the velocities, 1 vs 2 ranks, over the largest: {diff:.3e}")
sys.exit(0 if len(va) == len(vb) and diff < 1e-12 else 1)
PY
