#!/usr/bin/env bash
# A checkpoint is input: a damaged or foreign one is refused with exit 2 and a clear message
# before any work, and is never re-saved as the last good state (issue 10 item 9).
# Usage: restart_validation.sh SUSP CASE MODE, MODE one of nan_pos, outside_wall, overlap,
# nan_dt, other_case, past_end.
set -uo pipefail
susp=$1; case_file=$2; mode=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$susp" run "$case_file" --out "$tmp/run" --set time.steps=5 >/dev/null 2>&1 \
  || { echo "could not write the checkpoint"; exit 1; }
ck=$tmp/bad.h5
cp "$tmp/run/checkpoint.h5" "$ck"
/usr/bin/python3 - "$ck" "$mode" <<'PY' || exit 1
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r+")
mode = sys.argv[2]
if mode == "nan_pos":
    f["state/pos"][3, 2] = np.nan
elif mode == "outside_wall":
    f["state/pos"][2, 1] = -0.5
elif mode == "overlap":
    p = np.asarray(f["state/pos"]); p[1] = p[0] + [1.5, 0, 0]; f["state/pos"][...] = p
elif mode == "nan_dt":
    f["run/dt"][()] = np.nan
f.close()
PY
before=$(md5sum "$ck" | cut -d' ' -f1)
args=()
pattern=
case $mode in
  nan_pos) pattern="not a valid state of the case: non-finite position of particle 3";;
  outside_wall) pattern="not a valid state of the case: particle 2 is outside the domain or through a wall";;
  overlap) pattern="not a valid state of the case: particles 0 and 1 overlap";;
  nan_dt) pattern="holds run/dt = nan";;
  other_case) pattern="was written for a channel domain, the case is a periodic box"
    args=(--set domain.kind=periodic --set flow.kind=none --set scene.effects=contact
          --set contact.force_unit=6pi_mu_abar);;
  past_end) pattern="is at step 5, the case ends at time.steps = 3: nothing to do"
    args=(--set time.steps=3);;
  *) echo "unknown mode $mode"; exit 1;;
esac
out=$("$susp" run "$case_file" --out "$tmp/cont" --restart "$ck" "${args[@]}" 2>&1); rc=$?
echo "$out" | grep -E "error|hint" | head -n 3
[ $rc -eq 2 ] || { echo "$out" | tail -n 5; echo "expected exit 2, got $rc"; exit 1; }
grep -Eq -- "$pattern" <<<"$out" || { echo "message does not match /$pattern/"; exit 1; }
[ "$(md5sum "$ck" | cut -d' ' -f1)" = "$before" ] || { echo "the bad checkpoint was rewritten"; exit 1; }
if ls "$tmp"/cont/restart-*/checkpoint.h5 >/dev/null 2>&1; then
  echo "a checkpoint was saved from the bad one"; exit 1
fi
echo "refused as expected, nothing saved"
