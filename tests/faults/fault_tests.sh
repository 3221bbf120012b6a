#!/usr/bin/env bash
# Fault tests (issues 4 and 9) with real signals and real files, driving the built `platoon` binary.
# Usage: fault_tests.sh PLATOON_BINARY CASE
# Cases: kill9_resume sigint sigterm sigint_in_job sigint_long_samples damaged_blocks
#        odd_cache_entries tmp_leftovers stale_job_files failing_job sweep_stdin same_name
#        readonly_cache sigterm_figures deep_json unwritable_output full_disk readonly_mid_sweep
#        many_jobs_flat_memory signals_every_phase sigint_figures huge_platoon out_of_memory
#        mpi_signals_and_errors dry_run_huge
# Exit 0 = pass, 77 = skipped (ctest SKIP_RETURN_CODE), anything else = fail.
# Environment: FAULT_STOP_LIMIT_S (default 2): how soon a signalled run must exit;
#              FAULT_MANY_JOBS (default 2000): jobs of the flat-memory sweep (10000 for the full check).
set -uo pipefail

BIN=${1:?usage: fault_tests.sh PLATOON_BINARY CASE}
CASE=${2:?usage: fault_tests.sh PLATOON_BINARY CASE}
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
STOP_LIMIT_S=${FAULT_STOP_LIMIT_S:-2}
PY=/usr/bin/python3

WORK=$(mktemp -d "${TMPDIR:-/tmp}/platoon-faults-XXXXXX")
MOUNTED=""
cleanup() {
  if [ -n "$MOUNTED" ]; then umount "$MOUNTED" 2>/dev/null; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
cd "$WORK" || exit 1

fail() { echo "FAIL [$CASE]: $*" >&2; for f in "$WORK"/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done; exit 1; }
skip() { echo "SKIP [$CASE]: $*" >&2; exit 77; }
note() { echo "[$CASE] $*"; }
now_ns() { date +%s%N; }

# A sweep of 30 short jobs (a few seconds in all), so a signal lands between and inside jobs.
write_sweep() {  # file name samples [T, default 20 s]
  cat >"$1" <<EOF
{"name": "$2", "base": {"coordination": "cacc", "followers": 8, "T": ${4:-20}, "h": 0.01, "D0": [6.25, 8.25]},
 "axes": [{"field": "d", "values": [2, 3, 4, 5, 6]}, {"field": "r", "values": [1, 2, 3]},
          {"field": "seed", "values": [1, 2]}],
 "samples": $3, "seed": 1}
EOF
}
JOBS_TOTAL=30
# Each job has 2 D0 values and, with n <= 500, one block per D0.
BLOCKS_TOTAL=60

count_jobs() { find "$1" -maxdepth 1 -name '*.json' ! -name '.*' 2>/dev/null | wc -l; }
# Block files in a results folder's cache (temporaries not counted).
count_blocks() { find "$1/.cache/blocks" -name '*.json' ! -name '*.tmp.*' 2>/dev/null | wc -l; }
block_files() { find "$1/.cache/blocks" -name '*.json' ! -name '*.tmp.*' 2>/dev/null | sort; }

# Waits (up to 120 s) until the results folder's cache holds at least one block.
wait_first_block() {  # results_dir pid
  local i
  for i in $(seq 1 6000); do
    [ "$(count_blocks "$1")" -ge 1 ] && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.02
  done
  return 1
}

# Every block file parses as a block file (its checksum is checked by the next run).
check_blocks_parse() {  # results_dir
  "$PY" - "$1" <<'PYEOF' || fail "a block file in $1 is not whole"
import json, os, sys
root = os.path.join(sys.argv[1], ".cache", "blocks")
for d, _, files in os.walk(root):
    for name in files:
        if ".tmp." in name:
            continue
        with open(os.path.join(d, name)) as f:
            doc = json.load(f)
        if doc.get("format") != "platoon-block" or "checksum" not in doc:
            sys.exit(f"{os.path.join(d, name)}: not a block file")
PYEOF
}

# Every job file parses, is a result document and carries its own id; no temporary file is left.
check_job_files_valid() {  # jobs_dir
  "$PY" - "$1" <<'PYEOF' || fail "a job file in $1 is not a valid result"
import json, os, sys
d = sys.argv[1]
for name in sorted(os.listdir(d)):
    path = os.path.join(d, name)
    if name.startswith('.') or '.tmp.' in name:
        sys.exit(f"temporary file left behind: {path}")
    with open(path) as f:
        doc = json.load(f)
    if doc.get("job_id") + ".json" != name:
        sys.exit(f"{path}: job_id {doc.get('job_id')} does not match the name")
PYEOF
}

# Runs the sweep uninterrupted into ref/ (the table every interrupted run must end with).
reference_table() {  # sweep_file
  "$BIN" --log-level warn sweep "$1" --results ref --no-figures >ref.log 2>&1 || fail "reference sweep failed"
  [ -f ref/"$(basename "$1" .json)"/table.csv ] || fail "reference sweep wrote no table"
}

# Starts a sweep in the background, waits for its first block, sends a signal; checks promptness
# and the exit status.
signal_mid_sweep() {  # sweep_file results signal expected_rc
  "$BIN" sweep "$1" --results "$2" --no-figures >run1.log 2>&1 &
  local pid=$!
  wait_first_block "$2" "$pid" || { wait "$pid"; fail "the sweep ended (status $?) before its first block was written"; }
  local t0 t1 rc
  t0=$(now_ns)
  kill -s "$3" "$pid"
  wait "$pid"
  rc=$?
  t1=$(now_ns)
  local ms=$(( (t1 - t0) / 1000000 ))
  note "SIG$3 -> exit status $rc after ${ms} ms; $(count_blocks "$2") of $BLOCKS_TOTAL blocks kept"
  [ "$rc" -eq "$4" ] || fail "exit status $rc after SIG$3, expected $4"
  [ "$ms" -le $(( STOP_LIMIT_S * 1000 )) ] || fail "took ${ms} ms to stop after SIG$3 (limit ${STOP_LIMIT_S} s)"
}

# "R reused, 0 to extend, C to compute": what the log of a run says the cache held.
expect_plan() {  # log reused to_compute
  grep -q ": $2 reused, 0 to extend, $3 to compute" "$1" ||
    fail "$1 does not say $2 blocks reused and $3 to compute: $(grep -m1 'blocks of' "$1")"
}

# Sends a signal to a background process and waits for it: its status in SIG_RC, the
# milliseconds from the signal to its end in SIG_MS.
signal_and_wait() {  # pid signal
  local t0
  t0=$(now_ns)
  kill -s "$2" "$1"
  wait "$1"
  SIG_RC=$?
  SIG_MS=$(( ($(now_ns) - t0) / 1000000 ))
}

# A signal while the figures are drawn stops the figure script at once: a fake repository whose
# scripts/draw_sweep.py (what a sweep runs for its figures and page) sleeps, so the figure phase
# is long.
signal_during_figures() {  # signal expected_rc
  [ -x /usr/bin/python3 ] || skip "no /usr/bin/python3 to draw figures with"
  mkdir -p repo/scripts repo/sweeps
  cat >repo/scripts/draw_sweep.py <<'PYEOF'
import os, sys, time
open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot.pid"), "w").write(str(os.getpid()))
time.sleep(60)
PYEOF
  write_sweep repo/sweeps/faults.json faults 16
  # The sleeping script is named by PLATOON_SOURCE_DIR, which overrides the scripts beside the
  # binary.
  PLATOON_SOURCE_DIR="$WORK/repo" "$BIN" sweep repo/sweeps/faults.json --results res >run1.log 2>&1 &
  local pid=$!
  for _ in $(seq 1 3000); do [ -s repo/scripts/plot.pid ] && break; sleep 0.02; done
  [ -s repo/scripts/plot.pid ] || { kill -KILL $pid; fail "the plot script never started"; }
  local plot
  plot=$(cat repo/scripts/plot.pid)
  signal_and_wait "$pid" "$1"
  local rc=$SIG_RC ms=$SIG_MS
  note "SIG$1 during the figures -> exit status $rc after ${ms} ms"
  [ "$rc" -eq "$2" ] || fail "exit status $rc, expected $2"
  [ "$ms" -le 2000 ] || fail "took ${ms} ms: the plot script was waited for"
  sleep 0.2
  ! kill -0 "$plot" 2>/dev/null || { kill -KILL "$plot"; fail "the plot script (pid $plot) still runs"; }
  [ -f res/faults/table.csv ] || fail "the table, written before the figures, is missing"
}

case "$CASE" in

kill9_resume)
  write_sweep faults.json faults 256 100
  reference_table faults.json
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 &
  pid=$!
  wait_first_block res "$pid" || fail "the sweep ended before its first block was written"
  kill -KILL "$pid"
  { wait "$pid"; } 2>/dev/null  # no "Killed" line from the shell
  rc=$?
  [ "$rc" -eq 137 ] || fail "exit status $rc after SIGKILL, expected 137"
  kept=$(count_blocks res)
  note "killed with $kept of $BLOCKS_TOTAL blocks written"
  [ "$kept" -lt "$BLOCKS_TOTAL" ] || fail "the sweep finished before the kill: make it longer"
  [ ! -f res/faults/table.csv ] || fail "a table was written by the killed run"
  # What the kill left may include temporary files; every block written must be whole.
  find res -name '*.tmp.*' | sed 's/^/  left over: /'
  check_blocks_parse res
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "resume failed"
  expect_plan run2.log "$kept" $((BLOCKS_TOTAL - kept))
  ! grep -q "computed again" run2.log || fail "a block written before the kill was not trusted"
  cmp ref/faults/table.csv res/faults/table.csv || fail "resumed table differs from the uninterrupted one"
  check_job_files_valid res/faults/jobs
  [ -z "$(find res -name '*.tmp.*')" ] || fail "the resume left the killed run's temporaries: $(find res -name '*.tmp.*')"
  ;;

