#!/usr/bin/python3
"""Study 4's perturbed body-centred-cubic box (scripts/crossval_clusters --lattice bcc,
docs/cross_validation.md "phi = 0.5 with 16 spheres"). The driver writes the case and its CSV;
asserted:
- the unperturbed arrangement: 16 centres, nearest gap sqrt(3) L / 4 - 2 a (BCC geometry, with
  L = (16 * 4/3 pi / 0.5)^(1/3)), to 1e-12;
- --perturb 0.03: every centre moved by exactly 0.03 a from its site (periodic distance, 1e-12),
  so the smallest gap lies within [g0 - 0.06, g0] (two centres approach by at most 0.06 a), and
  is the 0.1702 a the study reports (to 1e-4);
- susp reads the CSV case: `susp plan` reports 16 particles, phi = 0.5 (1e-12: the box is sized
  for it) and the same smallest gap as the driver's own all-pairs computation (1e-12);
- the default (--lattice random) case is the generator's, as before the option: source generate,
  min_gap 0.099, no CSV.
Usage: test_crossval_bcc.py SUSP DRIVER OUTDIR"""
import importlib.machinery
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys

susp, driver, out = sys.argv[1:4]
shutil.rmtree(out, ignore_errors=True)
loader = importlib.machinery.SourceFileLoader("crossval_clusters", driver)
spec = importlib.util.spec_from_loader("crossval_clusters", loader)
cc = importlib.util.module_from_spec(spec)
loader.exec_module(cc)

L = (16 * 4.0 / 3.0 * math.pi / 0.5) ** (1.0 / 3.0)
g0 = math.sqrt(3.0) * L / 4.0 - 2.0
sites = cc.bcc_centres(16, L, 0.0, 1)
assert len(sites) == 16, len(sites)
assert abs(cc.min_periodic_gap(sites, L) - g0) < 1e-12, (cc.min_periodic_gap(sites, L), g0)

x = cc.bcc_centres(16, L, 0.03, 1)
for s, p in zip(sites, x):
    d = math.sqrt(sum((u - v - L * round((u - v) / L)) ** 2 for u, v in zip(p, s)))
    assert abs(d - 0.03) < 1e-12, d
g = cc.min_periodic_gap(x, L)
assert g0 - 0.06 <= g <= g0 and abs(g - 0.1702) < 1e-4, (g, g0)

d = os.path.join(out, "bcc")
assert abs(cc.write_case(d, 16, 0.5, "bcc", 0.03, 1) - L) < 1e-15
p = subprocess.run([susp, "plan", os.path.join(d, "case.ini"), "--out", os.path.join(out, "plan")],
                   capture_output=True, text=True)
print(p.stdout, p.stderr[-1500:])
assert p.returncode == 0, p.returncode
plan = json.load(open(os.path.join(out, "plan", "plan.json")))
assert plan["particles"] == 16, plan
assert abs(plan["volume_fraction"] - 0.5) < 1e-12, plan["volume_fraction"]
assert abs(plan["min_gap_over_radius"] - g) < 1e-12, (plan["min_gap_over_radius"], g)

r = os.path.join(out, "random")
cc.write_case(r, 8, 0.3)
ini = open(os.path.join(r, "case.ini")).read()
assert "source = generate" in ini and "min_gap = 0.099" in ini and "csv" not in ini, ini
assert not os.path.exists(os.path.join(r, "bcc.csv"))
print("ok: gap", g, "phi", plan["volume_fraction"])
