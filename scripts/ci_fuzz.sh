#!/usr/bin/env bash
# CI (issue 4): builds the libFuzzer targets with clang-14 in build-fuzz and runs each for a bounded
# time from its committed seed corpus (fuzz/corpus/<target>/); any crash, sanitizer report, leak,
# timeout or out-of-memory fails the script, and the input that did it is kept under
# build-fuzz/fuzz-artifacts/ (reproduce: build-fuzz/fuzz/fuzz_<target> <file>).
# Environment: BUILD (build-fuzz), JOBS (2), FUZZ_SECONDS (30 per target), CC/CXX (clang-14).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-fuzz}
JOBS=${JOBS:-2}
FUZZ_SECONDS=${FUZZ_SECONDS:-30}
export CC=${CC:-clang-14} CXX=${CXX:-clang++-14}

start=$(date +%s)
# -O1 with line tables (enough for the reports' stack traces), as the sanitize stage builds: -O2 -g
# cost a third more compile time for a few more executions a second (issue 36).
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DPLATOON_FUZZ=ON -DPLATOON_TESTS=OFF -DPLATOON_MPI=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target fuzz_experiment fuzz_sweep fuzz_result
built=$(date +%s)

artifacts="$(pwd)/$BUILD/fuzz-artifacts"
mkdir -p "$artifacts"
status=0
for target in experiment sweep result; do
  # New inputs go to a scratch corpus; the committed one is only read.
  work="$BUILD/fuzz-corpus/$target"
  max_len=4096
  [ "$target" = result ] && max_len=8192  # a compact job file of 3 D0 values is about 3.7 KB
  mkdir -p "$work"
  echo "ci_fuzz.sh: fuzz_$target for $FUZZ_SECONDS s" >&2
  if ! "$BUILD/fuzz/fuzz_$target" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=2048 \
       -max_len="$max_len" -dict=fuzz/json.dict -print_final_stats=1 -artifact_prefix="$artifacts/${target}-" \
       "$work" "fuzz/corpus/${target}_fuzzer" 2>"$BUILD/fuzz-$target.log"; then
    status=1
    echo "ci_fuzz.sh: fuzz_$target FOUND A PROBLEM:" >&2
    grep -v -E '^#[0-9]+' "$BUILD/fuzz-$target.log" | tail -60 >&2
    ls -l "$artifacts" >&2
  else
    grep -E '^(#[0-9]+[[:space:]]+DONE|Done)' "$BUILD/fuzz-$target.log" >&2 || true
  fi
done
end=$(date +%s)
echo "ci_fuzz.sh: build $((built - start)) s, fuzzing $((end - built)) s, total $((end - start)) s:" \
     "$([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
