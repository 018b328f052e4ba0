#!/usr/bin/python3
"""susp plan and scene.backend = auto by accuracy (issue 14): on the default case, a dense FCM
box (95 spheres, phi 0.4, lubrication), a spheroid in shear and a sphere in a pipe, plan picks a
backend with a reason, and the figures it prints are in plan.json. Asserted:
- default case: FCM (GMLS does not simulate contact forces: skipped with that reason);
- FCM's modelling error follows the scene (app/plan.c [X1], [X3], [X4]): the default case's
  contact gaps without lubrication are 100 % and the plan says to add lubrication, which cuts it
  by more than 10x; the dense settling box is held to the cubic array's error (study 1, >= 23.7 %)
  and meets only a loose tolerance; the same box sheared with force-free spheres gets study 4's
  sheared-suspension error (1.1 % with lubrication, 1.55 % without), which lubrication does not
  halve; study 4's disordered 16-sphere box at phi 0.5 (crossval_bcc16_disordered.ini, found
  beside DENSE_CASE) gets the phi 0.5 entry with lubrication (1.06 %) and the pair table at its
  0.109 a gap without;
- spheroid (gmls.body_shape = ellipsoid) and pipe (gmls.container = pipe): GMLS, FCM refused
  with the reason; for the spheroid (not enriched) GMLS's predicted error stays at or above the
  measured floor 2.6 % (m = 3, a / h_s = 12: docs/accuracy_cost_gmls_stokes.md), so it does NOT
  meet 1e-2, and says so; the pipe case sets gmls.enrich = stokes, so its error is the enriched
  model [GE] of app/plan.c (the clearance in spacings): 5 % at the case's c / h = 3, and a finer
  lattice meets 1e-2;
- a tighter scene.tolerance cannot lower a predicted error: the settings it picks are at least
  as fine (dense box: points per radius at 1e-4 >= at 1e-2);
- `susp run` on an auto case (default case, 2 steps) stores the reason and the predicted error,
  seconds per step and memory of the chosen backend in summary.json, equal to plan.json's (plan
  given the run's time.steps: the cost averages the RK3 start over the steps);
- the cost model's solve counts (`susp check`) against the runs': mobility solves per step
  exact (default, 2 steps: 7 / 3; verify8, 12 steps: 17 / 13), Stokes solves per step exact
  without stresslets (7 / 3) and within 2x with them (verify8; the CG iterations are a model),
  and within 2x for the lubricated dense box with the lean warm start (8 steps).
Usage: test_crossval_plan.py SUSP DEFAULT_CASE DENSE_CASE SPHEROID_CASE PIPE_CASE OUTDIR [nogmls]"""
import json
import math
import os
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

# FCM's modelling error of a scene (app/plan.c [X1], [X3], [X4]; docs/cross_validation.md "susp
# plan"). Default case (force-driven, phi 0.1, contact gaps 0.07 a, no lubrication): the pair
# table at 0.07 a is 100 %; lubrication would cut it to the cubic array's error at phi 0.1 (study
# 1: 0.34 % at phi 0.064, 2.6 % at 0.125), so the plan says to add it, and with it the predicted
# error is more than 10x smaller.
d, b = plan(default, "default_lub0")
f0 = b["fcm"]
assert f0["case_error"] == 1.0 and "lubrication to scene.effects" in f0["settings"], f0
d, b = plan(default, "default_lub", "--set",
              "scene.effects=external_force,contact,stresslet,lubrication")
f1 = b["fcm"]
assert f1["case_error"] < f0["case_error"] / 10 and "cubic-array" in f1["detail"], f1
assert 0.0034 <= f1["case_error"] <= 0.026 + 1e-3, f1

