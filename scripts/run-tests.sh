#!/usr/bin/env bash
# Install dependencies, check the formatting, build (warnings are errors), and run the default
# test suite (everything but the tests labelled slow). Pass -L slow to run the slow ones instead.
# SUSP_CI_SANITIZE=1 (set by .ci/run) also builds build-asan/ with ASan + UBSan (RelWithDebInfo,
# without the Trilinos bridge, whose tests alone would not fit CI's budget under the sanitizers;
# the GMLS backend still runs with its direct solver) and runs the same suite there, less the
# tests in SANITIZE_SKIP: the ones that take over ~100 s each under the sanitizers (measured
# 2026-12-17, docs/developing.md). They run unsanitized above; their code paths (lubrication,
# the channel, GMLS pairs, restarts) are also reached by shorter sanitized tests. Since
# 2026-12-18 also the enriched spheroid tests (40-90 s each unsanitized, so several minutes
# sanitized; their line functions run sanitized in unit.test_gmls_enrich), and
# validation.test_gmls_geom_moving_turn (32 s unsanitized; the enrichment guard it checks runs
# sanitized in mpi.test_gmls_geom_moving_mpi's spheroid scene).
# SUSP_SKIP_FORMAT=1 skips the clang-format check.
# SUSP_CI_FUZZ=1 then also fuzzes the case-file parser and the CSV reader for a bounded time
# (SUSP_CI_FUZZ_SECONDS per target, default 30: 60 s in all; skipped with a note without clang).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
if [ "${SUSP_SKIP_FORMAT:-0}" != 1 ] && git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  # Every tracked C file as .clang-format has it (clang-format 14, Debian 12; clang-format -i
  # FILE fixes one).
  git ls-files -z -- '*.c' '*.h' | xargs -0 clang-format --dry-run -Werror
fi
bash scripts/build.sh -DSUSP_WERROR=ON
source scripts/env.sh
if [ $# -eq 0 ]; then set -- -LE slow; fi
ctest --test-dir build --output-on-failure -j 2 "$@"
if [ "${SUSP_CI_FUZZ:-0}" = 1 ]; then
  bash scripts/fuzz.sh "${SUSP_CI_FUZZ_SECONDS:-30}"
fi
if [ "${SUSP_CI_SANITIZE:-0}" = 1 ]; then
  start=$(date +%s)
  BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo bash scripts/build.sh -DSUSP_WERROR=ON \
    -DSUSP_SANITIZE=ON -DSUSP_WITH_TRILINOS=OFF -DSUSP_BENCHMARKS=OFF
  SANITIZE_SKIP='test_lubric_(pair|dense|shear|stability|mpi|batchelor_green)|lubric_step_rejection'
  SANITIZE_SKIP+='|test_channel_sphere|test_fcm_pair|test_resistance_(exact|pd)|test_shape_mesh'
  SANITIZE_SKIP+='|restart_exact_fcm|restart_other_ranks|conformance\.(fcm\.channel|gmls)'
  SANITIZE_SKIP+='|case_ch[24]_|test_gmls_stokes_two_spheres|test_gmls_geom_(spheroid|jeffery|moving_turn)'
  ctest --test-dir build-asan --output-on-failure -j 2 -E "$SANITIZE_SKIP" "$@"
  echo "run-tests: ASan + UBSan build and suite took $(($(date +%s) - start)) s"
fi
