#!/usr/bin/env bash
# N = 32 of the multilevel study (docs/gmls_solvers.md, "Multilevel"), one rank, no UMFPACK
# (STUDY_REF=first: ILUT's solution is the reference), peak memory from /usr/bin/time -v.
# Writes to stdout (docs/data/gmls_multilevel_study32.log).
cd "$(dirname "$0")/../.." && source scripts/env.sh
B=${STUDY_BIN:-build/gmls/bench_gmls_solver_study}
ML="prec=schur,sinner=block,sblock=lower,sweeps=2,maxit=300"
export STUDY_REF=first
for e in "stokes prec=ilut,rthresh=1.05,maxit=300" "none prec=ilut,maxit=300"; do
  echo "### np 1: shear 32 2 $e $ML"; uptime
  /usr/bin/time -v $B shear 32 2 $e $ML 2>&1 | grep -v "row max\|per field" | grep "^{\|Maximum resident\|Elapsed"
done
echo "### done"; uptime