# Dense box (force-driven, phi 0.40, lubrication): the cubic array's error (study 1: 23.7 % at
# phi 0.343 against Zick & Homsy 1982, larger above) dominates the lubricated pair table, so no
# grid meets 1e-2; at a tolerance of 0.5 the cheapest grid meets it.
d, b = plan(dense, "dense")
f = b["fcm"]
assert d["choice"] == "fcm" and not f["meets_tolerance"] and f["case_error"] >= 0.237, f
assert "cubic-array" in f["detail"] and "add lubrication" not in f["settings"], f
d, b = plan(dense, "dense_loose", "--set", "scene.tolerance=0.5")
f = b["fcm"]
assert f["meets_tolerance"] and f["error"] <= 0.5, f
ppr = float(re.search(r"points_per_radius=([0-9.]+)", f["settings"]).group(1))
d2, b2 = plan(dense, "dense_plain", "--set", "scene.effects=rotation,stresslet,external_force")
f2 = b2["fcm"]
assert f2["case_error"] >= b["fcm"]["case_error"], (f2["case_error"], b["fcm"]["case_error"])
assert "cubic-array" in f2["detail"] or "no lubrication" in f2["detail"], f2
assert d2["choice"] in ("fcm", "gmls")
d3, b3 = plan(dense, "dense_tight", "--set", "scene.tolerance=1e-4")
ppr3 = float(re.search(r"points_per_radius=([0-9.]+)", b3["fcm"]["settings"]).group(1))
assert ppr3 >= ppr and b3["fcm"]["error"] <= f["error"] + 1e-15, (ppr, ppr3)

# The same box sheared (u_z = y) with force-free spheres, smallest gap 0.27 a, phi 0.4: study 4's
# table (app/plan.c [X4]: 8 spheres, gaps 0.29-0.39 a, against the Richardson limit of enriched
# GMLS): with lubrication 1.12 %, without 1.55 % (RMS velocities), so neither meets 1e-2, the
# lubricated one meets 3e-2, and lubrication is not suggested (it would not halve the error).
shear = ("--set", "flow.kind=linear", "--set", "flow.gradient=0,0,0,0,0,0,0,1,0", "--set",
         "particles.force=0,0,0", "--set", "time.steps=0")
d, b = plan(dense, "sheared", *shear, "--set", "scene.effects=rotation,stresslet,lubrication")
f = b["fcm"]
assert not f["meets_tolerance"] and 0.0105 <= f["case_error"] <= 0.0115, f
assert "sheared suspension" in f["detail"], f
d, b = plan(dense, "sheared_loose", *shear, "--set", "scene.effects=rotation,stresslet,lubrication",
            "--set", "scene.tolerance=3e-2")
assert b["fcm"]["meets_tolerance"], b["fcm"]
d, b = plan(dense, "sheared_plain", *shear, "--set", "scene.effects=rotation,stresslet")
fp = b["fcm"]
assert 0.0150 <= fp["case_error"] <= 0.0160 and fp["case_error"] > f["case_error"], fp
assert "add lubrication" not in fp["settings"], fp

# phi 0.5 (app/plan.c [X4], the disordered 16-sphere box of docs/cross_validation.md study 4,
# crossval_bcc16_disordered.ini beside the dense case: phi 0.5 to 1e-12, smallest gap 0.109 a):
# with lubrication the table's 1.06 % (the pair table at 0.109 a, 8e-4, is smaller); without it
# the pair table at 0.109 a (about 90 %) is larger than the table's 4.14 % and is taken.
bcc = os.path.join(os.path.dirname(dense), "crossval_bcc16_disordered.ini")
d, b = plan(bcc, "bcc16")
f = b["fcm"]
assert abs(d["volume_fraction"] - 0.5) < 1e-9 and abs(d["min_gap_over_radius"] - 0.109) < 1e-3, d
assert 0.0101 <= f["case_error"] <= 0.0111 and "sheared suspension" in f["detail"], f
d, b = plan(bcc, "bcc16_plain", "--set", "scene.effects=rotation,stresslet")
assert b["fcm"]["case_error"] >= 0.0414 and "pair table" in b["fcm"]["detail"], b["fcm"]

if gmls:
    for case, name, word in ((spheroid, "spheroid", "ellipsoid"), (pipe, "pipe", "pipe")):
        d, b = plan(case, name)
        assert d["choice"] == "gmls" and word in d["reason"], d["reason"]
        assert not b["fcm"]["runnable"] and word in b["fcm"]["reason"], b["fcm"]
        g = b["gmls"]
        if name == "spheroid":
            assert g["runnable"] and not g["meets_tolerance"] and g["error"] >= 0.026 - 1e-12, g
        else:  # enriched: [GE] at c / h = 0.25 / (1/12) = 3 is 5 %; N = 24 gives c / h = 6
            assert abs(g["case_error"] - 0.05) < 1e-12 and "enriched" in g["detail"], g
            assert g["runnable"] and g["meets_tolerance"] and g["error"] <= 1e-2, g
        assert g["case_error"] >= g["error"] and g["memory_bytes"] > 0, g

