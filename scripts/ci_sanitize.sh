#!/usr/bin/env bash
# CI (issue 4): an AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan, the unit and
# fault tests under it, and a small sweep; fails on any test failure or any sanitizer report.
#
# Reports go to files (log_path) rather than stderr, so a report inside a child process (the tests
# run the real binary) is caught even when the test only checks an exit status; any file there
# fails the script.
# Environment: BUILD (build-asan), JOBS (2), SANITIZE_EXCLUDE (a ctest -E regex of tests left out).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
BUILD=${BUILD:-build-asan}
JOBS=${JOBS:-2}
# Left out under the sanitizers (both run in the normal build of `make test`):
#  - the flat-memory case: ASan's quarantine and shadow memory make RSS meaningless;
#  - the out-of-memory case: it limits the address space (ulimit -v 150000), and ASan reserves
#    terabytes of it for its shadow at start, so the binary cannot even start (the case runs in
#    CI's Release test stage);
#  - the kernel-vs-reference comparison in every mode and ISA: ~180 s under ASan on 2 cores, the
#    long pole of the run; the kernels still run under ASan in the invariance, regression, sweep
#    and fault tests. The informed path's twin of it (every loss, latency, noise and lag mode,
#    r = 1..4 against the scalar reference, 21 s in Release) is left out for the same reason;
#    the informed kernel still runs under ASan in its hand cases and the simulate tests.
#    Run them with SANITIZE_EXCLUDE=faults/many_jobs_flat_memory.
#  - the two walks of every field and flag through the real binary (field_spellings_test: 352
#    cases of four processes each; flags: partial, hex, signed values for every numeric flag):
#    584 s and 161 s under ASan on 2 cores (14 s and 4 s in Release), most of the stage's tests.
#    They check messages, which the sanitizers do not; the parsers they reach run under ASan in
#    the other CLI tests (input rules, bad inputs, every value cut to an excerpt) and under the
#    fuzzers of the next stage (issue 36, CI within 45 minutes).
SANITIZE_EXCLUDE=${SANITIZE_EXCLUDE:-faults/many_jobs_flat_memory|faults/out_of_memory|kernel/kernel matches the reference sample by sample|kernel/informed kernel matches the reference sample by sample|cli/every field refuses the same values in every spelling|cli/flags: partial, hex, signed-with-space values are refused for every numeric flag}

start=$(date +%s)
reports="$root/$BUILD/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# No suppressions are needed (none proven): libgomp's pool is reported by neither ASan nor LSan here.
export ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:halt_on_error=1"
export UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="log_path=$reports/lsan"

# -O1 with line tables (enough for the reports' stack traces, cheaper to build than full -g) and
# without NDEBUG, so the debug asserts are checked too.
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DPLATOON_SANITIZE=address,undefined -DPLATOON_MPI=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS"
built=$(date +%s)

status=0
# Under ASan the signal cases get a little more time to stop (the kernel is several times slower).
FAULT_STOP_LIMIT_S=${FAULT_STOP_LIMIT_S:-3} ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" \
  -E "$SANITIZE_EXCLUDE" || status=1
tested=$(date +%s)

# A small sweep end to end, a run with its files, the dry runs of every committed sweep.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bin="$BUILD/platoon"
"$bin" sweep sweeps/smoke.json --results "$tmp/results" --no-figures || status=1
"$bin" sweep sweeps/smoke.json --results "$tmp/results" --no-figures || status=1  # all reused
"$bin" run --samples 50 --T 5 --out "$tmp/run" >/dev/null || status=1
"$bin" run --dump-default | "$bin" run --config - --samples 20 --T 5 >/dev/null || status=1
for s in sweeps/*.json; do "$bin" sweep "$s" --dry-run >/dev/null || status=1; done
"$bin" stability --r 2 --kv 0.5 --kp 0.02 --n-w 400 >/dev/null || status=1

if compgen -G "$reports/*" >/dev/null; then
  echo "ci_sanitize.sh: sanitizer reports:" >&2
  for f in "$reports"/*; do echo "=== $f" >&2; cat "$f" >&2; done
  status=1
fi
end=$(date +%s)
echo "ci_sanitize.sh: build $((built - start)) s, tests $((tested - built)) s, sweep $((end - tested)) s," \
     "total $((end - start)) s: $([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
