#!/usr/bin/env bash
# lubric_rejection.sh SUSP CASE: issue 12 (stability): a time step too large for the contact
# stiffness and the lubrication time scale is caught by the one step rejection
# (docs/time_stepping.md). Two spheres pushed together (tests/stability/cases/fcm_approach.ini)
# with lubrication on and dt = 0.5 (the gap of 1 a closes within the first step): the run must
# end with exit 0 after rejecting and retrying sub-steps (summary.json run.steps_rejected > 0,
# dt_last < dt), with a clean state (no overlap: check_state.py) and the pair held apart by the
# contact force at a positive gap.
set -uo pipefail
susp=$1; case_file=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$case_file" --out "$tmp/run" --set time.progress_seconds=600 \
  --set scene.effects=external_force,contact,rotation,stresslet,lubrication \
  --set fcm.lubrication_series_terms=60 --set time.dt=0.5 --set time.steps=6 >"$tmp/log" 2>&1
rc=$?
[ $rc -eq 0 ] || { tail -n 30 "$tmp/log"; echo "lubric_rejection: exit $rc, expected 0"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/check_state.py" "$tmp/run" || exit 1
/usr/bin/python3 - "$tmp/run/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
r, d = s["run"], s["diagnostics"]
ok = r["steps_rejected"] > 0 and r["dt_last"] < r["dt"] and d["min_gap"] > 0 and d["contacts"] == 1
print("lubric_rejection: %s: %d accepted, %d rejected, dt_last %g, min gap %.3g, contacts %d"
      % ("OK" if ok else "FAIL", r["steps_accepted"], r["steps_rejected"], r["dt_last"],
         d["min_gap"], d["contacts"]))
sys.exit(0 if ok else 1)
PY
