#!/usr/bin/python3
"""susp compare with --backends fcm,fcm at two settings (issue 14): compare's velocities are
those `susp mobility` gives at each setting (to round-off), the per-body differences, worst and
RMS are those recomputed here from the two runs, the gaps are the hand-computed ones, and every
JSON key is present and finite. Usage: test_crossval_compare.py SUSP CASE OUTDIR"""
import json
import math
import subprocess
import sys

susp, case, out = sys.argv[1:4]
second = "fcm.points_per_radius=2"
subprocess.run([susp, "compare", case, "--backends", "fcm,fcm", "--run-set", "2:" + second,
                "--out", out], check=True)
with open(out + "/compare.json") as f:
    d = json.load(f)


def mobility(*sets):
    cmd = [susp, "mobility", case]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


m1, m2 = mobility(), mobility(second)
runs = {r["label"]: r for r in d["runs"]}
assert set(runs) == {"fcm#1", "fcm#2"}, runs.keys()
assert runs["fcm#2"]["settings"] == [second] and runs["fcm#1"]["settings"] == []
n = d["particles"]
assert n == 3 and len(d["bodies"]) == 3
for lab, m in (("fcm#1", m1), ("fcm#2", m2)):
    r = runs[lab]
    assert r["status"] == "ok" and r["problem"] == "triply periodic box"
    assert r["frame_shift"] == [0.0, 0.0, 0.0]  # FCM: no frame shift
    for q in ("velocity", "angular_velocity", "stresslet"):
        for i in range(n):
            for a, b in zip(r[q][i], m[q][i]):
                assert math.isfinite(a) and abs(a - b) <= 1e-13 * (1 + abs(b)), (lab, q, i, a, b)
    assert r["seconds"]["mobility"] >= 0 and math.isfinite(r["seconds"]["setup"])
# the two settings give different numbers (a real difference to check): 2 against 3 grid points
# per radius changes the angular velocities by ~1e-3 of their size
assert max(abs(a - b) for i in range(3) for a, b in zip(m1["angular_velocity"][i], m2["angular_velocity"][i])) > 1e-5


def norm(q, x):
    if q != "stresslet":
        return math.sqrt(sum(c * c for c in x))
    s33 = -x[0] - x[3]
    return math.sqrt(x[0]**2 + x[3]**2 + s33**2 + 2 * (x[1]**2 + x[2]**2 + x[4]**2))


(pair,) = d["pairs"]
assert pair["a"] == "fcm#1" and pair["b"] == "fcm#2" and pair["same_problem"] is True
for q in ("velocity", "angular_velocity", "stresslet"):
    s = pair[q]
    A, B = m1[q], m2[q]
    dif = [norm(q, [a - b for a, b in zip(A[i], B[i])]) for i in range(n)]
    scale = max(max(norm(q, A[i]), norm(q, B[i])) for i in range(n))
    for i in range(n):
        assert abs(s["abs"][i] - dif[i]) <= 1e-12 * scale, (q, i, s["abs"][i], dif[i])
        assert abs(s["rel"][i] - dif[i] / scale) <= 1e-12, (q, i)
        own = max(norm(q, A[i]), norm(q, B[i]))
        assert abs(s["rel_own"][i] - dif[i] / own) <= 1e-12, (q, i)
    assert abs(s["scale"] - scale) <= 1e-14 * scale
    assert abs(s["worst_abs"] - max(dif)) <= 1e-12 * scale and s["worst_body"] == dif.index(max(dif))
    rms = math.sqrt(sum(x * x for x in dif) / n)
    assert abs(s["rms_abs"] - rms) <= 1e-12 * scale and abs(s["rms_rel"] - rms / scale) <= 1e-12
    assert abs(s["worst_rel"] - max(dif) / scale) <= 1e-12
    print(f"{q}: worst rel {s['worst_rel']:.3e} (body {s['worst_body'] + 1}), rms rel {s['rms_rel']:.3e}")
# gaps: spheres 1-2 centres 3 apart (radii 1, 1): 1; 2-3 centres 3.5 apart (radii 1, 0.5): 2
want = [(1.0, "particle 2"), (1.0, "particle 1"), (2.0, "particle 2")]
for b, (g, near) in zip(d["bodies"], want):
    assert abs(b["gap"] - g) < 1e-12 and b["nearest"] == near, b
    assert abs(b["gap_over_radius"] - g / b["radius"]) < 1e-12
assert d["skipped"] == [] and d["refine_factor"] is None and "difference" in d["definitions"]
print("compare.json consistent with two susp mobility runs")
