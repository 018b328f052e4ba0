#!/usr/bin/env bash
# Fuzz the case-file parser and the CSV particle reader with libFuzzer (tests/fuzz/).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     (default 300 s; targets:
#   case_file particles_csv)
# Builds build-fuzz/ with clang (-DSUSP_FUZZ=ON: ASan + UBSan + coverage; C only: no GMLS and no
# mesh bridge, whose C++ the fuzzer flags would also reach), runs each target from its committed
# seed corpus (tests/fuzz/corpus/<target>, read only) into a working corpus
# build-fuzz/corpus/<target>, and prints how many inputs ran. A crash, leak, timeout or
# property violation leaves its input in build-fuzz/artifacts/<target>/ and fails the script:
# fix it, then copy the input into tests/fuzz/corpus/<target>/ so the replay test keeps it fixed.
# Without clang it says so and exits 0 (nothing to run).
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(case_file particles_csv)
cc=${SUSP_FUZZ_CC:-$(command -v clang-14 || command -v clang || true)}
if [ -z "$cc" ] || ! echo 'int LLVMFuzzerTestOneInput(const char *d, long n) { return 0; }' |
    "$cc" -x c -fsanitize=fuzzer -o /dev/null - 2>/dev/null; then
  echo "fuzz: skipped: no clang with -fsanitize=fuzzer (apt-get install clang-14)"
  exit 0
fi
build=${BUILD_DIR:-build-fuzz}
echo "fuzz: building $build with $cc"
CC=$cc cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUSP_FUZZ=ON \
  -DSUSP_WITH_GMLS=OFF -DSUSP_WITH_MESH=OFF -DSUSP_OPENMP=OFF >"$build.configure.log" 2>&1 \
  || { cat "$build.configure.log" >&2; exit 1; }
cmake --build "$build" -j "${SUSP_FUZZ_JOBS:-2}" --target "${targets[@]/#/fuzz_}" \
  >"$build.build.log" 2>&1 || { tail -40 "$build.build.log" >&2; exit 1; }
source scripts/env.sh
# Two phases per target: fuzz with leak detection off (fast stack unwinding; OpenMPI's own
# allocations in other threads would otherwise be reported as leaks of the input, unsuppressible
# with fast unwinding), then run every input of the working corpus once with leak detection on
# and full unwinding, so that tests/support/lsan.supp can tell MPI's leaks from ours.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_stack_use_after_return=0}
supp=suppressions=$PWD/tests/support/lsan.supp:fast_unwind_on_malloc=0
status=0
for t in "${targets[@]}"; do
  work=$build/corpus/$t art=$build/artifacts/$t
  mkdir -p "$work" "$art"
  exe=$build/tests/fuzz/fuzz_$t log=$build/fuzz_$t.log
  ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0 \
    "$exe" "$work" "tests/fuzz/corpus/$t" -dict="tests/fuzz/$t.dict" -detect_leaks=0 \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$art/" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1)
  ASAN_OPTIONS=$ASAN_OPTIONS:fast_unwind_on_malloc=0 LSAN_OPTIONS=$supp \
    "$exe" "$work" "tests/fuzz/corpus/$t" -runs=0 -detect_leaks=1 -timeout=10 \
    -artifact_prefix="$art/" >"$log.leaks" 2>&1
  lrc=$?
  # LeakSanitizer's own tracer can fail on these machines ("LeakSanitizer has encountered a fatal
  # error", seen once in two CI-like runs, on inputs that pass the fuzz phase): that is the tool
  # failing, not a leak, so it is reported as "leak check not run" and its empty artifact is
  # dropped; a real leak ("detected memory leaks") still fails.
  if [ "$lrc" -ne 0 ] && grep -q 'LeakSanitizer has encountered a fatal error' "$log.leaks" &&
      ! grep -q 'detected memory leaks' "$log.leaks"; then
    echo "fuzz: $t: leak check not run: LeakSanitizer's tracer failed (see $log.leaks)"
    find "$art" -type f -empty -name 'crash-*' -delete
    lrc=0
  fi
  corpus=$(find "$work" "tests/fuzz/corpus/$t" -type f | wc -l)
  found=$(find "$art" -type f | wc -l)
  echo "fuzz: $t: ${runs:-?} inputs in ${seconds} s (${cov:-cov: ?} edges; exit $rc), leak check" \
    "of $corpus corpus inputs (exit $lrc); $found finding(s) in $art"
  if [ "$rc" -ne 0 ] || [ "$lrc" -ne 0 ] || [ "$found" -ne 0 ]; then
    grep -hE 'ERROR|SUMMARY|property violated|runtime error' "$log" "$log.leaks" | head -10 >&2
    status=1
  fi
done
exit $status