sigint | sigterm)
  if [ "$CASE" = sigint ]; then sig=INT rc_expected=130; else sig=TERM rc_expected=143; fi
  # T = 100 s: with the r = 1 early exit the 20 s sweep could end before the signal (seen once).
  write_sweep faults.json faults 256 100
  signal_mid_sweep faults.json res "$sig" "$rc_expected"
  kept=$(count_blocks res)
  [ "$kept" -ge 1 ] || fail "no finished block kept"
  [ "$kept" -lt "$BLOCKS_TOTAL" ] || fail "the sweep finished before the signal: make it longer"
  check_blocks_parse res
  [ -z "$(find res -name '*.tmp.*')" ] || fail "a signal left temporaries: $(find res -name '*.tmp.*')"
  [ ! -f res/faults/table.csv ] || fail "an interrupted sweep wrote a table"
  [ "$(count_jobs res/faults/jobs)" -eq 0 ] || fail "an interrupted sweep wrote job files"
  grep -qi "interrupted" run1.log || fail "the log does not say the run was interrupted"
  # The finished blocks are kept: a rerun reuses them and ends with the uninterrupted table.
  reference_table faults.json
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "resume failed"
  expect_plan run2.log "$kept" $((BLOCKS_TOTAL - kept))
  cmp ref/faults/table.csv res/faults/table.csv || fail "resumed table differs from the uninterrupted one"
  ;;

