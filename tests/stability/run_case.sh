#!/usr/bin/env bash
# run_case.sh SUSP CASE [--set ...]: run a case to its end and require exit 0 and a clean final
# state (summary.json exit code 0 and last step = time.steps; checkpoint positions finite, inside
# the walls, no overlapping pair). Used for the shipped cases (label slow: their own settings;
# default suite: shortened with --set time.steps=...).
set -uo pipefail
susp=$1; case_file=$2; shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s.%N)
"$susp" run "$case_file" --out "$tmp/run" --set time.progress_seconds=60 "$@" >"$tmp/log" 2>&1; rc=$?
end=$(date +%s.%N)
tail -n 4 "$tmp/log"
[ $rc -eq 0 ] || { echo "run_case: $case_file exited $rc, expected 0"; tail -n 30 "$tmp/log"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/check_state.py" "$tmp/run" || exit 1
echo "run_case: $case_file completed in $(echo "$end - $start" | bc) s wall"
