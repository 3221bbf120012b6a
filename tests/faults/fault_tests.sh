#!/usr/bin/env bash
# Fault tests (issue 4) with real signals and real files, driving the built `platoon` binary.
# Usage: fault_tests.sh PLATOON_BINARY CASE
# Cases: kill9_resume sigint sigterm sigint_in_job truncated_job unwritable_output full_disk
#        readonly_mid_sweep many_jobs_flat_memory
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
write_sweep() {  # file name samples
  cat >"$1" <<EOF
{"name": "$2", "base": {"coordination": "cacc", "followers": 8, "T": 20, "h": 0.01, "D0": [6.25, 8.25]},
 "axes": [{"field": "d", "values": [2, 3, 4, 5, 6]}, {"field": "r", "values": [1, 2, 3]},
          {"field": "seed", "values": [1, 2]}],
 "samples": $3, "seed": 1}
EOF
}
JOBS_TOTAL=30

count_jobs() { find "$1" -maxdepth 1 -name '*.json' ! -name '.*' 2>/dev/null | wc -l; }

# Waits (up to 120 s) until the folder holds at least one finished job file.
wait_first_job() {  # jobs_dir pid
  local i
  for i in $(seq 1 6000); do
    [ "$(count_jobs "$1")" -ge 1 ] && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.02
  done
  return 1
}

# Every job file parses, is a result document and carries its own id; no temporary file is left.
check_job_files_valid() {  # jobs_dir
  "$PY" - "$1" <<'EOF' || fail "a job file in $1 is not a valid result"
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
EOF
}

# Runs the sweep uninterrupted into ref/ (the table every interrupted run must end with).
reference_table() {  # sweep_file
  "$BIN" --log-level warn sweep "$1" --results ref --no-figures >ref.log 2>&1 || fail "reference sweep failed"
  [ -f ref/"$(basename "$1" .json)"/table.csv ] || fail "reference sweep wrote no table"
}

# Starts a sweep in the background, waits for its first job, sends a signal; checks promptness
# and the exit status. Sets STOPPED_PID_RC.
signal_mid_sweep() {  # sweep_file results signal expected_rc
  local name
  name=$(basename "$1" .json)
  "$BIN" sweep "$1" --results "$2" --no-figures >run1.log 2>&1 &
  local pid=$!
  wait_first_job "$2/$name/jobs" "$pid" || { wait "$pid"; fail "the sweep ended (status $?) before its first job was written"; }
  local t0 t1 rc
  t0=$(now_ns)
  kill -s "$3" "$pid"
  wait "$pid"
  rc=$?
  t1=$(now_ns)
  local ms=$(( (t1 - t0) / 1000000 ))
  note "SIG$3 -> exit status $rc after ${ms} ms; $(count_jobs "$2/$name/jobs") of $JOBS_TOTAL jobs kept"
  [ "$rc" -eq "$4" ] || fail "exit status $rc after SIG$3, expected $4"
  [ "$ms" -le $(( STOP_LIMIT_S * 1000 )) ] || fail "took ${ms} ms to stop after SIG$3 (limit ${STOP_LIMIT_S} s)"
}

case "$CASE" in

kill9_resume)
  write_sweep faults.json faults 256
  reference_table faults.json
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 &
  pid=$!
  wait_first_job res/faults/jobs "$pid" || fail "the sweep ended before its first job was written"
  kill -KILL "$pid"
  { wait "$pid"; } 2>/dev/null  # no "Killed" line from the shell
  rc=$?
  [ "$rc" -eq 137 ] || fail "exit status $rc after SIGKILL, expected 137"
  # A job is finished once it is in the cache; the kill may land before it is published into
  # jobs/, so the cache is what a resume reuses.
  kept=$(count_jobs res/.cache/jobs)
  published=$(count_jobs res/faults/jobs)
  note "killed with $kept of $JOBS_TOTAL jobs written ($published published)"
  [ "$published" -le "$kept" ] || fail "$published jobs published but only $kept in the cache"
  [ "$kept" -lt "$JOBS_TOTAL" ] || fail "the sweep finished before the kill: make it longer"
  [ ! -f res/faults/table.csv ] || fail "a table was written by the killed run"
  # What the kill left may include temporary files; every finished job file must be whole.
  find res -name '*.tmp.*' -o -name '.*.link-*' | sed 's/^/  left over: /'
  "$PY" -c "import json,glob,sys; [json.load(open(p)) for p in glob.glob('res/faults/jobs/*.json')]" ||
    fail "a job file written before the kill does not parse"
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "resume failed"
  grep -q "$kept already done" run2.log || fail "resume did not reuse the $kept finished jobs"
  cmp ref/faults/table.csv res/faults/table.csv || fail "resumed table differs from the uninterrupted one"
  check_job_files_valid res/faults/jobs
  ;;