sigint_in_job)
  # One long job (and one long `platoon run`): the signal must stop the kernel inside the job.
  cat >long.json <<'EOF'
{"name": "long", "base": {"coordination": "cacc", "followers": 10, "T": 50, "D0": [6.25]},
 "samples": 100000000, "seed": 1}
EOF
  for cmd in sweep run; do
    if [ $cmd = sweep ]; then
      "$BIN" sweep long.json --results res --no-figures >run_$cmd.log 2>&1 &
    else
      "$BIN" run --samples 100000000 --D0 6.25 --out res/run_out >run_$cmd.log 2>&1 &
    fi
    pid=$!
    sleep 1
    kill -0 "$pid" 2>/dev/null || { wait "$pid"; fail "platoon $cmd ended (status $?) before the signal"; }
    t0=$(now_ns)
    kill -INT "$pid"
    wait "$pid"
    rc=$?
    ms=$(( ($(now_ns) - t0) / 1000000 ))
    note "platoon $cmd: SIGINT inside a job -> exit status $rc after ${ms} ms"
    [ "$rc" -eq 130 ] || fail "platoon $cmd: exit status $rc after SIGINT, expected 130"
    [ "$ms" -le $(( STOP_LIMIT_S * 1000 )) ] || fail "platoon $cmd took ${ms} ms to stop (limit ${STOP_LIMIT_S} s)"
  done
  [ "$(count_jobs res/long/jobs)" -eq 0 ] || fail "an interrupted job was written"
  ! ls res/run_out* >/dev/null 2>&1 || fail "an interrupted run wrote $(ls res/run_out*)"
  ;;

sigint_long_samples)
  # Samples of 2e8 steps each (T = 200000 s at h = 0.001 s): the signal must be seen inside a
  # sample, by `platoon sweep` and by `platoon run` alike, whatever the length of a block.
  cat >long.json <<'EOF'
{"name": "long", "base": {"coordination": "cacc", "followers": 10, "T": 200000, "h": 0.001,
 "D0": [6.25]}, "samples": 4, "seed": 1}
EOF
  for cmd in sweep run; do
    for sig in INT TERM; do
      if [ $cmd = sweep ]; then
        "$BIN" sweep long.json --results res --no-figures >run_$cmd.log 2>&1 &
      else
        "$BIN" run --samples 4 --T 200000 --h 0.001 --D0 6.25 >run_$cmd.log 2>&1 &
      fi
      pid=$!
      sleep 1.5
      kill -0 "$pid" 2>/dev/null || { wait "$pid"; fail "platoon $cmd ended (status $?) before the signal"; }
      t0=$(now_ns)
      kill -s $sig "$pid"
      wait "$pid"
      rc=$?
      ms=$(( ($(now_ns) - t0) / 1000000 ))
      note "platoon $cmd, 2e8-step samples: SIG$sig -> exit status $rc after ${ms} ms"
      if [ $sig = INT ]; then want=130; else want=143; fi
      [ "$rc" -eq $want ] || fail "platoon $cmd: exit status $rc after SIG$sig, expected $want"
      [ "$ms" -le 500 ] || fail "platoon $cmd took ${ms} ms to stop (limit 500 ms)"
    done
  done
  [ "$(count_blocks res)" -eq 0 ] || fail "an interrupted block was written"
  ;;

damaged_blocks)
  # Six block files damaged in six ways, the cache's only copies: each is named in the log,
  # computed again (and only those), and the table is the one before.
  write_sweep faults.json faults 64
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 || fail "first run failed"
  cp res/faults/table.csv table_before.csv
  mapfile -t files < <(block_files res)
  truncate -s 200 "${files[0]}"
  printf 'not json at all' >"${files[1]}"
  : >"${files[2]}"
  cp "${files[10]}" "${files[3]}"  # another block's (valid) file under this name
  "$PY" - "${files[4]}" "${files[5]}" <<'PYEOF'
import re, sys
# One digit flipped: the first digit of the tally's collision count.
p = sys.argv[1]
t = open(p).read()
i = t.index('"collisions":') + len('"collisions":')
t = t[:i] + ("0" if t[i] == "9" else str(int(t[i]) + 1)) + t[i + 1:]
open(p, "w").write(t)
# A consistent edit: the provenance's host changed, which nothing but the checksum covers.
p = sys.argv[2]
t = open(p).read()
t2 = re.sub(r'"host":"[^"]*"', '"host":"elsewhere"', t, count=1)
assert t2 != t
open(p, "w").write(t2)
PYEOF
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "rerun failed"
  for f in "${files[@]:0:6}"; do
    grep -qF "$f" run2.log || fail "the log does not name $f"
  done
  grep -q "does not parse" run2.log || fail "the log does not say why (does not parse)"
  grep -q "another unit\|not block" run2.log || fail "the log does not say a block is another's"
  [ "$(grep -c 'fails its checksum' run2.log)" -eq 2 ] || fail "the flipped digit and the edit are not both caught by the checksum"
  expect_plan run2.log 54 6
  cmp table_before.csv res/faults/table.csv || fail "the table after computing again differs"
  "$BIN" sweep faults.json --results res --no-figures >run3.log 2>&1 || fail "third run failed"
  grep -q "nothing to compute" run3.log || fail "the blocks written over are not trusted"
  ;;

