#!/usr/bin/python3
"""Study 3 of issue 14 with the enriched, refined GMLS (validation; docs/cross_validation.md,
study 3, "GMLS with refinement and m = 3/4"): two equal spheres (a = 1) at gap xi = 0.5 in a
periodic box of side 8 pushed together by unit forces (tests/cli/cases/gmls_two_spheres_squeeze.ini:
m = 3, gmls.enrich = stokes, h = 0.4 refined to 0.2 at the surfaces, GMRES + ILUT), through
`susp compare --backends fcm,fcm,gmls` (FCM, FCM with the lubrication effect, GMLS, all in the
same box), against the exact squeeze mobility G = 2 / (6 pi mu a (X11A - X12A)) of the unbounded
pair (Jeffrey & Onishi 1984; `susp resistance`).
The box: in L = 8 the periodic images slow the pair by several % (FCM + lubrication is -6.7 %
from exact here, -0.83 % at L = 16 and -0.25 % at L = 24: the O(L^-3) images, docs/
cross_validation.md study 3); the test reads the images off FCM + lubrication in the same box,
i.e. it asserts e = G_gmls / G_fcm_lub(L = 8) - 1, which equals (G_gmls / G_exact) /
(G_fcm_lub / G_exact) - 1.
Bounds (measured with scripts/crossval_two_spheres, that section):
- E_MAX on |e|: measured +2.60 % (cloud seed 1, this case); bound 4 %: at N = 20 the cloud
  seeds 1, 2, 3 give +2.60, +1.09, +1.43 % (the jittered cloud's scatter, 1.5 points), and the
  GMLS limit (N = 24 .. 32, gap / h_s = 3 .. 4: -0.34, -0.03, -0.36, -0.48, -0.62 %) lies
  -0.6 +- 0.4 % from the same reference, so a correct N = 20 solve is within the largest seed value
  plus that offset and its uncertainty (3.6 %), rounded up to 4 %. A return of the unenriched
  defect (+167 % at gap 1 a) or of the unrefined m = 2 value (+5.2 % at N = 24) fails it.
- FCM + lubrication in the box within IMG_MAX of exact (the image term): measured -6.69 %; bound
  10 %: (16/8)^3 x the L = 16 value -0.83 % is -6.6 %, plus half again for the higher image terms
  the L^-3 law leaves out at L = 8;
- GMLS moves towards FCM + lubrication and away from plain FCM (which misses the squeeze
  resistance, +8.6 % from FCM + lubrication in this box): |e| at most half of plain FCM's.
Usage: test_gmls_stokes_two_spheres_squeeze.py SUSP CASE OUTDIR"""
import math
import sys

from two_sphere_compare import compare_pair, squeeze_from_functions, squeeze_mobility

E_MAX = 0.04
IMG_MAX = 0.10

susp, case, out = sys.argv[1:4]
runs, p = compare_pair(susp, case, out, "fcm,fcm,gmls", 0.5)
exact = squeeze_from_functions(p["exact"])
g_fcm, g_lub, g_gmls = (squeeze_mobility(runs[k]) for k in ("fcm#1", "fcm#2", "gmls"))
img = g_lub / exact - 1
e = g_gmls / g_lub - 1
e_fcm = g_fcm / g_lub - 1
s = 6 * math.pi
print(f"6 pi G: exact {s * exact:.5f}; in L = 8: FCM {s * g_fcm:.5f}, FCM + lubrication {s * g_lub:.5f} "
      f"({100 * img:+.2f} % of exact: the images), GMLS {s * g_gmls:.5f} ({100 * (g_gmls / exact - 1):+.2f} % "
      f"of exact, {100 * e:+.2f} % of FCM + lubrication; plain FCM {100 * e_fcm:+.2f} %), "
      f"{runs['gmls']['solver']['iterations']} iterations")
assert runs["gmls"]["solver"]["reason"] == "converged"
assert abs(img) < IMG_MAX, img
assert abs(e) < E_MAX, e
assert abs(e) < 0.5 * abs(e_fcm), (e, e_fcm)
print("GMLS squeeze mobility at gap 0.5 a within the measured discretisation error")
