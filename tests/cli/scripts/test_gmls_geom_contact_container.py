#!/usr/bin/python3
"""Contact with a container wall (issue 13: "contact between bodies and walls from the shape
distance"): tests/cli/cases/gmls_geom_contact_container.ini, a tilted ellipsoid (semi-axes 0.12,
0.1, 0.1) settling under a unit force inside a spherical container of radius 0.5, contact on
(wall_F_ref 10, rho_ratio 1.5: the wall law acts within 0.5 a' of the wall). Asserted:
- the run ends (exit 0) and the body never reaches the wall: summary.json's
  backend.gmls.smallest_gap (the shape gaps of every configuration, the container's included)
  is positive, and no frame's centre is closer to the wall than the body's semi-minor axis 0.1;
- the wall carries the body: at the last frame the net force along y (external -1 plus contact)
  is above -0.5, i.e. the container pushes back with more than half the weight (measured -0.18;
  without the container's contact force it would stay at -1 until the body crosses the wall,
  which the companion test cli.gmls_geom_contact_container_nocontact shows: exit 3).
Usage: test_gmls_geom_contact_container.py SUSP CASE OUTDIR"""
import json
import math
import shutil
import subprocess
import sys

import h5py

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
p = subprocess.run([susp, "run", case, "--out", out], capture_output=True, text=True)
print(p.stderr[-2000:])
assert p.returncode == 0, p.returncode
g = json.load(open(f"{out}/summary.json"))["backend"]["gmls"]
assert g["smallest_gap"] is not None and g["smallest_gap"] > 0, g
with h5py.File(f"{out}/run.h5", "r") as f:
    frames = sorted(k for k in f["particles"] if k.startswith("frame_"))
    depth = [0.5 - math.dist(f["particles"][k]["position"][0], (0.5, 0.5, 0.5)) for k in frames]
    fy = f["particles"][frames[-1]]["force"][0][1]
print("centre depth inside the wall per frame:", [round(d, 5) for d in depth], "last F_y", fy,
      "smallest shape gap", g["smallest_gap"])
assert min(depth) > 0.1, depth
assert fy > -0.5, fy
print("container contact: the body rests on the container's wall")
