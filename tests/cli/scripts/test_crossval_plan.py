#!/usr/bin/python3
"""susp plan and scene.backend = auto by accuracy (issue 14): on the default case, a dense FCM
box (95 spheres, phi 0.4, lubrication), a spheroid in shear and a sphere in a pipe, plan picks a
backend with a reason, and the figures it prints are in plan.json. Asserted:
- default case: FCM (GMLS does not simulate contact forces: skipped with that reason);
- dense box: FCM, meeting the tolerance 1e-2 at the cheapest grid, whose predicted error is the
  discretisation model plus the lubricated gap model (app/plan.c, docs/cross_validation.md
  study 3); without lubrication (--set scene.effects) FCM's predicted error is larger and the
  plan says to add lubrication;
- spheroid (gmls.body_shape = ellipsoid) and pipe (gmls.container = pipe): GMLS, FCM refused
  with the reason; GMLS's predicted error stays at or above the measured floor 2.6 % (m = 3,
  a / h_s = 12: docs/accuracy_cost_gmls_stokes.md), so it does NOT meet 1e-2, and says so;
- a tighter scene.tolerance cannot lower a predicted error: the settings it picks are at least
  as fine (dense box: points per radius at 1e-4 >= at 1e-2);
- `susp run` on an auto case (default case, 2 steps) stores the reason and the predicted error,
  seconds per step and memory of the chosen backend in summary.json, equal to plan.json's.
Usage: test_crossval_plan.py SUSP DEFAULT_CASE DENSE_CASE SPHEROID_CASE PIPE_CASE OUTDIR [nogmls]"""
import json
import math
import re
import shutil
import subprocess
import sys

susp, default, dense, spheroid, pipe, out = sys.argv[1:7]
gmls = len(sys.argv) < 8
shutil.rmtree(out, ignore_errors=True)


def plan(case, name, *sets):
    p = subprocess.run([susp, "plan", case, "--out", f"{out}/{name}", *sets], capture_output=True,
                       text=True)
    print(name, p.returncode, p.stdout, p.stderr[-1500:])
    assert p.returncode == 0, p.returncode
    assert "choice" in p.stdout and "--" in p.stdout
    d = json.load(open(f"{out}/{name}/plan.json"))
    assert d["reason"].startswith("auto:"), d["reason"]
    return d, {b["backend"]: b for b in d["backends"]}


d, b = plan(default, "default")
assert d["choice"] == "fcm", d["choice"]
assert b["fcm"]["runnable"] and math.isfinite(b["fcm"]["case_seconds_per_step"])
if gmls:
    assert not b["gmls"]["runnable"] and "contact" in b["gmls"]["reason"], b["gmls"]

d, b = plan(dense, "dense")
f = b["fcm"]
assert d["choice"] == "fcm" and f["meets_tolerance"] and f["error"] <= 1e-2, f
assert 0 < f["case_error"] <= 1e-2 and "with lubrication" in f["detail"], f
ppr = float(re.search(r"points_per_radius=([0-9.]+)", f["settings"]).group(1))
d2, b2 = plan(dense, "dense_plain", "--set", "scene.effects=rotation,stresslet,external_force")
f2 = b2["fcm"]
assert f2["case_error"] > 10 * f["case_error"], (f2["case_error"], f["case_error"])
assert "no lubrication" in f2["detail"] and "add lubrication" in f2["settings"], f2
assert d2["choice"] in ("fcm", "gmls")
d3, b3 = plan(dense, "dense_tight", "--set", "scene.tolerance=1e-4")
ppr3 = float(re.search(r"points_per_radius=([0-9.]+)", b3["fcm"]["settings"]).group(1))
assert ppr3 >= ppr and b3["fcm"]["error"] <= b["fcm"]["error"] + 1e-15, (ppr, ppr3)

if gmls:
    for case, name, word in ((spheroid, "spheroid", "ellipsoid"), (pipe, "pipe", "pipe")):
        d, b = plan(case, name)
        assert d["choice"] == "gmls" and word in d["reason"], d["reason"]
        assert not b["fcm"]["runnable"] and word in b["fcm"]["reason"], b["fcm"]
        g = b["gmls"]
        assert g["runnable"] and not g["meets_tolerance"] and g["error"] >= 0.026 - 1e-12, g
        assert g["case_error"] >= g["error"] and g["memory_bytes"] > 0, g

# auto in a run: the reason and predictions reach summary.json
p = subprocess.run([susp, "run", default, "--out", f"{out}/run", "--set", "time.steps=2"],
                   capture_output=True, text=True)
print(p.stderr[-1500:])
assert p.returncode == 0
s = json.load(open(f"{out}/run/summary.json"))["scene"]
d, b = plan(default, "default")
assert s["backend"] == "fcm" and s["backend_reason"] == d["reason"], s
assert s["tolerance"] == 1e-2
assert s["predicted_error"] == b["fcm"]["case_error"], (s, b["fcm"])
assert s["predicted_seconds_per_step"] == b["fcm"]["case_seconds_per_step"]
assert s["predicted_memory_bytes"] == b["fcm"]["case_memory_bytes"]
print("plan: backends chosen with reasons")
