#!/usr/bin/env bash
# The GMLS Stokes sphere-in-shear case (N = 8) solved by the Trilinos bridge (GMRES + ILUT,
# gmls.stokes_solver = iterative) equals the UMFPACK direct solve to the Krylov tolerance:
# relative residual 1e-8 set here, so the body velocities agree to well below 1e-6 (measured
# 3e-12 on 2026-12-17), on 1 and 2 ranks; the outcome is converged with an iteration count.
set -euo pipefail
susp=$1 case=$2
cd "$(mktemp -d)"
common=(--set gmls.points_per_side=8)
"$susp" mobility "$case" "${common[@]}" > direct.json 2>/dev/null
"$susp" mobility "$case" "${common[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter1.json 2>/dev/null
mpiexec -n 2 "$susp" mobility "$case" "${common[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter2.json 2>/dev/null
/usr/bin/python3 - <<'PY'
import json
d = json.load(open("direct.json"))
for name in ("iter1.json", "iter2.json"):
    it = json.load(open(name))
    diff = max(abs(a - b) for key in ("velocity", "angular_velocity")
               for ra, rb in zip(d[key], it[key]) for a, b in zip(ra, rb))
    print(f"{name}: max |direct - iterative| = {diff:.2e}, iterations {it['solver']['iterations']}")
    assert diff < 1e-6, name
    assert it["solver"]["reason"] == "converged" and it["solver"]["iterations"] > 0, it["solver"]
PY