odd_cache_entries)
  # A FIFO, a link to /dev/zero and a folder where block files belong: no hang, no memory eaten, no
  # abort; each is reported, computed again and replaced.
  [ -x /usr/bin/time ] || skip "/usr/bin/time is missing (scripts/install_deps.sh installs package time)"
  write_sweep faults.json faults 64
  # The first run's peak RSS is the yardstick (a fixed bound fails under ASan's shadow memory):
  # reading /dev/zero up to the 64 MiB block-file bound would add at least that much.
  /usr/bin/time -f '%M' -o rss1.txt "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 ||
    fail "first run failed"
  cp res/faults/table.csv table_before.csv
  mapfile -t files < <(block_files res)
  rm "${files[0]}" "${files[1]}" "${files[2]}"
  mkfifo "${files[0]}"
  ln -s /dev/zero "${files[1]}"
  mkdir -p "${files[2]}/inside"
  timeout 60 /usr/bin/time -f '%M' -o rss.txt "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1
  rc=$?
  [ "$rc" -ne 124 ] || fail "the sweep hung on the odd cache entries"
  [ "$rc" -eq 0 ] || fail "the sweep failed (status $rc) on the odd cache entries"
  rss1=$(tail -1 rss1.txt)
  rss2=$(tail -1 rss.txt)
  note "peak RSS $rss2 KiB (first run $rss1 KiB)"
  [ "$rss2" -lt $((rss1 + 49152)) ] ||
    fail "the sweep used $rss2 KiB, $((rss2 - rss1)) KiB more than the first run: /dev/zero was read"
  grep -q "is a FIFO, not a regular file" run2.log || fail "the FIFO is not reported"
  grep -q "is a character device, not a regular file" run2.log || fail "the link to /dev/zero is not reported"
  grep -q "is a folder, not a regular file" run2.log || fail "the folder is not reported"
  expect_plan run2.log 57 3
  cmp table_before.csv res/faults/table.csv || fail "the table differs"
  for k in 0 1 2; do
    { [ -f "${files[$k]}" ] && [ ! -L "${files[$k]}" ]; } || fail "${files[$k]} is not a block file again"
  done
  ;;

tmp_leftovers)
  # Temporaries of writers that are gone are removed; those of a live writer are kept.
  write_sweep faults.json faults 64
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 || fail "first run failed"
  host=$(hostname | tr './ ' '___')
  sleep 0 &
  dead=$!
  wait $dead
  ! kill -0 $dead 2>/dev/null || skip "pid $dead was reused at once"
  block=$(block_files res | head -1)
  dead_files=("$block.tmp.$host.$dead.AbCdEf" "res/faults/table.csv.tmp.$host.$dead.XyZ123"
              "res/faults/jobs/0123456789abcdef.json.tmp.$host.$dead.Q1w2E3")
  live_file="$block.tmp.$host.$$.LiVe00"
  old_file="$(dirname "$block")/3.json.tmp.Ab12Cd"  # the naming of earlier versions, 2 hours old
  # What a killed writer leaves: the start of a JSON document (blocks, job files) or of a table.
  for f in "${dead_files[@]}" "$live_file" "$old_file"; do echo '{"partial' >"$f"; done
  # Issue 36: names of that form that this tool did not write are left: binary content, a link
  # (and what it points to), a file with a second hard link.
  printf '\0\1\2binary' >"$block.tmp.$host.$dead.NotOur"
  echo '{"theirs": 1}' >theirs.json
  ln -s "$WORK/theirs.json" "$block.tmp.$host.$dead.LiNk00"
  ln theirs.json "res/faults/table.csv.tmp.$host.$dead.HaRd00"
  touch -d '2 hours ago' "$old_file"
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "rerun failed"
  for f in "${dead_files[@]}" "$old_file"; do [ ! -e "$f" ] || fail "$f was left"; done
  [ -e "$live_file" ] || fail "the temporary of a live writer (this shell, pid $$) was removed"
  for f in "$block.tmp.$host.$dead.NotOur" "$block.tmp.$host.$dead.LiNk00" \
           "res/faults/table.csv.tmp.$host.$dead.HaRd00"; do
    [ -e "$f" ] || [ -L "$f" ] || fail "$f, not written by platoon, was removed"
  done
  [ "$(cat theirs.json)" = '{"theirs": 1}' ] || fail "the file a temporary name links to was changed"
  grep -q "nothing to compute" run2.log || fail "the rerun computed something"
  ;;

stale_job_files)
  # The sweep folder follows the plan: after a value changes, jobs/ holds the new plan's jobs only.
  write_sweep faults.json faults 16
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 || fail "first run failed"
  [ "$(count_jobs res/faults/jobs)" -eq "$JOBS_TOTAL" ] || fail "jobs/ does not hold the $JOBS_TOTAL jobs"
  sed -i 's/"values": \[2, 3, 4, 5, 6\]/"values": [2, 3, 4, 5, 7]/' faults.json
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "second run failed"
  "$BIN" sweep faults.json --dry-run 2>/dev/null | awk 'NR > 1 {print $2 ".json"}' | sort >planned.txt
  (cd res/faults/jobs && ls | sort) >present.txt
  diff planned.txt present.txt || fail "jobs/ is not exactly the plan's jobs"
  grep -q "removed 6 job file(s)" run2.log || fail "the log does not say 6 stale job files were removed"
  ;;

failing_job)
  # One job fails whenever it is computed: it is named, recorded in summary.json, the other 29
  # finish and are in the table, the exit status is 1; a rerun without the fault computes only it.
  write_sweep faults.json faults 64
  reference_table faults.json
  bad=$("$BIN" sweep faults.json --dry-run 2>/dev/null | awk '$1 == 7 {print $2}')
  [ -n "$bad" ] || fail "no id for job 7"
  PLATOON_TEST_FAIL_JOB=$bad "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1
  rc=$?
  [ "$rc" -eq 1 ] || fail "exit status $rc with a failing job, expected 1"
  grep -q "job 7 (.*$bad) failed: injected fault" run1.log || fail "the log does not name the failing job"
  grep -q "1 of 30 job(s) failed" run1.log || fail "the log does not sum up the failure"
  rows=$(( $(wc -l <res/faults/table.csv) - 1 ))
  [ "$rows" -eq 58 ] || fail "the table has $rows rows, expected the other 29 jobs x 2 D0"
  ! grep -q "^$bad," res/faults/table.csv || fail "the failed job is in the table"
  "$PY" - "$bad" <<'PYEOF' || fail "summary.json does not record the failure"
