#!/usr/bin/python3
"""susp verify gives the same verify_frame1.json on 1 and 2 MPI ranks (to round-off: every run's
velocity, angular velocity and stresslet within 1e-12 relative to max(|value|, 1e-3 of the
largest), the errors' worst values likewise, the same gaps), from one run made on 1 rank.
Usage: test_crossval_verify_ranks.py MPIEXEC SUSP CASE OUTDIR"""
import json
import shutil
import subprocess
import sys

mpiexec, susp, case, out = sys.argv[1:5]
shutil.rmtree(out, ignore_errors=True)
subprocess.run([susp, "run", case, "--out", out, "--log", "warn"], check=True, capture_output=True)
res = []
for np in (1, 2):
    subprocess.run([mpiexec, "-n", str(np), susp, "verify", f"{out}/run.h5", "--frame", "1",
                    "--replay", "--out", f"{out}/np{np}", "--log", "warn"], check=True,
                   capture_output=True)
    with open(f"{out}/np{np}/verify_frame1.json") as f:
        res.append(json.load(f))
a, b = res
worst = 0.0
for ra, rb in zip(a["runs"], b["runs"]):
    assert ra["label"] == rb["label"]
    for q in ("velocity", "angular_velocity", "stresslet"):
        big = max(abs(u) for row in ra[q] for u in row)
        for x, y in zip(ra[q], rb[q]):
            for u, v in zip(x, y):
                worst = max(worst, abs(u - v) / max(abs(u), abs(v), 1e-3 * big))
for q in ("velocity", "angular_velocity", "stresslet"):
    u, v = a["errors"][q]["worst_rel"], b["errors"][q]["worst_rel"]
    worst = max(worst, abs(u - v) / max(abs(u), 1e-3))
assert [x["gap"] for x in a["bodies"]] == [x["gap"] for x in b["bodies"]]
print(f"largest relative difference between 1 and 2 ranks: {worst:.2e}")
assert worst < 1e-12, worst
