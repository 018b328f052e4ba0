#!/usr/bin/env bash
# resistance_symmetry.sh SUSP: `susp resistance` at lambda and 1/lambda (4 and 1/4, 2 and 1/2)
# must agree member by member under the exchange of spheres 1 and 2: f_22(lambda) = f_11(1/lambda),
# f_21(lambda) = f_12(1/lambda) (docs/resistance.md "Conventions"), for the exact, asymptotic,
# far-field, FCM and correction values and the contact constants, at three gaps. This is what
# lets --lambda accept (1, 4] as the mirror of the validated [0.25, 1).
set -euo pipefail
susp=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for pair in "4 0.25" "2 0.5"; do
  set -- $pair
  "$susp" resistance --lambda "$1" --gaps 0.01,0.1,1 --terms 100 >"$tmp/a.json"
  "$susp" resistance --lambda "$2" --gaps 0.01,0.1,1 --terms 100 >"$tmp/b.json"
  /usr/bin/python3 - "$tmp/a.json" "$tmp/b.json" "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
swap = {"11": "22", "22": "11", "12": "21", "21": "12"}
def mirror(key):  # X11A -> X22A
    return key[0] + swap[key[1:3]] + key[3:]
checked, worst = 0, 0.0
def compare(x, y, where):
    global checked, worst
    for k, v in x.items():
        w = y[mirror(k)]
        if v is None or w is None:
            assert v is None and w is None, (where, k, v, w)
            continue
        # 12 significant digits are printed: agreement to 1e-10 relative (or 1e-13 absolute)
        err = abs(v - w) / max(abs(v), abs(w), 1e-3)
        assert err < 1e-10, f"{where} {k}: {v} at lambda {sys.argv[3]} vs {mirror(k)} {w} at {sys.argv[4]}"
        worst = max(worst, err)
        checked += 1
compare(a["constants"], b["constants"], "constants")
for pa, pb in zip(a["points"], b["points"]):
    assert pa["gap"] == pb["gap"]
    for sec in ("exact", "asymptotic", "far", "fcm", "correction"):
        compare(pa[sec], pb[sec], f"gap {pa['gap']} {sec}")
assert checked > 500, checked
print(f"lambda {sys.argv[3]} vs {sys.argv[4]}: {checked} values agree under 1 <-> 2, worst {worst:.1e}")
PY
done