import json, sys
s = json.load(open("res/faults/summary.json"))
assert s["complete"] is False
assert [f["id"] for f in s["failed"]] == [sys.argv[1]], s["failed"]
assert "injected fault" in s["failed"][0]["error"]
PYEOF
  # Every resume fails the same way, without stopping the others ...
  PLATOON_TEST_FAIL_JOB=$bad "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1
  [ $? -eq 1 ] || fail "the resume with the fault did not exit 1"
  expect_plan run2.log 58 2
  # ... and once the cause is gone, only the failed job is computed.
  "$BIN" sweep faults.json --results res --no-figures >run3.log 2>&1 || fail "the rerun without the fault failed"
  expect_plan run3.log 58 2
  cmp ref/faults/table.csv res/faults/table.csv || fail "the table after the fix differs from the reference"
  ;;

sweep_stdin)
  # `platoon sweep -` reads standard input once, from a file or a pipe.
  write_sweep faults.json faults 16
  reference_table faults.json
  "$BIN" sweep - --results res1 --no-figures <faults.json >run1.log 2>&1 || fail "sweep - < file failed"
  cmp ref/faults/table.csv res1/faults/table.csv || fail "sweep - < file gave another table"
  cat faults.json | "$BIN" sweep - --results res2 --no-figures >run2.log 2>&1 || fail "cat | sweep - failed"
  cmp ref/faults/table.csv res2/faults/table.csv || fail "cat | sweep - gave another table"
  "$BIN" sweep - --dry-run <faults.json >dry.log 2>&1 || fail "sweep - --dry-run failed"
  grep -q "30 job(s)" dry.log || fail "the dry run from stdin does not list the jobs"
  printf '{"name": "x", "base": {"tua": 1}}' | "$BIN" sweep - --results res3 >bad.log 2>&1
  [ $? -eq 2 ] || fail "a bad sweep on stdin did not exit 2"
  grep -q "(standard input)" bad.log || fail "the error does not name standard input"
  [ ! -e res3 ] || fail "a bad sweep on stdin wrote something"
  ;;

same_name)
  # Two sweep files with one name: the second is refused (naming both) before it writes anything.
  mkdir a b
  write_sweep a/faults.json faults 16
  write_sweep b/faults.json faults 16
  sed -i 's/"seed": 1}/"seed": 2}/' b/faults.json
  "$BIN" sweep a/faults.json --results res --no-figures >run1.log 2>&1 || fail "first sweep failed"
  cp res/faults/table.csv table_a.csv
  blocks=$(count_blocks res)
  "$BIN" sweep b/faults.json --results res --no-figures >run2.log 2>&1
  rc=$?
  note "a second file with the same name -> exit status $rc: $(grep -m1 error run2.log)"
  [ "$rc" -eq 2 ] || fail "exit status $rc, expected 2"
  grep -q "$WORK/a/faults.json" run2.log || fail "the message does not name the owner a/faults.json"
  grep -q "$WORK/b/faults.json" run2.log || fail "the message does not name b/faults.json"
  cmp table_a.csv res/faults/table.csv || fail "the table of a/faults.json was touched"
  [ "$(count_blocks res)" -eq "$blocks" ] || fail "b/faults.json computed blocks before being refused"
  "$BIN" sweep b/faults.json --results res --no-figures --force >run3.log 2>&1 || fail "--force did not take over"
  "$BIN" sweep a/faults.json --results res --no-figures >run4.log 2>&1
  [ $? -eq 2 ] || fail "a/faults.json was not refused after b took the folder over"
  ;;

readonly_cache)
  # A cache that cannot be written: the error comes first, before the sweep folder is made.
  write_sweep faults.json faults 16
  mkdir -p res/.cache/blocks
  if [ "$(id -u)" -eq 0 ]; then
    mount -t tmpfs -o size=1m,ro tmpfs res/.cache/blocks 2>mount.err || skip "cannot mount a read-only tmpfs: $(cat mount.err)"
    MOUNTED=$WORK/res/.cache/blocks
  else
    chmod a-w res/.cache/blocks
  fi
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1
  rc=$?
  note "read-only cache -> exit status $rc: $(grep -m1 error run1.log)"
  [ "$rc" -eq 2 ] || fail "exit status $rc, expected 2"
  grep -q "res/.cache/blocks" run1.log || fail "the message does not name the cache"
  [ ! -e res/faults ] || fail "the sweep folder was made before the cache was found unwritable"
  ;;

sigterm_figures)
  signal_during_figures TERM 143
  ;;

deep_json)
  # A sweep file nested 100000 deep: a clear error (exit 2), no crash, nothing written. The bound
  # is parse_json_text's (io/json_text.h), which every reader of sweeps, merges and the cache uses.
  "$PY" -c "print('{\"name\": \"deep\", \"base\": ' + '[' * 100000 + ']' * 100000 + '}')" >deep.json
  "$BIN" sweep deep.json --results res >run1.log 2>&1
  rc=$?
  note "100000-deep sweep file -> exit status $rc: $(grep -m1 -i error run1.log)"
  [ "$rc" -eq 2 ] || fail "exit status $rc, expected 2"
  grep -q "deep.json" run1.log || fail "the message does not name the file"
  [ ! -e res ] || fail "something was written"
  mkdir shard
  "$BIN" merge shard --into res/deep --sweep deep.json >run2.log 2>&1
  [ $? -eq 2 ] || fail "merge --sweep with the deep file did not exit 2"
  [ ! -e res ] || fail "merge wrote something"
  ;;

