#!/usr/bin/python3
"""susp compare --backends fcm,gmls on one sphere in the periodic box (issue 14): the GMLS run's
velocity (Hasimoto frame: zero mean fluid velocity) is shifted into FCM's frame (zero mean over
the box) by V_box = V - vol V / L^3, exactly what `susp mobility` gives minus the shift; both runs
solve the same problem and every value is finite. The drag itself is printed, not asserted:
GMLS's translating-body drag is the open defect of issue 11 (docs/cross_validation.md, study 1).
Second part: the same sphere 1 a off the box centre in the periodic shear u_z = y - L/2 (force-
and torque-free). By the lattice's point symmetry about each centre the disturbance is odd
there, so the sphere translates with the background at its centre, V = u_inf(x) = (0, 0, 1), in
either frame, and the whole-box mean of the disturbance is zero: the frame shift
sum_j vol_j (V_j - u_inf(x_j)) / L^3 must vanish (to GMLS's error in V', measured 4e-4 at N = 8,
docs/gmls_stokes.md; 6.8e-3 off-centre here), where leaving u_inf in (the code before 2026-12-18) gives vol / L^3 = 0.065.
Usage: test_crossval_gmls_frame.py SUSP CASE OUTDIR"""
import json
import math
import subprocess
import sys

susp, case, out = sys.argv[1:4]
n8 = "gmls.points_per_side=8"
subprocess.run([susp, "compare", case, "--backends", "fcm,gmls", "--set", n8, "--out", out, "--log", "warn"],
               check=True)
with open(out + "/compare.json") as f:
    d = json.load(f)
runs = {r["label"]: r for r in d["runs"]}
raw = json.loads(subprocess.run([susp, "mobility", case, "--set", "scene.backend=gmls", "--set", n8],
                                check=True, capture_output=True, text=True).stdout)["velocity"][0]
L, a = 4.0, 1.0  # cases/crossval_periodic_sphere.ini
frac = 4 / 3 * math.pi * a**3 / L**3
g = runs["gmls"]
for c in range(3):
    shift = frac * raw[c]
    assert abs(g["frame_shift"][c] - shift) <= 1e-14 * (1 + abs(shift)), (c, g["frame_shift"], shift)
    assert abs(g["velocity"][0][c] - (raw[c] - shift)) <= 1e-14 * (1 + abs(raw[c])), c
assert runs["fcm"]["frame_shift"] == [0.0, 0.0, 0.0]
(pair,) = d["pairs"]
assert pair["same_problem"] is True and g["problem"] == runs["fcm"]["problem"] == "triply periodic box"
for r in runs.values():
    for q in ("velocity", "angular_velocity", "stresslet"):
        assert all(math.isfinite(x) for row in r[q] for x in row), (r["label"], q)
for q in ("velocity", "angular_velocity", "stresslet"):
    assert all(math.isfinite(pair[q][k]) for k in ("worst_abs", "worst_rel", "rms_abs", "rms_rel", "scale"))
K = {lab: 1 / (6 * math.pi * r["velocity"][0][0]) for lab, r in runs.items()}
print(f"K (a/L = 0.25): FCM {K['fcm']:.4f}, GMLS N = 8 {K['gmls']:.4f} (Hasimoto / Sangani & Acrivos series "
      f"2.844 at phi = 0.0654, scripts/crossval_periodic_sphere; the GMLS drag defect of issue 11); frame shift {g['frame_shift'][0]:.3e}")

# the sheared lattice, sphere at y = L/2 + 1
import os
os.makedirs(out + "/shear", exist_ok=True)
with open(out + "/shear/sphere.csv", "w") as f:
    f.write("x,y,z,radius\n2,3,2,1\n")
with open(case) as f:
    text = f.read()
text = text.replace("effects = rotation, stresslet, external_force", "effects = rotation, stresslet")
text = text.replace("kind = none", "kind = linear\ngradient = 0, 0, 0,  0, 0, 0,  0, 1, 0")
text = text.replace("file = crossval_periodic_sphere.csv", "file = sphere.csv")
with open(out + "/shear/case.ini", "w") as f:
    f.write(text)
subprocess.run([susp, "compare", out + "/shear/case.ini", "--backends", "fcm,gmls", "--set", n8, "--out",
                out + "/shear", "--log", "warn"], check=True)
with open(out + "/shear/compare.json") as f:
    d = json.load(f)
runs = {r["label"]: r for r in d["runs"]}
g, fc = runs["gmls"], runs["fcm"]
print("shear: GMLS frame shift", g["frame_shift"], "V", g["velocity"][0], "FCM V", fc["velocity"][0])
# GMLS's own V' at N = 8 on the jittered cloud (not symmetric) is 6.8e-3 (measured), so the
# shift is frac V' ~ 4.7e-4; the bound 2e-2 frac is 50x below what the background left in gives
assert max(abs(x) for x in g["frame_shift"]) < 2e-2 * frac, g["frame_shift"]
for r in (g, fc):  # V = u_inf at the centre (0, 0, 1): FCM to its solver tolerance, GMLS to 2e-2
    v = r["velocity"][0]
    tol = 2e-2 if r is g else 1e-5
    assert abs(v[0]) < tol and abs(v[1]) < tol and abs(v[2] - 1.0) < tol, (r["label"], v)
print("GMLS frame shift and JSON as expected")
