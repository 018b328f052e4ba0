#!/usr/bin/env bash
# The partition study of docs/gmls_solvers.md ("Spatial partitions", 2026-12-18).
cd /work/wt/partition && source scripts/env.sh
B=build/gmls/bench_gmls_solver_study
C="prec=ilut,rthresh=1.05,maxit=300"
run() { echo "### np $1: $2 $3 $4 $5"; uptime; mpirun -np $1 $B $2 $3 $4 $5 "$C,part=index" "$C,part=coord" 2>&1 | grep -v "row max\|per field"; }
for sc in "shear 8 3 stokes" "shear 8 2 stokes" "wall 8 2 stokes" "pair 8 2 stokes" "shear 12 2 stokes" "shear 8 3 none" "shear 16 2 stokes"; do
  run 1 $sc
  run 2 $sc
done
echo "### done"