unwritable_output)
  write_sweep faults.json faults 16
  : >a_file
  for target in /dev/null/x a_file a_file/sub; do
    "$BIN" sweep faults.json --results "$target" --no-figures >sweep.log 2>&1
    rc=$?
    note "sweep --results $target -> exit status $rc: $(grep -m1 -i error sweep.log)"
    [ "$rc" -eq 2 ] || [ "$rc" -eq 1 ] || fail "sweep --results $target: exit status $rc, expected 2 or 1"
    grep -q -- "$target" sweep.log || fail "sweep --results $target: the message does not name the path"
    "$BIN" run --samples 16 --T 5 --out "$target/out" >run.log 2>&1
    rc=$?
    note "run --out $target/out -> exit status $rc: $(grep -m1 -i error run.log)"
    [ "$rc" -eq 2 ] || [ "$rc" -eq 1 ] || fail "run --out $target/out: exit status $rc, expected 2 or 1"
    grep -q -- "$target" run.log || fail "run --out $target/out: the message does not name the path"
  done
  [ ! -s a_file ] || fail "a_file was written to"
  leftovers=$(find . -mindepth 1 ! -name '*.log' ! -name faults.json ! -name a_file)
  [ -z "$leftovers" ] || fail "something was written: $leftovers"
  ;;

full_disk)
  # A tiny tmpfs as the results folder (needs root and a container that allows mount).
  write_sweep faults.json faults 16
  mkdir small
  mount -t tmpfs -o size=48k tmpfs small 2>mount.err || skip "cannot mount a small tmpfs here: $(cat mount.err)"
  MOUNTED=$WORK/small
  "$BIN" sweep faults.json --results small --no-figures >run1.log 2>&1
  rc=$?
  note "sweep on a 48 KiB file system -> exit status $rc: $(grep -m1 -i 'space' run1.log)"
  [ "$rc" -eq 1 ] || [ "$rc" -eq 2 ] || fail "exit status $rc on a full disk, expected 1 (or 2)"
  grep -qi "no space left" run1.log || fail "the message does not say the disk is full"
  grep -q "small/" run1.log || fail "the message does not name the file"
  kept=$(count_blocks small)
  note "$kept of $BLOCKS_TOTAL blocks written before the disk filled"
  [ "$kept" -lt "$BLOCKS_TOTAL" ] || fail "the file system did not fill: make it smaller"
  check_blocks_parse small
  [ -z "$(find small -name '*.tmp.*')" ] || fail "temporary files left: $(find small -name '*.tmp.*')"
  [ ! -f small/faults/table.csv ] || "$PY" -c "import csv,sys; list(csv.reader(open('small/faults/table.csv')))" ||
    fail "a half-written table"
  ;;

readonly_mid_sweep)
  # The results folder becomes unwritable mid-sweep (a tmpfs remounted read-only: chmod does not
  # stop root): a clear error naming the file, every block written before stays valid, and once the
  # folder is writable again the sweep resumes to the uninterrupted table.
  write_sweep faults.json faults 256
  mkdir disk
  mount -t tmpfs -o size=16m tmpfs disk 2>mount.err || skip "cannot mount a tmpfs here: $(cat mount.err)"
  MOUNTED=$WORK/disk
  "$BIN" sweep faults.json --results disk --no-figures >run1.log 2>&1 &
  pid=$!
  wait_first_block disk "$pid" || fail "the sweep ended before its first block was written"
  mount -o remount,ro "$MOUNTED" || skip "cannot remount the tmpfs read-only"
  wait "$pid"
  rc=$?
  note "folder made read-only mid-sweep -> exit status $rc: $(grep -m1 -i 'read-only' run1.log)"
  [ "$rc" -eq 1 ] || [ "$rc" -eq 2 ] || fail "exit status $rc, expected 1 (or 2)"
  grep -qi "read-only file system" run1.log || fail "the message does not say the folder is read-only"
  grep -q "disk/" run1.log || fail "the message does not name the file"
  kept=$(count_blocks disk)
  [ "$kept" -lt "$BLOCKS_TOTAL" ] || fail "the sweep finished before the remount: make it longer"
  check_blocks_parse disk
  mount -o remount,rw "$MOUNTED" || fail "cannot remount the tmpfs read-write"
  reference_table faults.json
  "$BIN" sweep faults.json --results disk --no-figures >run2.log 2>&1 || fail "resume failed"
  expect_plan run2.log "$kept" $((BLOCKS_TOTAL - kept))
  cmp ref/faults/table.csv disk/faults/table.csv || fail "resumed table differs from the uninterrupted one"
  ;;

many_jobs_flat_memory)
  # Peak RSS of a sweep of many tiny jobs, against one a tenth its size: the growth per job must
  # stay small (the plan and the outputs), and the time reasonable.
  big=${FAULT_MANY_JOBS:-2000}
  small_n=$(( big / 10 ))
  [ -x /usr/bin/time ] || skip "/usr/bin/time is missing (scripts/install_deps.sh installs package time)"
  for n in "$small_n" "$big"; do
    "$PY" - "$n" >many_$n.json <<'EOF'
import json, sys
n = int(sys.argv[1])
print(json.dumps({"name": f"many_{n}", "base": {"coordination": "cacc", "followers": 2, "T": 0.5, "h": 0.01,
                  "D0": [6.25]}, "axes": [{"field": "seed", "values": list(range(1, n + 1))}],
                  "samples": 1}))
