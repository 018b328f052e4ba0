#!/usr/bin/env bash
# GMLS hard case through the CLI (issue 11 "Hard cases"; cases/gmls_near_contact.ini): two
# spheres 0.1 a apart and a sphere 0.05 a from a wall at h = 1/8, `susp mobility` with the
# iterative solver. Required: exit 0, the Krylov solve converged with an iteration count, every
# number in the JSON finite (no NaN/Inf), the pair approaching (V_x of the left sphere > 0 > V_x of
# the right) and the third sphere moving towards the wall (directions only). The C test
# stability.test_gmls_stokes_near_contact checks the stencil conditioning and the residual.
set -uo pipefail
susp=$1; dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" mobility "$dir/cases/gmls_near_contact.ini" "${@:2}" >"$tmp/out.json" 2>"$tmp/err"; rc=$?
tail -n 5 "$tmp/err"
[ $rc -eq 0 ] || { echo "gmls_near_contact: exit $rc, expected 0"; cat "$tmp/err"; exit 1; }
/usr/bin/python3 - "$tmp/out.json" <<'PY'
import json, math, sys
text = open(sys.argv[1]).read()
for bad in ("nan", "NaN", "inf", "Infinity"):
    assert bad not in text, f"non-finite value in the output: {bad}"
d = json.loads(text)
s = d["solver"]
print("solver:", s)
assert s["reason"] == "converged" and s["iterations"] > 0, s
v = d["velocity"]
print("velocity:", v)
# directions only: the speeds are not resolved at this spacing (measured 1.026 / -1.022 for the
# pair, -1.98 for the sphere at the wall, whose radius is 1.2 h, against |V| < 1 physically:
# docs/gmls_stokes_validation.md)
assert v[0][0] > 0 and v[1][0] < 0, "the pair does not approach"
assert v[2][1] < 0, "the sphere near the wall does not move towards it"
for row in v + d["angular_velocity"]:
    assert all(math.isfinite(x) for x in row)
print("gmls_near_contact: converged, finite, pair approaching, wall sphere approaching")
PY
