#!/usr/bin/env bash
# Issue 10 item 3: the overlap hint must not say that a larger F_ref helps (it makes the contact
# stiffer and fails sooner). A pair with contact on, no halving allowed (time.max_halvings = 0),
# a step far too large: exit 3, and the hint says what helps.
set -uo pipefail
susp=$1; dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$("$susp" run "$dir/cases/approach.ini" --out "$tmp/run" --set time.dt=0.3 \
      --set time.max_halvings=0 --set time.max_gap_fraction=0 2>&1); rc=$?
echo "$out" | tail -n 6
[ $rc -eq 3 ] || { echo "expected exit 3, got $rc"; exit 1; }
hint=$(grep "hint:" <<<"$out")
if grep -qi "increase the contact force" <<<"$hint"; then echo "hint suggests a larger F_ref"; exit 1; fi
grep -q "reduce time.dt" <<<"$hint" || { echo "hint lacks 'reduce time.dt'"; exit 1; }
grep -q "larger F_ref is stiffer" <<<"$hint" || { echo "hint does not say a larger F_ref is stiffer"; exit 1; }
echo "hint as expected"
