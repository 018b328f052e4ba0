#!/usr/bin/python3
"""susp verify refuses bad input before any work, exit 2 (issue 14): a frame index the run does
not have, a missing RUN.h5, a file that is not a susp run.h5, no --frame, and a GMLS reference
that cannot be resolved in memory (the point count and memory it would need are in the message,
nothing is solved or written). The refused point count is checked against the closed-form cloud
size: one lattice point per h^3 of fluid (box 12^3 less the 8 unit spheres) plus the surface
points 4 pi a^2 / h^2 of each sphere (app/plan.c), h = L_y / N.
Usage: test_crossval_verify_refusals.py SUSP CASE OUTDIR"""
import math
import os
import re
import shutil
import subprocess
import sys

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)


def run(*args):
    p = subprocess.run([susp, *args], capture_output=True, text=True)
    print(" ".join(args), "->", p.returncode, p.stdout[-1500:], p.stderr[-1500:])
    return p


p = run("run", case, "--out", out, "--set", "time.steps=1")
assert p.returncode == 0
h5 = f"{out}/run.h5"
p = run("verify", h5, "--frame", "9")
assert p.returncode == 2 and "frame 9 does not exist: the run has 2 frames (0 .. 1" in p.stderr
p = run("verify", f"{out}/missing/run.h5", "--frame", "0")
assert p.returncode == 2 and "cannot read run file" in p.stderr
p = run("verify", f"{out}/checkpoint.h5", "--frame", "0")
assert p.returncode == 2 and "is not the run.h5 of a susp run" in p.stderr
p = run("verify", h5)
assert p.returncode == 2 and "--frame K is required" in p.stderr
p = run("verify", h5, "--frame", "x1")
assert p.returncode == 2 and "--frame x1: expected an integer" in p.stderr
p = run("verify", h5, "--frame", "0", "--backend", "gmls", "--set", "gmls.points_per_side=2000")
assert p.returncode == 2, p.returncode
if "not built" not in p.stderr:
    m = re.search(r"about ([0-9.e+]+) cloud points .* need about ([0-9.e+]+) GiB", p.stderr)
    assert m and "nothing was solved" in p.stderr, p.stderr
    h = 12.0 / 2000
    expect = (12.0 ** 3 - 8 * 4 / 3 * math.pi) / h ** 3 + 8 * 4 * math.pi / h ** 2
    assert abs(float(m.group(1)) / expect - 1) < 1e-3, (m.group(1), expect)
    assert float(m.group(2)) > 1e3
assert not os.path.exists(f"{out}/verify_frame0.json")
print("verify refusals: exit 2 with the reasons")
