#!/usr/bin/env bash
# Install dependencies, build (warnings are errors), and run the default test suite
# (everything but the tests labelled slow). Pass -L slow to run the slow ones instead.
# SUSP_CI_FUZZ=1 then also fuzzes the case-file parser and the CSV reader for a bounded time
# (SUSP_CI_FUZZ_SECONDS per target, default 30: 60 s in all; skipped with a note without clang).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
bash scripts/build.sh -DSUSP_WERROR=ON
source scripts/env.sh
if [ $# -eq 0 ]; then set -- -LE slow; fi
ctest --test-dir build --output-on-failure -j 2 "$@"
if [ "${SUSP_CI_FUZZ:-0}" = 1 ]; then
  bash scripts/fuzz.sh "${SUSP_CI_FUZZ_SECONDS:-30}"
fi
