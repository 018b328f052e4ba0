#!/usr/bin/python3
"""susp verify against GMLS (issue 14, acceptance 2): the eight-sphere FCM run of
cli.crossval_verify (periodic box 12^3 a, smallest gap 0.12 a, rotation + stresslets + forces and
torques, 1.5 points per radius) is verified at its frame 0 against the GMLS backend with the
Stokes enrichment (gmls.enrich = stokes, gmls.enrich_centres = nearest: with all centres the
stencils in the cluster need more neighbours than they have), N = 12 points per side
(h = 1 a). Asserted:
- verify exits 0 and verify_frame0.json names GMLS as the reference, says it is enriched, and
  holds finite per-body velocity, angular velocity and stresslet differences for all 8 bodies,
  with their gaps;
- the RMS relative velocity difference is below 0.169 = the resolution guard's predicted error
  of the FCM run (0.119 at 1.5 points per radius, fcm/fcm_resolution.c, printed by the run) +
  the enriched GMLS model's 5 % (app/plan.c [GE]; the gaps here are below the GMLS spacing, so
  this is the model's figure, not a bound on GMLS). Measured 2026-12-18: 0.126 at N = 12 and
  0.125 at N = 16 (unenriched GMLS at N = 12: 0.507, its known drag defect).
Usage: test_crossval_verify_gmls.py SUSP CASE OUTDIR"""
import json
import math
import os
import shutil
import subprocess
import sys

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
here = os.path.dirname(os.path.abspath(case))


def run(*args):
    p = subprocess.run([susp, *args], capture_output=True, text=True, cwd=here)
    print(" ".join(args), "->", p.returncode)
    print(p.stdout[-3000:], p.stderr[-2000:])
    return p


assert run("run", case, "--out", f"{out}/run", "--set", "time.steps=0").returncode == 0
p = run("verify", f"{out}/run/run.h5", "--frame", "0", "--backend", "gmls", "--out", f"{out}/ver",
        "--set", "gmls.points_per_side=12", "--set", "gmls.enrich=stokes",
        "--set", "gmls.enrich_centres=nearest")
assert p.returncode == 0
v = json.load(open(f"{out}/ver/verify_frame0.json"))
assert v["reference_backend"] == "gmls" and v["production_backend"] == "fcm", v
assert "with the Stokes enrichment" in v["note"], v["note"]
assert v["particles"] == 8 and len(v["bodies"]) == 8
e = v["errors"]
for q in ("velocity", "angular_velocity", "stresslet"):
    assert len(e[q]["rel"]) == 8 and all(math.isfinite(x) and x >= 0 for x in e[q]["rel"]), e[q]
assert all(math.isfinite(b["gap_over_radius"]) for b in v["bodies"])
rms = e["velocity"]["rms_rel"]
print(f"GMLS-enriched reference vs FCM (1.5 points per radius): rms velocity {rms:.4g}")
assert 0.0 < rms < 0.119 + 0.05, rms
