#!/usr/bin/env bash
# CI (issue 10): the Slurm scripts of scripts/slurm/ under a real Slurm, a one-node cluster on
# this machine:
#  - munged with a key generated here, slurmctld and slurmd with a slurm.conf generated here
#    (the node as `slurmd -C` sees it), everything (config, key, sockets, state, logs) in one
#    temporary folder: nothing under /etc is read or changed, and no daemon already running is
#    touched;
#  - scripts/slurm/submit_array.sh submits a sweep as a job array of 3 shards plus the merge job
#    that waits for them; the merged table.csv must equal, byte for byte, one plain
#    `platoon sweep` of the same sweep;
#  - scripts/slurm/mpi_sweep.sh as a 2-rank job whose ranks srun starts through PMIx, when this
#    Slurm has the PMIx plugin and platoon was built with MPI; its table must be identical too,
#    and its log must show the sweep distributed over 2 ranks. Where that cannot run here, the
#    script says exactly why and skips that part only.
# Every daemon it started is stopped on exit, failure included. Exit 1 when a table differs or
# a job fails. Run as root, from any folder.
#
# Environment:
#   BUILD          build folder with platoon (build; `make platoon` is run in it, a no-op after
#                  `make test`)
#   SWEEP          the sweep for the job array (sweeps/smoke.json)
#   MPI_SWEEP      the sweep for the MPI job (tests/mpi/mpi_tiny.json: 1200 samples, so 3 blocks
#                  of 500, 500 and 200 per job and D0, 24 in all, shared by the ranks)
#   SLURM_PORTS    slurmctld and slurmd ports ("16817 16818": not Slurm's defaults, so that a
#                  Slurm already on the machine is left alone)
#   JOB_TIMEOUT    seconds to wait for the jobs (600)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
BUILD=${BUILD:-build}
SWEEP=${SWEEP:-sweeps/smoke.json}
MPI_SWEEP=${MPI_SWEEP:-tests/mpi/mpi_tiny.json}
read -r ctld_port slurmd_port <<<"${SLURM_PORTS:-16817 16818}"
JOB_TIMEOUT=${JOB_TIMEOUT:-600}
shards=3

if [ "$(id -u)" -ne 0 ]; then
  echo "ci_slurm.sh: run as root (slurmd runs jobs as their users)" >&2
  exit 2
fi
t0=$(date +%s)
bash scripts/install_deps.sh --with-slurm --with-mpi
make platoon BUILD="$BUILD" >/dev/null
platoon="$root/$BUILD/platoon"
sweep="$root/$SWEEP"
mpi_sweep="$root/$MPI_SWEEP"
name=$(basename "$SWEEP" .json)
mpi_name=$(basename "$MPI_SWEEP" .json)
t1=$(date +%s)