# auto in a run: the reason and predictions reach summary.json
p = subprocess.run([susp, "run", default, "--out", f"{out}/run", "--set", "time.steps=2"],
                   capture_output=True, text=True)
print(p.stderr[-1500:])
assert p.returncode == 0
s = json.load(open(f"{out}/run/summary.json"))["scene"]
# the same time.steps as the run: the cost model averages the RK3 start over the case's steps
d, b = plan(default, "default2", "--set", "time.steps=2")
assert s["backend"] == "fcm" and s["backend_reason"] == d["reason"], s
assert s["tolerance"] == 1e-2
assert s["predicted_error"] == b["fcm"]["case_error"], (s, b["fcm"])
assert s["predicted_seconds_per_step"] == b["fcm"]["case_seconds_per_step"]
assert s["predicted_memory_bytes"] == b["fcm"]["case_memory_bytes"]


# The cost model's solve counts (fcm/fcm_resolution.c, "cost"; `susp check` prints them) against
# the run's: mobility solves per timed step = (3 min(S, 2) + max(S - 2, 0) + 1) / (S + 1) (RK3
# start, AB3, the closing evaluation; exact), and Stokes solves per step (fcm.spread calls):
# exact without stresslets (one per mobility solve); with stresslets the CG iterations are a
# model (cold and warm-started counts fitted on crossval_verify8 among others): within 2x,
# the goal of the benchmark (scripts/bench_plan).
def model_counts(case, *sets):
    p = subprocess.run([susp, "check", case, *sets], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-1500:]
    m = re.search(r"fcm cost +about ([0-9.e+-]+) s per step, CPU seconds on one core \(([0-9.e+-]+) "
                  r"mobility and ([0-9.e+-]+) Stokes solves per step", p.stdout)
    assert m, p.stdout
    return float(m.group(2)), float(m.group(3))


def run_counts(case, name, *sets):
    p = subprocess.run([susp, "run", case, "--out", f"{out}/{name}", *sets], capture_output=True,
                       text=True)
    assert p.returncode == 0, p.stderr[-1500:]
    sm = json.load(open(f"{out}/{name}/summary.json"))
    steps = sm["timers"]["step"]["count"]
    return sm["solver"]["solves"] / steps, sm["timers"]["fcm.spread"]["count"] / steps


mob, stokes = model_counts(default, "--set", "time.steps=2")
sm = json.load(open(f"{out}/run/summary.json"))
steps = sm["timers"]["step"]["count"]
assert steps == 3 and abs(mob - 7 / 3) < 5e-3 and abs(stokes - 7 / 3) < 5e-3, (mob, stokes)
assert sm["solver"]["solves"] == 7 and sm["timers"]["fcm.spread"]["count"] == 7, sm["timers"]
verify8 = os.path.join(os.path.dirname(dense), "crossval_verify8.ini")
sets = ("--set", "time.steps=12", "--set", "time.output_every=0")
mob, stokes = model_counts(verify8, *sets)
rmob, rstokes = run_counts(verify8, "verify8", *sets)
assert abs(mob - 17 / 13) < 5e-3 and abs(rmob - 17 / 13) < 1e-12, (mob, rmob)
assert 0.5 <= rstokes / stokes <= 2.0, (rstokes, stokes)
# the lubricated dense box with the lean warm start (the default; fcm_resolution.c: warm solves
# 1 + 1/16 + 0.4 GMRES): Stokes solves per step within 2x (measured 4.78 against 5.03 modelled)
sets8 = ("--set", "time.steps=8", "--set", "time.output_every=0")
_, lstokes = model_counts(dense, *sets8)
_, lrstokes = run_counts(dense, "dense8", *sets8)
assert 0.5 <= lrstokes / lstokes <= 2.0, (lrstokes, lstokes)
print(f"dense box, lean lubrication: {lrstokes:.3g} Stokes solves per step (model {lstokes:.3g})")
print(f"cost counts: default 7 / 3 mobility and Stokes solves per step as modelled; verify8 "
      f"{rmob:.4g} mobility (model {mob:.4g}), {rstokes:.3g} Stokes solves per step (model "
      f"{stokes:.3g})")
print("plan: backends chosen with reasons")
