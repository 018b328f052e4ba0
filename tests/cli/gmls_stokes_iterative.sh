#!/usr/bin/env bash
# The GMLS Stokes sphere-in-shear case (N = 8) solved by the Trilinos bridge (GMRES + ILUT,
# gmls.stokes_solver = iterative) equals the UMFPACK direct solve to the Krylov tolerance:
# relative residual 1e-8 set here, so the body velocities agree to well below 1e-6 (measured
# 3e-12 on 2026-12-17), on 1 and 2 ranks; the outcome is converged with an iteration count.
# The same with gmls.enrich = stokes (the Stokes-singularity enrichment): there GMRES + ILUT
# stagnated at residual 1 (1000 iterations) until the backend perturbed the ILU diagonal of
# enriched systems (rho = 1.05, GMLS_ENRICHED_ILU_RTHRESH; docs/gmls_solvers.md, "The enriched
# systems"); measured 2026-12-18 on one rank: 71 iterations (true residual 5.1e-9), bound 150.
# And on 2 ranks with the default gmls.solver.partition = coordinates (the rows moved to a
# recursive coordinate bisection of the points for the Krylov solve): measured 2026-12-18: 99
# iterations (true residual 5.7e-9), bound 150 as on one rank (~2x the one-rank count, the goal
# of issue 11 for 2 ranks); with the index partition (the rows as assembled) the per-rank ILUT
# does not converge on this system (residual 0.999 after 1000 iterations; docs/gmls_solvers.md,
# "Spatial partitions for the iterative solve").
set -euo pipefail
susp=$1 case=$2
cd "$(mktemp -d)"
common=(--set gmls.points_per_side=8)
"$susp" mobility "$case" "${common[@]}" > direct.json 2>/dev/null
"$susp" mobility "$case" "${common[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter1.json 2>/dev/null
mpiexec -n 2 "$susp" mobility "$case" "${common[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter2.json 2>/dev/null
enr=(--set gmls.enrich=stokes)
"$susp" mobility "$case" "${common[@]}" "${enr[@]}" > direct_enr.json 2>/dev/null
"$susp" mobility "$case" "${common[@]}" "${enr[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter1_enr.json 2>/dev/null
mpiexec -n 2 "$susp" mobility "$case" "${common[@]}" "${enr[@]}" --set gmls.stokes_solver=iterative \
  --set gmls.solver.tol=1e-8 > iter2_enr.json 2>/dev/null
/usr/bin/python3 - <<'PY'
import json
for ref, name in (("direct.json", "iter1.json"), ("direct.json", "iter2.json"),
                  ("direct_enr.json", "iter1_enr.json"), ("direct_enr.json", "iter2_enr.json")):
    d = json.load(open(ref))
    it = json.load(open(name))
    diff = max(abs(a - b) for key in ("velocity", "angular_velocity")
               for ra, rb in zip(d[key], it[key]) for a, b in zip(ra, rb))
    print(f"{name}: max |direct - iterative| = {diff:.2e}, iterations {it['solver']['iterations']}")
    assert diff < 1e-6, name
    assert it["solver"]["reason"] == "converged" and it["solver"]["iterations"] > 0, it["solver"]
    if "enr" in name:
        assert it["solver"]["iterations"] < 150, it["solver"]
PY
