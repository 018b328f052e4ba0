#!/usr/bin/python3
"""susp compare skips a backend that cannot run the case, with its reason (issue 14): the GMLS
backend on a case with the lubrication effect (it supports rotation, stresslet and
external_force only), and the test-only toy backend, which the susp program does not build;
--refine adds FCM's reference run (finer grid, tighter tolerances) and says that a backend
without resolution settings (self) has none.
Usage: test_crossval_skip.py SUSP LUBRICATION_CASE SINGLE_SPHERE_CASE OUTDIR"""
import json
import math
import subprocess
import sys

susp, case, single, out = sys.argv[1:5]
p = subprocess.run([susp, "compare", case, "--backends", "fcm,gmls,toy", "--refine", "--out", out],
                   capture_output=True, text=True)
print(p.stdout, p.stderr)
assert p.returncode == 0, p.returncode
with open(out + "/compare.json") as f:
    d = json.load(f)
skipped = {r["label"]: r["reason"] for r in d["skipped"]}
print(skipped)
gm = skipped.get("gmls", "")
if "not built" not in gm:  # a build with GMLS refuses the effect
    assert "lubrication" in gm, gm
assert "toy" in skipped and "not built" in skipped["toy"], skipped
assert "gmls.ref" in skipped and "was skipped" in skipped["gmls.ref"], skipped
assert "skipped" in p.stdout and "lubrication" in p.stdout or "not built" in p.stdout
runs = {r["label"]: r for r in d["runs"]}
assert set(runs) == {"fcm", "fcm.ref"}, runs.keys()
ref = runs["fcm.ref"]
assert ref["reference"] is True and "fcm.points_per_radius=4.5" in ref["settings"], ref["settings"]
assert "fcm.envelope_tol=9.9999999999999998e-13" in ref["settings"], ref["settings"]
for r in runs.values():
    for q in ("velocity", "angular_velocity", "stresslet"):
        assert r[q] is not None and all(math.isfinite(x) for row in r[q] for x in row), (r["label"], q)
pairs = {(p["a"], p["b"]): p for p in d["pairs"]}
assert set(pairs) == {("fcm", "fcm.ref")}, pairs.keys()
# FCM with lubrication at the case's grid against its reference: the default grid is within
# 3e-7 of exact FCM for one sphere (docs/accuracy_cost_fcm_periodic.md) and the solver
# tolerances are 1e-6 (stresslet CG, lubrication GMRES), so the velocities agree to 1e-5 of scale
fr = pairs[("fcm", "fcm.ref")]["velocity"]
print("fcm vs fcm.ref velocity worst rel", fr["worst_rel"])
assert fr["worst_rel"] < 1e-5, fr["worst_rel"]
# self (free draining) has nothing to refine; one sphere at a/L = 0.1: FCM's periodic drag
# 1 - 2.837297 (a/L) + 4 (a/L)^3 (Hasimoto 1959) against self's 1: |difference| / scale = 0.2797
p = subprocess.run([susp, "compare", single, "--backends", "fcm,self", "--refine", "--out", out],
                   capture_output=True, text=True)
print(p.stdout, p.stderr)
assert p.returncode == 0, p.returncode
with open(out + "/compare.json") as f:
    d = json.load(f)
skipped = {r["label"]: r["reason"] for r in d["skipped"]}
assert "no resolution setting" in skipped.get("self.ref", ""), skipped
pairs = {(p["a"], p["b"]): p for p in d["pairs"]}
fs = pairs[("fcm", "self")]["velocity"]["worst_rel"]
x = 0.1
assert abs(fs - (2.837297 * x - 4 * x**3)) < 1e-5, fs
print("skips and reference run as expected")
