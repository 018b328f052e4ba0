#!/usr/bin/python3
"""The GMLS backend's own summary.json entries (issue 13: "lubrication-scale gaps are reported
when the spacing cannot resolve them"; DESIGN: the run reports what it computed and what each
part cost). tests/cli/cases/gmls_geom_contact_settle.ini: an ellipsoid starting 0.05 above the
floor (the case's CSV), surface spacing h_s = h = 0.125 (gmls.points_per_side = 16 over 2).
Run for 2 steps. Asserted:
- backend.gmls.gap_limit = 0.125 (the case's spacing);
- every cloud build (full + local rebuilds) had the gap below that limit, so
  unresolved_gap_configurations equals the build count, which is at least the solves of 2
  steps (RK3 start: 7 mobility solves, one cloud build each);
- smallest_gap <= 0.05 (the starting gap; the ellipsoid settles towards the floor) and > 0;
- the rebuild seconds per phase are 5 finite non-negative numbers for each kind that ran.
Usage: test_gmls_geom_gap_summary.py SUSP CASE OUTDIR"""
import json
import math
import shutil
import subprocess
import sys

susp, case, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
p = subprocess.run([susp, "run", case, "--out", out, "--set", "time.steps=2"], capture_output=True,
                   text=True)
print(p.stderr[-2000:])
assert p.returncode == 0, p.returncode
g = json.load(open(f"{out}/summary.json"))["backend"]["gmls"]
print(json.dumps(g, indent=1))
assert abs(g["gap_limit"] - 0.125) < 1e-12, g
builds = g["rebuilds_full"] + g["rebuilds_local"]
assert builds >= 7 and g["unresolved_gap_configurations"] == builds, g
assert 0 < g["smallest_gap"] <= 0.05 + 1e-12, g
for kind in ("full", "local"):
    if g[f"rebuilds_{kind}"]:
        sec = g[f"rebuild_{kind}_seconds"]
        assert len(sec) == 5 and all(math.isfinite(x) and x >= 0 for x in sec), sec
print("gmls summary: the unresolved gaps and the rebuild costs are reported")
