#!/usr/bin/env bash
# The coordinate partition of the iterative GMLS Stokes solve (gmls.solver.partition =
# coordinates, the default) in the Hasimoto frame: a triply periodic box (no walls), where the
# system has 3 more global rows (the mean pressure gradient and its zero-mean-velocity rows) that
# the partition puts on the last rank, and the periodic cut has two interfaces. One sphere a = 1
# in the periodic cube L = 4 (cases/crossval_periodic_sphere.ini with the gmls backend, N = 8,
# m = 2, unenriched) solved on 2 ranks by GMRES + ILUT on the coordinate partition against the
# one-rank UMFPACK solve: V and Omega within 1e-6 (the bound of cli.gmls_stokes_iterative: the
# Krylov tolerance 1e-8 with margin; measured 1.4e-10 on 2026-12-18), converged, fewer than 100
# iterations (measured 31; the index partition 26, one rank 10; docs/gmls_solvers.md, "Spatial
# partitions for the iterative solve": on this periodic scene coordinates is 19 % worse than
# index). The bound is ~3x the measured count: it catches a solve that stops converging or a
# broken move of the global rows, not a tuned figure.
set -euo pipefail
susp=$1 case=$2
cd "$(mktemp -d)"
common=(--set scene.backend=gmls --set gmls.points_per_side=8)
"$susp" mobility "$case" "${common[@]}" > direct.json 2>/dev/null
mpiexec -n 2 "$susp" mobility "$case" "${common[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.partition=coordinates --set gmls.solver.tol=1e-8 > iter2.json 2>/dev/null
/usr/bin/python3 - <<'PY'
import json
d = json.load(open("direct.json"))
it = json.load(open("iter2.json"))
diff = max(abs(a - b) for key in ("velocity", "angular_velocity")
           for ra, rb in zip(d[key], it[key]) for a, b in zip(ra, rb))
print(f"iter2.json: max |direct - iterative| = {diff:.2e}, iterations {it['solver']['iterations']}")
assert diff < 1e-6
assert it["solver"]["reason"] == "converged", it["solver"]
assert 0 < it["solver"]["iterations"] < 100, it["solver"]
PY
