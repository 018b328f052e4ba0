#!/usr/bin/env bash
# Extras of the partition study: the cut statistics, schwarz / schur with the coordinate partition,
# unenriched rho = 1, and 4 ranks (oversubscribed on the 2-core VM: iteration counts only).
cd /work/wt/partition && source scripts/env.sh
B=build/gmls/bench_gmls_solver_study
C="prec=ilut,rthresh=1.05,maxit=300"
f() { grep -v "row max\|per field"; }
echo "### np 2: cut statistics and schwarz / schur with the coordinate partition"; uptime
mpirun -np 2 $B shear 8 3 stokes "$C,part=coord" "prec=schwarz,rthresh=1.05,maxit=300,part=coord" "prec=schur,rthresh=1.05,maxit=300,part=coord" "prec=schwarz,rthresh=1.05,maxit=300,part=index" 2>&1 | f
for sc in "shear 8 2 stokes" "wall 8 2 stokes" "pair 8 2 stokes" "shear 12 2 stokes"; do
  echo "### np 2: $sc"; mpirun -np 2 $B $sc "$C,part=coord" "prec=schwarz,rthresh=1.05,maxit=300,part=coord" 2>&1 | f
done
echo "### unenriched, rho = 1 (the backend's setting for unenriched systems)"; uptime
for np in 1 2; do mpirun -np $np $B shear 8 3 none "prec=ilut,maxit=300,part=index" "prec=ilut,maxit=300,part=coord" 2>&1 | f; done
for np in 1 2; do mpirun -np $np $B shear 8 2 none "prec=ilut,maxit=300,part=index" "prec=ilut,maxit=300,part=coord" 2>&1 | f; done
echo "### np 4 (oversubscribed)"; uptime
for sc in "shear 8 3 stokes" "shear 8 2 stokes" "shear 12 2 stokes"; do
  echo "### np 4: $sc"; mpirun --oversubscribe -np 4 $B $sc "$C,part=index" "$C,part=coord" 2>&1 | f
done
echo "### done"
