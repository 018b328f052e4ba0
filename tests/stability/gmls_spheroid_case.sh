#!/usr/bin/env bash
# cases/gmls_spheroid_shear.ini through the CLI (gmls.body_shape = ellipsoid, orientation from the
# particle quaternion): `susp mobility` exits 0 and gives Omega_x within 1e-2 of 1/2, the exact
# value at phi = 45 deg in this box (docs/gmls_stokes_validation.md; the same set-up as
# validation.test_gmls_stokes_spheroid: measured 0.4949 there). With the quaternion of phi = 0
# (0.7071068, -0.7071068, 0, 0) Omega_x must exceed 0.6 (Jeffery: 0.8 unbounded; 0.750 measured
# with the direct API), which checks that the quaternion turns the body.
set -uo pipefail
susp=$1 case=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" mobility "$case" >"$tmp/a.json" 2>"$tmp/err" || { cat "$tmp/err"; exit 1; }
printf 'x,y,z,radius,qw,qx,qy,qz\n0.5,0.5,0.5,0.15,0.7071067811865476,-0.7071067811865476,0,0\n' \
  >"$tmp/p0.csv"
"$susp" mobility "$case" --set particles.file="$tmp/p0.csv" >"$tmp/b.json" 2>"$tmp/err" \
  || { cat "$tmp/err"; exit 1; }
/usr/bin/python3 - "$tmp/a.json" "$tmp/b.json" <<'PY'
import json, sys
w45 = json.load(open(sys.argv[1]))["angular_velocity"][0][0]
w0 = json.load(open(sys.argv[2]))["angular_velocity"][0][0]
print(f"Omega_x: phi = 45 deg {w45:.5f} (exact 0.5), phi = 0 {w0:.5f} (Jeffery 0.8 unbounded)")
assert abs(w45 - 0.5) < 1e-2, w45
assert w0 > 0.6, w0
PY