EOF
    t0=$(now_ns)
    /usr/bin/time -f '%M' -o rss_$n.txt "$BIN" --log-level warn sweep many_$n.json --results res --no-figures \
      >many_$n.log 2>&1 || fail "the sweep of $n jobs failed"
    wall_ms=$(( ($(now_ns) - t0) / 1000000 ))
    rows=$(( $(wc -l <res/many_$n/table.csv) - 1 ))
    [ "$rows" -eq "$n" ] || fail "table of $n jobs has $rows rows"
    eval "rss_$n=$(tail -1 rss_$n.txt)"
    eval "wall_$n=$wall_ms"
    note "$n jobs: peak RSS $(tail -1 rss_$n.txt) KiB, ${wall_ms} ms wall ($(( wall_ms * 1000 / n )) us/job)"
  done
  eval "r_small=\$rss_$small_n; r_big=\$rss_$big"
  per_job=$(( (r_big - r_small) * 1024 / (big - small_n) ))
  note "memory growth: $per_job bytes per job"
  # Measured (Release, this 2-core box): ~29 KiB per job, all of it the aggregator building
  # summary.json (~2 KB of text per job, ~15x that as a JSON tree, plus its text) and table.csv in
  # memory at the end; the run itself stays flat. The limit catches anything worse (a kept job
  # document, per-sample data).
  [ "$per_job" -le 49152 ] || fail "peak RSS grows by $per_job bytes per job (limit 48 KiB)"
  # A second run reuses everything and must not grow either.
  /usr/bin/time -f '%M' -o rss_again.txt "$BIN" --log-level warn sweep many_$big.json --results res --no-figures \
    >again.log 2>&1 || fail "the rerun failed"
  note "rerun of $big reused jobs: peak RSS $(tail -1 rss_again.txt) KiB"
  [ "$(tail -1 rss_again.txt)" -le $(( r_big * 2 )) ] || fail "the rerun needs twice the memory"
  ;;

signals_every_phase)
  # Issue 21: SIGINT and SIGTERM stop within the bound in every phase: planning a sweep of
  # 100000 jobs, sampling `run` and `sweep` with n = 2^40 (2.2e9 blocks per D0, which took 150 s
  # to plan and 12-17 s to stop), and merging. The bound asserted is PHASE_STOP_LIMIT_S (default
  # 5 s: generous for this loaded 2-core machine; the goal, and what a quiet machine shows, is
  # under 1 s).
  limit_ms=$(( ${PHASE_STOP_LIMIT_S:-5} * 1000 ))
  "$PY" - >many.json <<'EOF'
import json
print(json.dumps({"name": "many", "base": {"coordination": "cacc", "followers": 2, "T": 0.5, "h": 0.01,
                  "D0": [6.25]}, "axes": [{"field": "seed", "values": list(range(1, 100001))}],
                  "samples": 1}))
EOF
  cat >huge.json <<'EOF'
{"name": "huge", "base": {"coordination": "cacc", "followers": 10, "D0": [6.25, 8.25]},
 "samples": 1099511627776, "seed": 1}
EOF
  mkdir -p empty_shard
  stop_within() {  # label signal expected_rc wait_s command...
    local label=$1 sig=$2 want=$3 wait_s=$4
    shift 4
    "$@" >phase.log 2>&1 &
    local pid=$!
    sleep "$wait_s"
    kill -0 "$pid" 2>/dev/null || { wait "$pid"; fail "$label ended (status $?) before the signal"; }
    signal_and_wait "$pid" "$sig"
    local rc=$SIG_RC ms=$SIG_MS
    note "$label: SIG$sig -> exit status $rc after ${ms} ms"
    [ "$rc" -eq "$want" ] || fail "$label: exit status $rc after SIG$sig, expected $want"
    [ "$ms" -le "$limit_ms" ] || fail "$label took ${ms} ms to stop (limit $limit_ms ms)"
    grep -q "interrupted" phase.log || fail "$label: no 'interrupted' in the log"
  }
  for sig in INT TERM; do
    if [ $sig = INT ]; then want=130; else want=143; fi
    stop_within "planning 100000 jobs" $sig $want 0.5 "$BIN" sweep many.json --results res --dry-run
    stop_within "run --samples 2^40" $sig $want 1.5 "$BIN" run --samples 1099511627776 --D0 6.25
    stop_within "sweep of 2^40 samples" $sig $want 1.5 "$BIN" sweep huge.json --results res --no-figures
    stop_within "merge of 100000 jobs" $sig $want 0.5 "$BIN" merge empty_shard --into res/many \
      --sweep many.json --no-figures
  done
  ;;

dry_run_huge)
  # Issue 36: `sweep --dry-run` of a sweep of 2^40 samples per (job, D0) answers a signal within
  # the bound, and when let be, says what is left at once: it took each task of the 2.2e9 per
  # (job, D0) off the work list to count them (about 19 s of CPU each), deaf to signals. 3 jobs x
  # 11 D0 values: about 10 minutes of CPU before.
  cat >huge.json <<'EOF2'
{"name": "huge", "base": {"coordination": "cacc", "followers": 4, "T": 5, "h": 0.01},
 "axes": [{"field": "d", "values": [4, 6, 8]}], "samples": 1099511627776, "seed": 1}
