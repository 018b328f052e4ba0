#!/usr/bin/python3
"""susp compare gives the same compare.json on 1 and 2 MPI ranks (to round-off: every velocity,
angular velocity and stresslet within 1e-12 relative to max(|value|, 1e-3 of the largest), and
the same gaps). Usage: test_crossval_ranks.py MPIEXEC SUSP CASE OUTDIR"""
import json
import subprocess
import sys

mpiexec, susp, case, out = sys.argv[1:5]
args = ["compare", case, "--backends", "fcm,fcm", "--run-set", "2:fcm.points_per_radius=2", "--log", "warn"]
res = []
for np in (1, 2):
    subprocess.run([mpiexec, "-n", str(np), susp] + args + ["--out", f"{out}/np{np}"], check=True,
                   capture_output=True)
    with open(f"{out}/np{np}/compare.json") as f:
        res.append(json.load(f))
a, b = res
worst = 0.0
for ra, rb in zip(a["runs"], b["runs"]):
    for q in ("velocity", "angular_velocity", "stresslet"):
        big = max(abs(u) for row in ra[q] for u in row)
        for x, y in zip(ra[q], rb[q]):
            for u, v in zip(x, y):
                worst = max(worst, abs(u - v) / max(abs(u), abs(v), 1e-3 * big))
assert [x["gap"] for x in a["bodies"]] == [x["gap"] for x in b["bodies"]]
print(f"largest relative difference between 1 and 2 ranks: {worst:.2e}")
assert worst < 1e-12, worst