sigint | sigterm)
  if [ "$CASE" = sigint ]; then sig=INT rc_expected=130; else sig=TERM rc_expected=143; fi
  write_sweep faults.json faults 256
  signal_mid_sweep faults.json res "$sig" "$rc_expected"
  kept=$(count_jobs res/faults/jobs)
  [ "$kept" -ge 1 ] || fail "no finished job kept"
  # A signal never stops a job between its cache write and its publication.
  [ "$(count_jobs res/.cache/jobs)" -eq "$kept" ] || fail "the cache and jobs/ disagree after the signal"
  [ "$kept" -lt "$JOBS_TOTAL" ] || fail "the sweep finished before the signal: make it longer"
  check_job_files_valid res/faults/jobs
  [ ! -f res/faults/table.csv ] || fail "an interrupted sweep wrote a table"
  grep -qi "interrupted" run1.log || fail "the log does not say the run was interrupted"
  # The finished jobs are kept: a rerun reuses them and ends with the uninterrupted table.
  reference_table faults.json
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "resume failed"
  grep -q "$kept already done" run2.log || fail "resume did not reuse the $kept finished jobs"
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

truncated_job)
  write_sweep faults.json faults 64
  "$BIN" sweep faults.json --results res --no-figures >run1.log 2>&1 || fail "first run failed"
  cp res/faults/table.csv table_before.csv
  mapfile -t files < <(find res/faults/jobs -name '*.json' | sort)
  # One file cut short, one replaced by garbage, one emptied, one with another job's id.
  truncate -s 200 "${files[0]}"
  printf 'not json at all' >"${files[1]}.new" && mv "${files[1]}.new" "${files[1]}"
  : >"${files[2]}.new" && mv "${files[2]}.new" "${files[2]}"
  sed 's/"job_id": "[0-9a-f]*"/"job_id": "0000000000000000"/' "${files[3]}" >"${files[3]}.new" && mv "${files[3]}.new" "${files[3]}"
  # The cache (hard links of the jobs) must not rescue a damaged file either.
  for f in "${files[@]:0:4}"; do
    cache="res/.cache/jobs/$(basename "$f")"
    [ "$f" -ef "$cache" ] || cp "$f" "$cache"
  done
  "$BIN" sweep faults.json --results res --no-figures >run2.log 2>&1 || fail "rerun failed"
  for f in "${files[@]:0:4}"; do
    grep -q "$(basename "$f").*treated as missing" run2.log || fail "the log does not say $(basename "$f") was treated as missing"
  done
  grep -q "4 to run" run2.log || fail "the rerun did not recompute exactly the 4 damaged jobs"
  grep -q "does not parse" run2.log || fail "the log does not say why (does not parse)"
  cmp table_before.csv res/faults/table.csv || fail "the table after recomputing differs"
  check_job_files_valid res/faults/jobs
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
  kept=$(count_jobs small/faults/jobs)
  note "$kept of $JOBS_TOTAL jobs written before the disk filled"
  [ "$kept" -lt "$JOBS_TOTAL" ] || fail "the file system did not fill: make it smaller"
  check_job_files_valid small/faults/jobs
  [ -z "$(find small -name '*.tmp.*')" ] || fail "temporary files left: $(find small -name '*.tmp.*')"
  [ ! -f small/faults/table.csv ] || "$PY" -c "import csv,sys; list(csv.reader(open('small/faults/table.csv')))" ||
    fail "a half-written table"
  ;;

readonly_mid_sweep)
  # The results folder becomes unwritable mid-sweep (a tmpfs remounted read-only: chmod does not
  # stop root): a clear error naming the file, every job written before stays valid, and once the
  # folder is writable again the sweep resumes to the uninterrupted table.
  write_sweep faults.json faults 256
  mkdir disk
  mount -t tmpfs -o size=16m tmpfs disk 2>mount.err || skip "cannot mount a tmpfs here: $(cat mount.err)"
  MOUNTED=$WORK/disk
  "$BIN" sweep faults.json --results disk --no-figures >run1.log 2>&1 &
  pid=$!
  wait_first_job disk/faults/jobs "$pid" || fail "the sweep ended before its first job was written"
  mount -o remount,ro "$MOUNTED" || skip "cannot remount the tmpfs read-only"
  wait "$pid"
  rc=$?
  note "folder made read-only mid-sweep -> exit status $rc: $(grep -m1 -i 'read-only' run1.log)"
  [ "$rc" -eq 1 ] || [ "$rc" -eq 2 ] || fail "exit status $rc, expected 1 (or 2)"
  grep -qi "read-only file system" run1.log || fail "the message does not say the folder is read-only"
  grep -q "disk/" run1.log || fail "the message does not name the file"
  kept=$(count_jobs disk/faults/jobs)
  [ "$kept" -lt "$JOBS_TOTAL" ] || fail "the sweep finished before the remount: make it longer"
  check_job_files_valid disk/faults/jobs
  mount -o remount,rw "$MOUNTED" || fail "cannot remount the tmpfs read-write"
  reference_table faults.json
  "$BIN" sweep faults.json --results disk --no-figures >run2.log 2>&1 || fail "resume failed"
  grep -q "$kept already done" run2.log || fail "resume did not reuse the $kept finished jobs"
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

*)
  echo "fault_tests.sh: unknown case '$CASE'" >&2
  exit 2
  ;;
esac
note "ok"
exit 0