EOF2
  for sig in INT TERM; do
    if [ $sig = INT ]; then want=130; else want=143; fi
    "$BIN" sweep huge.json --results res --dry-run >dry.log 2>&1 &
    pid=$!
    sleep 0.5
    signal_and_wait "$pid" $sig
    note "dry run of 2^40 x 33 points: SIG$sig after 0.5 s -> exit status $SIG_RC after ${SIG_MS} ms"
    # Done before the signal (0) is a right answer too; anything else must be the signal's.
    [ "$SIG_RC" -eq "$want" ] || [ "$SIG_RC" -eq 0 ] || fail "exit status $SIG_RC after SIG$sig, expected $want or 0"
    [ "$SIG_MS" -le $(( STOP_LIMIT_S * 1000 )) ] || fail "took ${SIG_MS} ms to stop after SIG$sig (limit ${STOP_LIMIT_S} s)"
  done
  # Let be, it answers: every block still to compute, counted without listing them.
  "$BIN" sweep huge.json --results res --dry-run >dry.log 2>&1 &
  pid=$!
  for _ in $(seq 1 $(( STOP_LIMIT_S * 50 ))); do kill -0 "$pid" 2>/dev/null || break; sleep 0.02; done
  if kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid"; fail "the dry run took over ${STOP_LIMIT_S} s"; fi
  wait "$pid" || fail "the dry run failed: $(tail -3 dry.log)"
  # 33 points x 2^40 samples = 36283883716608, in 33 x 2199023256 blocks.
  grep -q "72567767448 to compute, 0 to extend: 36283883716608 samples left" dry.log ||
    fail "the dry run does not count 33 x 2^40 samples left: $(grep 'after the cache' dry.log)"
  ;;

sigint_figures)
  signal_during_figures INT 130
  ;;

huge_platoon)
  # Issue 21: N = 100000 died with a bare std::bad_alloc (the early-exit bound's dense 3N x 3N
  # matrix: 2.6 GB at N = 6000). Now it runs in memory linear in N, with the numbers it has
  # without the bound (tests/kernel/horizon_test.cpp proves that sample by sample).
  [ -x /usr/bin/time ] || skip "/usr/bin/time is missing"
  for n in 6000 100000; do
    /usr/bin/time -f '%M' -o rss_$n.txt "$BIN" run --followers $n --T 1 --samples 1 --D0 6.25 \
      --threads 1 >huge_$n.log 2>&1 || fail "run --followers $n failed: $(tail -3 huge_$n.log)"
    rss=$(tail -1 rss_$n.txt)
    note "followers $n: peak RSS $rss KiB"
    # Dense it was 9 N^2 doubles (2.6 GB at 6000, 720 GB at 100000).
    [ "$rss" -le $(( 200000 + n * 20 )) ] || fail "followers $n: peak RSS $rss KiB (limit $(( 200000 + n * 20 )))"
  done
  ;;

out_of_memory)
  # Memory that runs out is named, not a bare std::bad_alloc: an address-space limit far below
  # what a platoon of 100000 followers needs. Under AddressSanitizer (its shadow reserves far
  # more address space than any such limit) the binary could not start: skipped there.
  if ldd "$BIN" 2>/dev/null | grep -q libasan; then skip "an ASan build cannot run under ulimit -v"; fi
  ( ulimit -v 150000; "$BIN" run --followers 100000 --T 5 --samples 100000 --D0 6.25 --threads 1 \
      >oom.log 2>&1 )
  rc=$?
  note "under ulimit -v 150000: exit status $rc: $(tail -1 oom.log)"
  [ "$rc" -eq 1 ] || fail "exit status $rc, expected 1"
  grep -q "out of memory" oom.log || fail "the message does not say that memory ran out"
  ! grep -q "\] std::bad_alloc" oom.log || fail "a bare std::bad_alloc"
  ;;

mpi_signals_and_errors)
  # Under mpirun every rank reads the same input and finds the same error: printed once. A signal
  # to mpirun stops every rank cleanly within the bound; mpirun's own status is 1 whatever the
  # ranks return (Open MPI), which docs/CLUSTER.md explains: the log says "interrupted".
  MPIRUN=${MPIRUN:-$(command -v mpirun)}
  [ -n "$MPIRUN" ] || skip "no mpirun"
  mpi_flags=(--allow-run-as-root --oversubscribe --bind-to none)
  cat >bad.json <<'EOF'
{"name": "bad", "base": {"d": -1}, "samples": 1}
EOF
  "$MPIRUN" "${mpi_flags[@]}" -np 3 "$BIN" sweep bad.json --results res --no-figures >bad.log 2>&1
  rc=$?
  n=$(grep -c "d = -1 is not allowed" bad.log)
  note "validation error under mpirun -np 3: printed $n time(s), mpirun status $rc"
  [ "$rc" -eq 2 ] || fail "mpirun status $rc for a bad sweep, expected 2 (the ranks' status)"
  [ "$n" -eq 1 ] || fail "the validation error was printed $n times: $(cat bad.log)"
  cat >huge.json <<'EOF'
{"name": "huge", "base": {"coordination": "cacc", "followers": 10, "D0": [6.25, 8.25]},
 "samples": 1099511627776, "seed": 1}
EOF
  for sig in INT TERM; do
    # mpirun itself in the background (not a function: $! would be a subshell's).
    "$MPIRUN" "${mpi_flags[@]}" -np 2 "$BIN" sweep huge.json --results res --no-figures \
      >mpi_$sig.log 2>&1 &
    pid=$!
    sleep 4
    kill -0 "$pid" 2>/dev/null || { wait "$pid"; fail "mpirun ended (status $?) before the signal"; }
    signal_and_wait "$pid" "$sig"
    rc=$SIG_RC ms=$SIG_MS
    stopped=$(grep -c "interrupted: stopped cleanly" mpi_$sig.log)
    note "mpirun -np 2, SIG$sig: status $rc after ${ms} ms, $stopped rank(s) stopped cleanly"
    [ "$rc" -ne 0 ] || fail "mpirun exit status 0 after SIG$sig"
    [ "$stopped" -ge 1 ] || fail "no rank said it was interrupted"
    [ "$ms" -le 5000 ] || fail "mpirun took ${ms} ms to stop (limit 5000 ms)"
  done
  ;;
*)
  echo "fault_tests.sh: unknown case '$CASE'" >&2
  exit 2
  ;;

esac
note "ok"
exit 0
