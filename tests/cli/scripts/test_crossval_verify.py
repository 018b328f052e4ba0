#!/usr/bin/python3
"""susp verify on a frame of a small FCM run (issue 14): eight spheres in a periodic box (smallest
gap 0.12 a), rotation + stresslets + forces and torques, 4 steps at 1.5 and at 2 points per
radius. Each run's frame 1 (step 2) is verified against the FCM reference (grid spacing / 2,
tolerances x 1e-3) with --replay. Asserted:
- the refined-vs-production difference shrinks when the production grid is refined (1.5 -> 2
  points per radius): the velocity error at 2 is below half that at 1.5, and likewise the
  angular velocity (FCM's grid error falls fast with a/h: docs/accuracy_cost_fcm_periodic.md);
- it is plausible: above 1e-7 (the two grids differ) and below 0.119, the resolution guard's
  predicted error at 1.5 points per radius (fcm/fcm_resolution.c, printed by the run);
- the stored velocities are the solve of the stored configuration: stored vs re-solved at the
  production settings within 1e-5 of scale (fcm.stresslet_tol = 1e-6, default);
- the per-body differences and gaps in verify_frame1.json are recomputed here from its runs and
  positions (minimum image), worst and RMS too; verify_frame1.h5 holds the same numbers;
- the run's summary.json lists the verification (a second verify replaces, not duplicates it).
Usage: test_crossval_verify.py SUSP CASE OUTDIR"""
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)


def run(*args):
    p = subprocess.run([susp, *args], capture_output=True, text=True)
    print(" ".join(args), "->", p.returncode)
    print(p.stdout[-3000:], p.stderr[-2000:])
    return p


def norm(q, x):
    x = np.asarray(x)
    if q < 2:
        return np.linalg.norm(x, axis=-1)
    s33 = -x[..., 0] - x[..., 3]
    return np.sqrt(x[..., 0] ** 2 + x[..., 3] ** 2 + s33 ** 2 +
                   2 * (x[..., 1] ** 2 + x[..., 2] ** 2 + x[..., 4] ** 2))


errors = {}
for ppr in ("1.5", "2"):
    d = f"{out}/ppr{ppr}"
    p = run("run", case, "--out", d, "--set", f"fcm.points_per_radius={ppr}")
    assert p.returncode == 0, p.returncode
    p = run("verify", f"{d}/run.h5", "--frame", "1", "--replay")
    assert p.returncode == 0, p.returncode
    assert "production vs reference" in p.stdout and "gap/a" in p.stdout
    v = json.load(open(f"{d}/verify_frame1.json"))
    assert v["frame"] == 1 and v["step"] == 2 and v["velocities_stored"] is True
    assert v["production_backend"] == "fcm" and v["reference_backend"] == "fcm"
    runs = {r["label"]: r for r in v["runs"]}
    assert set(runs) == {"production", "replay", "reference"}, runs.keys()
    ref = runs["reference"]
    assert f"fcm.points_per_radius={2 * float(ppr):g}" in ref["settings"], ref["settings"]
    assert "fcm.stresslet_tol=1.0000000000000001e-09" in ref["settings"], ref["settings"]
    # the stored frame: positions as in run.h5, velocities as stored
    with h5py.File(f"{d}/run.h5", "r") as f:
        pos = f["/particles/frame_000001/position"][()]
        vel = f["/particles/frame_000001/velocity"][()]
        L = 12.0
    assert np.array_equal(np.array([b["position"] for b in v["bodies"]]), pos)
    assert np.array_equal(np.array(runs["production"]["velocity"]), vel)
    # gaps recomputed (minimum image; own image L - 2a is farther here)
    n = len(pos)
    for i, b in enumerate(v["bodies"]):
        g = min(np.linalg.norm((pos[j] - pos[i]) - L * np.round((pos[j] - pos[i]) / L)) - 2
                for j in range(n) if j != i)
        assert abs(b["gap"] - g) < 1e-12, (i, b["gap"], g)
    assert min(b["gap"] for b in v["bodies"]) > 0.1
    # differences recomputed from the runs
    for q, name in enumerate(("velocity", "angular_velocity", "stresslet")):
        a, r = np.array(runs["production"][name]), np.array(ref[name])
        dq = norm(q, a - r)
        scale = max(norm(q, a).max(), norm(q, r).max())
        e = v["errors"][name]
        assert np.allclose(e["abs"], dq, rtol=1e-12, atol=1e-300), name
        assert abs(e["worst_rel"] - dq.max() / scale) <= 1e-12 * e["worst_rel"], name
        assert abs(e["rms_rel"] - math.sqrt(np.mean(dq ** 2)) / scale) <= 1e-12 * e["rms_rel"]
    # stored vs replay: the solver tolerance
    sr = v["stored_vs_replay"]
    for name in ("velocity", "angular_velocity"):
        assert sr[name]["worst_rel"] < 1e-5, (name, sr[name]["worst_rel"])
    errors[ppr] = {q: v["errors"][q]["worst_rel"] for q in ("velocity", "angular_velocity")}
    # the HDF5 file holds the same
    with h5py.File(f"{d}/verify_frame1.h5", "r") as f:
        fmt = f.attrs["format"]
        assert (fmt.decode() if isinstance(fmt, bytes) else fmt) == "susp-verify"
        assert f.attrs["frame"] == 1
        assert np.allclose(f["/errors/velocity/abs"][()], v["errors"]["velocity"]["abs"])
        assert f["/errors/velocity"].attrs["worst_rel"] == v["errors"]["velocity"]["worst_rel"]
        assert np.allclose(f["/bodies/gap"][()], [b["gap"] for b in v["bodies"]])
        assert f["/runs/reference/velocity"].shape == (8, 3)
    # summary.json references it, once even after a second verify
    p = run("verify", f"{d}/run.h5", "--frame", "1")
    assert p.returncode == 0
    s = json.load(open(f"{d}/summary.json"))
    ver = [x for x in s["verifications"] if x["json"] == "verify_frame1.json"]
    assert len(ver) == 1, s["verifications"]
    assert ver[0]["h5"] == "verify_frame1.h5" and ver[0]["reference_backend"] == "fcm"
    assert abs(ver[0]["velocity_worst_rel"] - errors[ppr]["velocity"]) <= 1e-12 * errors[ppr][
        "velocity"]
    assert os.path.exists(f"{d}/verify_frame1.h5")
    # --frame -1 is the last frame
    p = run("verify", f"{d}/run.h5", "--frame", "-1")
    assert p.returncode == 0 and os.path.exists(f"{d}/verify_frame2.json")

print("errors (worst rel):", errors)
for q in ("velocity", "angular_velocity"):
    e15, e2 = errors["1.5"][q], errors["2"][q]
    assert 1e-7 < e2 < e15 < 0.119, (q, e15, e2)
    assert e2 < 0.5 * e15, (q, e15, e2)
print("verify: errors plausible and shrinking with the production grid")
