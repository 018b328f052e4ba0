#!/usr/bin/python3
"""same_positions.py SUSP CASE WORKDIR: run CASE twice from scratch and require every frame's
positions (and velocities) in run.h5 to be bit-identical between the two runs (issue 10 item 7:
deterministic FFT plans by default). Exit 0 on success, 1 with the largest difference."""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

susp, case, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
runs = []
for k in range(2):
    out = os.path.join(work, "run%d" % k)
    r = subprocess.run([susp, "run", case, "--out", out], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr)
        sys.exit(1)
    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
        nf = len(f["/particles/step"])
        runs.append([(f["/particles/frame_%06d/position" % i][()],
                      f["/particles/frame_%06d/velocity" % i][()]) for i in range(nf)])
if len(runs[0]) != len(runs[1]) or len(runs[0]) < 2:
    print("frame counts %d and %d" % (len(runs[0]), len(runs[1])))
    sys.exit(1)
worst = 0.0
for (p0, v0), (p1, v1) in zip(*runs):
    worst = max(worst, float(np.max(np.abs(p0 - p1))), float(np.max(np.abs(v0 - v1))))
if worst != 0.0:
    print("same_positions: FAIL: two fresh runs differ by up to %.3g" % worst)
    sys.exit(1)
print("same_positions: OK: %d frames bit-identical in two fresh runs" % len(runs[0]))
