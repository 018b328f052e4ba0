#!/usr/bin/python3
"""susp compare --steps K (issue 14: "solve the same scene (one mobility problem, or a short
run)"): each run takes K time steps and the per-body displacements are compared with the final
velocities. On the study-3 pair (cases/crossval_two_spheres.ini, lambda = 1, gap 0.1 a, no
lubrication) FCM at 3 and at 4 points per radius, 3 steps. Asserted:
- both runs carry steps = 3, the clock time_end = 3 time.dt and a displacement per body;
- each displacement equals time_end times the mean of the initial velocities (a compare without
  --steps) and the final ones to 1e-6 relative: the trapezoidal rule's error is
  (time_end^2 / 12) |V''|, ~1e-8 relative here (the approach speed changes by 4.5e-4 over the
  steps: the gap closes by 4.4e-4 a and FCM's squeeze mobility has the slope 0.57 per unit gap
  there, docs/cross_validation.md study 3), so a larger mismatch would be a step or bookkeeping
  error;
- the two grids' displacements differ by < 1e-6 relative: 100x the FCM resolution guard's
  predicted velocity error at 3 points per radius (8.7e-9, `susp plan` / fcm_resolution.c) —
  the difference is the grids' discretisation, integrated over the steps;
- compare.json's displacement entry recomputes from the runs (worst relative difference).
Usage: test_crossval_steps.py SUSP CASE OUTDIR"""
import json
import math
import shutil
import subprocess
import sys

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
p = subprocess.run([susp, "compare", case, "--backends", "fcm,fcm", "--run-set",
                    "2:fcm.points_per_radius=4", "--steps", "3", "--out", out],
                   capture_output=True, text=True)
print(p.stdout, p.stderr[-2000:])
assert p.returncode == 0, p.returncode
c = json.load(open(f"{out}/compare.json"))
runs = {r["label"]: r for r in c["runs"]}
p0 = subprocess.run([susp, "compare", case, "--backends", "fcm,fcm", "--run-set",
                     "2:fcm.points_per_radius=4", "--out", f"{out}/initial"], capture_output=True,
                    text=True)
assert p0.returncode == 0, p0.stderr[-2000:]
c0 = json.load(open(f"{out}/initial/compare.json"))
v0 = {r["label"]: r["velocity"] for r in c0["runs"]}
assert all("displacement" not in r for r in c0["runs"])
assert set(runs) == {"fcm#1", "fcm#2"}, runs.keys()
dt = None
for r in runs.values():
    assert r["steps"] == 3 and "time.steps=3" in r["settings"], r["settings"]
    dt = r["time_end"] / 3 if dt is None else dt
    assert abs(r["time_end"] - 3 * dt) <= 1e-15 * r["time_end"] and r["time_end"] > 0, r
    for d, v, u in zip(r["displacement"], r["velocity"], v0[r["label"]]):
        nd = math.sqrt(sum(x * x for x in d))
        mis = math.sqrt(sum((x - r["time_end"] * (y + z) / 2) ** 2 for x, y, z in zip(d, v, u)))
        assert nd > 0 and mis <= 1e-6 * nd, (d, v, mis / nd)
pair = c["pairs"][0]
disp = pair["displacement"]
A, B = runs["fcm#1"]["displacement"], runs["fcm#2"]["displacement"]
scale = max(math.sqrt(sum(x * x for x in row)) for row in A + B)
worst = max(math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b))) for a, b in zip(A, B)) / scale
assert abs(disp["worst_rel"] - worst) <= 1e-12 + 1e-9 * worst, (disp["worst_rel"], worst)
assert worst < 1e-6, worst
print(f"steps: displacement difference of the two grids {worst:.3g} relative")
