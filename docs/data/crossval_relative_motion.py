#!/usr/bin/python3
"""The bodies' relative motion in study 4's 16-sphere BCC boxes (docs/cross_validation.md,
"Why the ordered boxes give smaller velocity errors"; issue 14).

For each box (phi, perturbation) the case is written by scripts/crossval_clusters' own
write_case (same centres, same seed), solved once by FCM with lubrication (`susp mobility`), and
the relative motion is measured: the disturbance velocities d_i = V_i - u_inf(x_i) (u_inf = (0, 0,
y), the study's shear) less their mean (a uniform translation, which the periodic frame fixes
and which is the same for every body of a perfect lattice), as the RMS over the bodies of
|d_i - <d>| divided by compare.json's velocity scale (the largest |V_i|). FCM's velocity errors
in the same boxes (RMS, the same scale) come from the stored study outputs in docs/data.
Usage: docs/data/crossval_relative_motion.py [SUSP] [WORKDIR]   (about 1 min here)"""
import importlib.machinery
import importlib.util
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BOXES = [  # phi, perturbation (a), the stored study output with FCM's errors against GMLS's limit
    (0.4, 0.03, "crossval_study4_n16bcc_phi0.4_n32-48"),
    (0.4, 0.15, "crossval_study4_n16bcc0.15_phi0.4_n32-48"),
    (0.5, 0.03, "crossval_study4_n16bcc_phi0.5_n40-56"),
    (0.5, 0.07, "crossval_study4_n16bcc0.07_phi0.5_n40-56"),
]


def load_study_module():
    path = os.path.join(ROOT, "scripts", "crossval_clusters")
    loader = importlib.machinery.SourceFileLoader("crossval_clusters", path)
    spec = importlib.util.spec_from_loader("crossval_clusters", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def relative_motion(susp, d):
    j = json.loads(subprocess.run([susp, "mobility", os.path.join(d, "case.ini")], check=True,
                                  capture_output=True, text=True, cwd=d).stdout)
    with open(os.path.join(d, "bcc.csv")) as f:
        x = [[float(v) for v in line.split(",")[:3]] for line in f.read().split("\n")[1:] if line]
    V = j["velocity"]
    dist = [[v[0], v[1], v[2] - xi[1]] for v, xi in zip(V, x)]
    mean = [sum(c[k] for c in dist) / len(dist) for k in range(3)]
    rel = [math.sqrt(sum((c[k] - mean[k]) ** 2 for k in range(3))) for c in dist]
    scale = max(math.sqrt(sum(c * c for c in v)) for v in V)
    return math.sqrt(sum(r * r for r in rel) / len(rel)) / scale


def main():
    susp = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "susp")
    work = sys.argv[2] if len(sys.argv) > 2 else "/tmp/susp_crossval_relative_motion"
    cc = load_study_module()
    for phi, amp, stored in BOXES:
        d = os.path.join(work, f"phi{phi}_p{amp}")
        cc.write_case(d, 16, phi, "bcc", amp, 1)
        m = relative_motion(susp, d)
        err = {}
        for suf in ("", "_p3"):  # the limit at the observed order and at p = 3
            with open(os.path.join(HERE, stored + suf + ".json")) as f:
                r = json.load(f)[0]["richardson"]
            err[suf] = (r["fcm_lub"]["velocity"][0], r["fcm_plain"]["velocity"][0])
        lub = sorted(e[0] for e in err.values())
        plain = sorted(e[1] for e in err.values())
        print(json.dumps({"phi": phi, "perturb": amp, "relative_motion_rms": m,
                          "fcm_lub_error_rms": lub, "fcm_plain_error_rms": plain,
                          "lub_error_over_motion": [e / m for e in lub],
                          "plain_error_over_motion": [e / m for e in plain]}), flush=True)


if __name__ == "__main__":
    main()
