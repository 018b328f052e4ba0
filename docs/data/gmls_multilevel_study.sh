#!/usr/bin/env bash
# The multilevel study of docs/gmls_solvers.md ("Multilevel: field blocks with MueLu", 2026-12-18):
# GMRES + ILUT against schur + block M_A (lower block triangular, MueLu SA on A_uu with 3
# equations per node and on A_pp, 2 sweeps of symmetric Gauss-Seidel per level); sphere in shear.
# Writes to stdout (docs/data/gmls_multilevel_study.log).
cd "$(dirname "$0")/../.." && source scripts/env.sh
B=${STUDY_BIN:-build/gmls/bench_gmls_solver_study}
ILE="prec=ilut,rthresh=1.05,maxit=300"       # enriched systems: the backend's rho = 1.05
ILU="prec=ilut,maxit=300"                    # unenriched: rho = 1
ML="prec=schur,sinner=block,sblock=lower,sweeps=2,maxit=300"
EX="prec=schur,sinner=block,sblock=lower,svel=klu2,spres=klu2,maxit=300"  # exact blocks
run() { echo "### np $1: ${*:2}"; uptime; local np=$1; shift; mpirun -np $np $B "$@" 2>&1 | grep -v "row max\|per field"; }
run 1 shear 8 2 stokes $ILE $ML $EX
run 1 shear 12 2 stokes $ILE $ML $EX
run 1 shear 16 2 stokes $ILE $ML
run 1 shear 8 2 none $ILU $ML
run 1 shear 12 2 none $ILU $ML
run 1 shear 16 2 none $ILU $ML
run 1 shear 8 3 stokes $ILE $ML
run 2 shear 8 3 stokes $ILE,part=coord $ML,part=coord
run 2 shear 12 2 stokes $ILE,part=coord $ML,part=coord
run 2 shear 16 2 stokes $ILE,part=coord $ML,part=coord
# N = 24: no UMFPACK (STUDY_REF=first: ILUT's solution is the reference)
export STUDY_REF=first
run 1 shear 24 2 stokes $ILE $ML
run 1 shear 24 2 none $ILU $ML
run 2 shear 24 2 stokes $ILE,part=coord $ML,part=coord
echo "### done"; uptime