work=$(mktemp -d "${TMPDIR:-/var/tmp}/platoon-ci-slurm.XXXXXX")
chmod 755 "$work"
mkdir -p "$work"/{munge,key,etc,state/ctld,state/d,run,log,jobs}
chmod 711 "$work/munge"  # munged wants its socket folder searchable by all
chmod 700 "$work/key"
pids=()
stop_daemons() {
  local status=$?
  if [ -f "$work/etc/slurm.conf" ] && [ ${#pids[@]} -gt 0 ]; then
    scancel --quiet --user root 2>/dev/null || true
  fi
  # Reverse order: slurmd, slurmctld, munged; then wait for each to be gone.
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null || true
  done
  if [ $status -ne 0 ]; then
    for f in "$work"/log/*; do
      [ -f "$f" ] || continue
      echo "=== $f (last lines)" >&2
      tail -15 "$f" >&2
    done
  fi
  rm -rf "$work"
  exit $status
}
trap stop_daemons EXIT
trap 'exit 130' INT TERM

# munge with a key of its own, on a socket of its own.
dd if=/dev/urandom of="$work/key/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/key/munge.key"
socket="$work/munge/munge.socket"
munged --foreground --key-file="$work/key/munge.key" --socket="$socket" \
  --pid-file="$work/key/munged.pid" --seed-file="$work/key/munged.seed" \
  --log-file="$work/log/munged.log" >"$work/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null || {
  echo "ci_slurm.sh: munge does not work" >&2
  exit 1
}

# slurm.conf: the node as slurmd sees it, one partition, no accounting, no cgroups.
host=$(hostname -s)
node=$(slurmd -C | head -1)  # NodeName=<host> CPUs=... RealMemory=...
cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$node")
mpi_default=none
export SLURM_CONF="$work/etc/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=platoonci
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state/ctld
SlurmdSpoolDir=$work/state/d
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=$mpi_default
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=600
DependencyParameters=kill_invalid_depend
$node
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# PMIx, the interface Debian's Open MPI speaks to srun, as the default MPI type when this Slurm
# has the plugin (a site with Open MPI sets the same).
if srun --mpi=list 2>&1 | grep -w pmix >/dev/null; then
  mpi_default=pmix
  sed -i 's/^MpiDefault=none$/MpiDefault=pmix/' "$SLURM_CONF"
fi
slurmctld -D -i -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
pids+=($!)
idle=""
for _ in $(seq 120); do
  idle=$(sinfo -h -N -o '%T' 2>/dev/null || true)
  [ "$idle" = idle ] && break
  sleep 0.5
done
if [ "$idle" != idle ]; then
  echo "ci_slurm.sh: the node did not become idle (state '$idle')" >&2
  exit 1
fi
t2=$(date +%s)
echo "ci_slurm.sh: one-node cluster up in $((t2 - t1)) s: $(sinfo -h -N -o '%N %c CPUs %T')" >&2

# wait_jobs ID...: until none is pending or running; each must end COMPLETED.
wait_jobs() {
  local deadline=$(($(date +%s) + JOB_TIMEOUT)) id state ok=0
  while [ -n "$(squeue -h -t PD,CF,R,CG,S -j "$(IFS=,; echo "$*")" -o %i 2>/dev/null)" ]; do
    if [ "$(date +%s)" -gt "$deadline" ]; then
      echo "ci_slurm.sh: jobs $* still queued after $JOB_TIMEOUT s:" >&2
      squeue >&2
      return 1
    fi
    sleep 1
  done
  for id in "$@"; do
    while read -r state; do
      if [ "$state" != COMPLETED ]; then
        echo "ci_slurm.sh: job $id ended $state" >&2
        ok=1
      fi
    done < <(scontrol -o show job "$id" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  done
  return $ok
}

status=0
same_table() { # reference candidate label
  if cmp "$1" "$2"; then
    echo "ci_slurm.sh: $3: table.csv identical to one process" >&2
  else
    echo "ci_slurm.sh: $3: table.csv DIFFERS from one process" >&2
    status=1
  fi
}

# The reference: one plain process.
"$platoon" --log-level error sweep "$sweep" --results "$work/one" --no-figures
"$platoon" --log-level error sweep "$mpi_sweep" --results "$work/one" --no-figures

# The job array: 3 shards and the merge, as a user would submit them (from a job folder, so the
# logs land there). The scripts ask for 16 CPUs per task; this node has $cpus.
cd "$work/jobs"
submitted=$(PLATOON="$platoon" RESULTS="$work/array" \
  "$root/scripts/slurm/submit_array.sh" "$sweep" "$shards" --cpus-per-task=1 --time=00:10:00)
echo "ci_slurm.sh: $submitted" >&2
array_id=$(sed -n 's/^array job \([0-9]*\).*/\1/p' <<<"$submitted")
merge_id=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' <<<"$submitted")
if [ -z "$array_id" ] || [ -z "$merge_id" ]; then
  echo "ci_slurm.sh: submit_array.sh printed no job ids" >&2
  exit 1
fi
if wait_jobs "$array_id" "$merge_id"; then
  for i in $(seq 0 $((shards - 1))); do
    # (|| true: without it, a shard folder find cannot read would end the script under pipefail
    # before the tables are compared)
    n=$(find "$work/array/shards/$i/.cache/blocks" -name '*.json' 2>/dev/null | wc -l || true)
    echo "ci_slurm.sh: shard $i/$shards stored $n blocks" >&2
  done
  same_table "$work/one/$name/table.csv" "$work/array/$name/table.csv" "job array ($shards shards + merge)"
else
  status=1
  cat "$work"/jobs/*.log >&2 || true
fi
t3=$(date +%s)

# MPI through srun.
mpi_result="skipped"
why=""
if [ "$mpi_default" != pmix ]; then
  why="this Slurm has no PMIx plugin (srun --mpi=list: $(srun --mpi=list 2>&1 | tr '\n' ' '))"
elif ! ldd "$platoon" | grep libmpi >/dev/null; then  # (no grep -q: pipefail)
  why="$platoon was built without MPI (configure with -DPLATOON_MPI=ON and libopenmpi-dev)"
fi
if [ -z "$why" ]; then
  # 2 ranks of one CPU each on this node; 3 blocks per job and D0, so jobs are split between them.
  if PLATOON="$platoon" RESULTS="$work/mpi" \
     OMPI_MCA_btl_vader_single_copy_mechanism=none \
     sbatch --wait --quiet --nodes=1 --ntasks=2 --ntasks-per-node=2 --cpus-per-task=1 \
       --time=00:10:00 --output="$work/jobs/mpi-%j.log" "$root/scripts/slurm/mpi_sweep.sh" "$mpi_sweep"; then
    if grep -q "over 2 MPI ranks" "$work"/jobs/mpi-*.log; then
      grep -h "over 2 MPI ranks" "$work"/jobs/mpi-*.log | head -1 >&2
      same_table "$work/one/$mpi_name/table.csv" "$work/mpi/$mpi_name/table.csv" "MPI job (srun, 2 ranks)"
      mpi_result="ran with srun --mpi=pmix, 2 ranks"
    else
      echo "ci_slurm.sh: the MPI job did not run distributed:" >&2
      cat "$work"/jobs/mpi-*.log >&2
      status=1
      mpi_result="FAILED (not distributed)"
    fi
  else
    echo "ci_slurm.sh: the MPI job failed:" >&2
    cat "$work"/jobs/mpi-*.log >&2 || true
    status=1
    mpi_result="FAILED"
  fi
else
  echo "ci_slurm.sh: MPI through srun skipped: $why" >&2
fi
t4=$(date +%s)
cd "$root"
echo "ci_slurm.sh: setup $((t1 - t0)) s, cluster $((t2 - t1)) s, job array $((t3 - t2)) s," \
     "MPI $((t4 - t3)) s ($mpi_result), total $((t4 - t0)) s: $([ $status -eq 0 ] && echo ok || echo FAILED)"
exit $status
