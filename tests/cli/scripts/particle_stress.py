#!/usr/bin/python3
"""particle_stress.py SUSP CASE WORKDIR [--set k=v ...]: run CASE (one sphere at the centre
plane of a Couette channel, gamma = mu = 1) and check the particle stress outputs of seed eqs.
2.1.19-2.1.21 (docs/output.md): one /diagnostics/particle_stress row per frame, its
hydrodynamic part traceless and symmetric; relative_viscosity = 1 + sigma_yz / (mu gamma)
(seed eq. 2.2.5) per frame; summary.json's *_mean keys equal the means of the rows; and the
dilute limit: mu_r - 1 against Einstein's (5/2) phi, phi = (4/3) pi a^3 / V (Einstein 1906;
the stresslet of one sphere (20/3) pi mu a^3 E, Batchelor 1970), to 1 % (the walls at 11 a
and the FCM error change the stresslet by less: tests/cli/channel_mobility.sh)."""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

susp, case, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
r = subprocess.run([susp, "run", case, "--out", work] + sys.argv[4:], capture_output=True,
                   text=True)
if r.returncode != 0:
    print(r.stderr)
    sys.exit(1)
s = json.load(open(os.path.join(work, "summary.json")))
d = s["diagnostics"]
errors = []
with h5py.File(os.path.join(work, "run.h5"), "r") as h:
    nf = len(h["/particles/step"])
    P = np.array(h["/diagnostics/particle_stress/value"])
    Hy = np.array(h["/diagnostics/particle_stress_hydrodynamic/value"])
    C = np.array(h["/diagnostics/contact_stress/value"])
    mur = np.array(h["/diagnostics/relative_viscosity/value"])
if P.shape != (nf, 3, 3) or mur.shape != (nf,):
    errors.append("shapes %r, %r for %d frames" % (P.shape, mur.shape, nf))
else:
    for k in range(nf):
        if abs(np.trace(Hy[k])) > 1e-12 * np.abs(Hy[k]).max():
            errors.append("frame %d: hydrodynamic stress not traceless" % k)
        if np.abs(Hy[k] - Hy[k].T).max() > 1e-14 * np.abs(Hy[k]).max():
            errors.append("frame %d: hydrodynamic stress not symmetric" % k)
        if np.abs(P[k] - Hy[k] - C[k]).max() > 1e-15:
            errors.append("frame %d: total != hydrodynamic + contact" % k)
        if abs(mur[k] - (1.0 + P[k][1][2])) > 1e-14:
            errors.append("frame %d: relative_viscosity %r, 1 + sigma_yz %r" % (k, mur[k],
                                                                             1 + P[k][1][2]))
    if d["stress_frames"] != nf:
        errors.append("stress_frames %r, frames %d" % (d["stress_frames"], nf))
    if np.abs(np.array(d["particle_stress_mean"]) - P.mean(axis=0).ravel()).max() > 1e-15:
        errors.append("particle_stress_mean is not the mean of the frames")
    if np.abs(np.array(d["particle_stress"]) - P[-1].ravel()).max() > 0:
        errors.append("particle_stress is not the last frame's")
    if abs(d["relative_viscosity_mean"] - mur.mean()) > 1e-13:  # steady gamma = 1
        errors.append("relative_viscosity_mean %r, mean of frames %r"
                      % (d["relative_viscosity_mean"], mur.mean()))
L = s["scene"]["domain_length"]
phi = 4.0 / 3.0 * math.pi / (L[0] * L[1] * L[2])
dev = (d["relative_viscosity"] - 1.0) / (2.5 * phi) - 1.0
if abs(dev) > 0.01:
    errors.append("(mu_r - 1) / (5/2 phi) - 1 = %.3e (Einstein)" % dev)
if errors:
    print("particle_stress: FAIL: " + "; ".join(errors))
    sys.exit(1)
print("particle_stress: OK: %d frames, mu_r - 1 = %.6e, 5/2 phi = %.6e, deviation %.2e"
      % (nf, d["relative_viscosity"] - 1.0, 2.5 * phi, dev))
