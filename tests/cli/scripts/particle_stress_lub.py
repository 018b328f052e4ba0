#!/usr/bin/python3
"""particle_stress_lub.py SUSP CASE WORKDIR: run CASE (two equal spheres on the x axis at gap
0.1 a, squeezed by equal and opposite forces along x, tests/cli/cases/lubric_stress_pair.ini) and
check the lubrication part of the particle stress (seed eq. 2.1.17; docs/output.md):
/diagnostics/particle_stress_lubrication per frame and diagnostics.particle_stress_lubrication in
summary.json (the last frame's). Reference: the symmetry of the configuration. The pair is
axisymmetric about x, so each part of its stresslet is proportional to (e_x e_x - I/3): traceless,
off-diagonal entries zero and yy = zz (Batchelor & Green 1972: the pair stresslet along the line
of centres); the pair is inside the lubrication cut-off (0.8), so the part is not zero, and it is
a part of the hydrodynamic stress, which the run also writes (its FCM remainder is axisymmetric
too)."""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

susp, case, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
r = subprocess.run([susp, "run", case, "--out", work], capture_output=True, text=True)
if r.returncode != 0:
    print(r.stderr)
    sys.exit(1)
d = json.load(open(os.path.join(work, "summary.json")))["diagnostics"]
errors = []
with h5py.File(os.path.join(work, "run.h5"), "r") as h:
    L = np.array(h["/diagnostics/particle_stress_lubrication/value"])
    H = np.array(h["/diagnostics/particle_stress_hydrodynamic/value"])
scale = np.abs(L[-1]).max()
if scale == 0.0:
    errors.append("lubrication stress is zero for a pair inside the cut-off")
for name, T in (("lubrication", L[-1]), ("FCM remainder", H[-1] - L[-1])):
    s = np.abs(T).max()
    off = max(abs(T[0][1]), abs(T[0][2]), abs(T[1][2]), abs(T[1][0]), abs(T[2][0]), abs(T[2][1]))
    if abs(np.trace(T)) > 1e-12 * s:
        errors.append("%s part not traceless: %r" % (name, T))
    if off > 1e-9 * s or abs(T[1][1] - T[2][2]) > 1e-9 * s:
        errors.append("%s part not axisymmetric about x: %r" % (name, T))
if np.abs(np.array(d["particle_stress_lubrication"]) - L[-1].ravel()).max() > 0:
    errors.append("summary's particle_stress_lubrication is not the last frame's")
if errors:
    print("particle_stress_lub: FAIL: " + "; ".join(errors))
    sys.exit(1)
print("particle_stress_lub: OK: lubrication xx %.6e, hydrodynamic xx %.6e (lubrication share %.3f)"
      % (L[-1][0][0], H[-1][0][0], L[-1][0][0] / H[-1][0][0]))
