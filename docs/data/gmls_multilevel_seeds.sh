#!/usr/bin/env bash
# Cloud-seed sensitivity of the multilevel study (docs/gmls_solvers.md, "Multilevel"): the
# jittered cloud with STUDY_SEED = 2 and 3 (the tables use seed 1), one rank, enriched m = 2,
# STUDY_REF=first (no UMFPACK). Writes to stdout (docs/data/gmls_multilevel_seeds.log).
cd "$(dirname "$0")/../.." && source scripts/env.sh
B=${STUDY_BIN:-build/gmls/bench_gmls_solver_study}
ML="prec=schur,sinner=block,sblock=lower,sweeps=2,maxit=300"
IL="prec=ilut,rthresh=1.05,maxit=300"
export STUDY_REF=first
run() { echo "### np 1: STUDY_SEED=$1 shear $2 2 stokes ${*:3}"; uptime; STUDY_SEED=$1 $B shear $2 2 stokes "${@:3}" 2>&1 | grep '^{"config'; }
run 2 24 $ML
run 2 32 $ML
run 2 12 $IL $ML
run 2 16 $IL $ML
run 3 12 $ML
run 3 24 $ML
run 3 32 $ML
run 2 32 $IL
echo "### done"; uptime
