"""The shared part of the two-sphere squeeze tests (test_crossval_two_spheres.py,
test_gmls_stokes_two_spheres_squeeze.py): `susp compare` of a pair case with the given backends,
the last FCM run with the lubrication effect added, the exact two-sphere functions at the gap
(Jeffrey & Onishi 1984, `susp resistance`, lambda = 1, 100 terms), a check that the case's pair is
at that gap, and the squeeze mobility G = (V1 - V2) . e_x of a run."""
import json
import math
import subprocess

LUBRICATION = "scene.effects=rotation,stresslet,external_force,lubrication"


def compare_pair(susp, case, out, backends, gap):
    """Runs `susp compare` (run 2 with lubrication); returns the runs by label and the
    `susp resistance` point at the gap."""
    subprocess.run([susp, "compare", case, "--backends", backends, "--run-set", "2:" + LUBRICATION,
                    "--out", out, "--log", "warn"], check=True)
    with open(out + "/compare.json") as f:
        d = json.load(f)
    runs = {r["label"]: r for r in d["runs"]}
    p = json.loads(subprocess.run([susp, "resistance", "--lambda", "1", "--gaps", repr(gap), "--terms",
                                   "100"], check=True, capture_output=True, text=True).stdout)["points"][0]
    assert abs(p["gap"] - gap) < 1e-15
    for b in d["bodies"]:
        assert abs(b["gap"] - gap) < 1e-9 and b["nearest"].startswith("particle"), b
    return runs, p


def squeeze_from_functions(f):
    """G of two equal unit spheres from the resistance functions f (X11A, X12A): for F1 = -F2 = 1,
    V1 - V2 = 2 / (6 pi (X11A - X12A))."""
    return 2.0 / (6 * math.pi * (f["X11A"] - f["X12A"]))


def squeeze_mobility(run):
    """G = (V1 - V2) . e_x of the pair pushed together by unit forces along x."""
    v = run["velocity"]
    return v[0][0] - v[1][0]
