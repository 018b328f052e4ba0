#!/usr/bin/python3
"""Study 3 of issue 14 at one gap (validation): two equal spheres (a = 1) at xi = 0.1 in a
periodic 16^3 box pushed together by unit forces (cases/crossval_two_spheres.ini), FCM without
and with lubrication through `susp compare --backends fcm,fcm`, against the exact squeeze
mobility G = 2 / (6 pi mu a (X11A - X12A)) (Jeffrey & Onishi 1984; `susp resistance`).
Tolerances, from the FCM accuracy docs:
- FCM + lubrication vs exact: c xi with c = 0.07 at lambda = 1 (tests/validation/test_lubric_pair.c
  and docs/lubrication.md: what the correction leaves is the O(1) difference between the solver's
  pair response and the Gaussian closed forms, grid and periodic images; stated for a 12^3 box,
  whose images are larger than this box's);
- FCM without lubrication vs the FCM closed forms (unbounded Gaussian two-body functions,
  `susp resistance` "fcm"): 2.8e-2, the periodic solver's largest difference from the closed
  forms at L = 12 over all 44 functions (docs/resistance.md, the O(L^-3) images);
- FCM without lubrication misses the 1/xi squeeze resistance: the lubrication run must be at
  least 10 x closer to the exact value (measured: +100 % against -0.3 %).
Usage: test_crossval_two_spheres.py SUSP CASE OUTDIR"""
import sys

from two_sphere_compare import compare_pair, squeeze_from_functions, squeeze_mobility

susp, case, out = sys.argv[1:4]
runs, p = compare_pair(susp, case, out, "fcm,fcm", 0.1)
exact, closed = squeeze_from_functions(p["exact"]), squeeze_from_functions(p["fcm"])
g0, g1 = squeeze_mobility(runs["fcm#1"]), squeeze_mobility(runs["fcm#2"])
e_lub, e_plain, e_cf = g1 / exact - 1, g0 / exact - 1, g0 / closed - 1
print(f"exact G = {exact:.6e}, FCM closed form {closed:.6e}; FCM {g0:.6e} ({100 * e_plain:+.2f} % of exact, "
      f"{100 * e_cf:+.3f} % of the closed form); FCM + lubrication {g1:.6e} ({100 * e_lub:+.3f} %)")
assert abs(e_lub) < 0.07 * 0.1, e_lub
assert abs(e_cf) < 2.8e-2, e_cf
assert abs(e_plain) > 10 * abs(e_lub), (e_plain, e_lub)
assert runs["fcm#2"]["solver"]["reason"] == "converged"
print("FCM vs exact at xi = 0.1 within the documented accuracy")
