#!/usr/bin/env bash
# The Slurm job-array recipe of docs/batch.md, run for real on a one-node Slurm started here from
# the Debian packages (slurmctld, slurmd, munge): a private munged and slurm.conf in a temporary
# folder, the daemons in the foreground, no systemd, no cgroups. scripts/cluster/cusps.sbatch and
# cusps-merge.sbatch are submitted unchanged, as the docs show (4 shards, 1 CPU each), and:
#  * task 2 is cancelled mid-run with scancel, then requeued (scontrol requeue);
#  * task 3 is requeued while it runs (what a pre-emption with PreemptMode=REQUEUE does);
#  * task 4 hits its time limit (lowered to Slurm's minimum, 1 minute; its processes are
#    SIGSTOPped meanwhile so that the shard outlasts the limit without burning CPU): it ends
#    TIMEOUT and is not requeued by --requeue; the merge job then finds shard 4 unfinished and
#    fails naming it; task 4 is requeued with its limit restored and the merge submitted again.
# The second merge's all.jsonl must equal an unsharded `cuspidal batch` of the same input line by
# line, time_ms apart. About 2 minutes, most of it waiting for the time limit.
# Skips (status 77) when not root or when the packages are missing. Every daemon and job process
# is stopped and the folder removed on every exit path (CUSPIDAL_CLUSTER_KEEP=DIR keeps the logs).
# Usage: slurm_array.sh BIN SRC_DIR
set -euo pipefail
BIN=$(readlink -f "$1")
SRC=$(cd "$2" && pwd)
HERE=$SRC/tests/cluster
# shellcheck source=tests/cluster/common.sh
source "$HERE/common.sh"
python3 "$HERE/docs_match.py" "$SRC" cusps.sbatch cusps-merge.sbatch || { echo "FAIL: docs/batch.md and scripts/cluster/ differ" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "not root (the one-node Slurm runs its daemons as root)"
# The recipe runs batch under --memory-limit 4000 (an address-space limit), which cannot hold
# AddressSanitizer's shadow memory: under the sanitizer build every slice would be an error.
[ -z "${CUSPIDAL_SANITIZED:-}" ] || skip "the recipe's --memory-limit and AddressSanitizer do not go together"
export PATH="/usr/sbin:/sbin:$PATH"
for c in slurmctld slurmd munged sbatch squeue scontrol scancel sinfo python3; do
  command -v "$c" > /dev/null || skip "$c missing (Debian 12: slurmctld slurmd slurm-client munge)"
done

T=$(mktemp -d /tmp/cuspidal-slurm.XXXXXX)
chmod 755 "$T"
export CUSPIDAL_CLUSTER_TEST=$T     # marks the daemons and every job process for the clean-up
export SLURM_CONF=$T/etc/slurm.conf
START=$(date +%s)
DEADLINE=$(( START + 250 ))   # every wait ends by then (ctest's TIMEOUT is 300 s)
DAEMONS=()

dump_logs() {
  for f in "$T"/log/*.log "$T"/run/logs/*.log; do
    [ -f "$f" ] || continue
    echo "---- ${f#$T/} (last 25 lines)" >&2
    tail -n 25 "$f" >&2
  done
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  [ $rc -eq 0 ] || [ $rc -eq 77 ] || dump_logs
  if [ ${#DAEMONS[@]} -gt 0 ]; then
    # jobs first (slurmstepd outlives slurmd), then the daemons, newest first, then anything left
    timeout 10 scancel --quiet --user=root > /dev/null 2>&1 || true
    for _ in $(seq 1 40); do
      [ -z "$(timeout 5 squeue -h -o %i 2> /dev/null || true)" ] && break
      sleep 0.25
    done
    local i pid
    for (( i=${#DAEMONS[@]}-1; i>=0; i-- )); do
      pid=${DAEMONS[i]}
      kill -TERM "$pid" 2> /dev/null || true
      for _ in $(seq 1 40); do kill -0 "$pid" 2> /dev/null || break; sleep 0.25; done
      kill -KILL "$pid" 2> /dev/null || true
      wait "$pid" 2> /dev/null || true
    done
    kill_marked || rc=1
  fi
  if [ -n "${CUSPIDAL_CLUSTER_KEEP:-}" ]; then  # a folder to keep the logs in, for debugging
    mkdir -p "$CUSPIDAL_CLUSTER_KEEP" && cp -r "$T/log" "$T/run/logs" "$T/etc" "$CUSPIDAL_CLUSTER_KEEP"/ 2> /dev/null || true
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

# ---- a one-node cluster in $T
mkdir -p "$T"/{etc,munge,state,spool,log,run}
chmod 700 "$T/state" "$T/spool"
head -c 1024 /dev/urandom > "$T/munge/munge.key"
chmod 400 "$T/munge/munge.key"
munged --foreground --force --socket="$T/munge/socket" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" --seed-file="$T/munge/seed" \
  > "$T/log/munged.out.log" 2>&1 &
DAEMONS+=($!)
wait_for 10 "munged's socket" test -S "$T/munge/socket"

# two free TCP ports (bound once to check, then released)
read -r P1 P2 < <(python3 - <<'PY'
import random, socket
ports = []
while len(ports) < 2:
    p = random.randint(20000, 32000)
    s = socket.socket()
    try:
        s.bind(("0.0.0.0", p)); ports.append(p)
    except OSError:
        pass
    finally:
        s.close()
print(*ports)
PY
)
HOST=$(hostname -s)
CPUS=$(nproc)
cat > "$SLURM_CONF" <<EOF
# one-node test cluster of tests/cluster/slurm_array.sh: no systemd, no cgroups, no accounting
ClusterName=cuspidaltest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$P1
SlurmdPort=$P2
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again (default 120 s)
AuthInfo=socket=$T/munge/socket,cred_expire=10
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/state/slurmctld.pid
SlurmdPidFile=$T/spool/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
PlugStackConfig=$T/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
# a requeued job becomes eligible cred_expire s later, then waits for the main scheduling loop
# (default every 60 s): test all pending jobs every 2 s
SchedulerParameters=sched_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
KillWait=5
MailProg=/bin/true
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
: > "$T/etc/plugstack.conf"
slurmctld -D -f "$SLURM_CONF" > "$T/log/slurmctld.out.log" 2>&1 &
DAEMONS+=($!)
slurmd -D -f "$SLURM_CONF" > "$T/log/slurmd.out.log" 2>&1 &
DAEMONS+=($!)
node_idle() { [ "$(sinfo -h -n "$HOST" -o %T 2> /dev/null)" = idle ]; }
wait_for 30 "the node to be idle" node_idle
echo "cluster up ($(elapsed) s): node $HOST, $CPUS CPUs, ports $P1 $P2"

# ---- the input: 4 shards; shards 2, 3, 4 (input lines 2, 3, 4, 6, ...) are the long ones
cd "$T/run"
export PATH="$(dirname "$BIN"):$PATH"   # the recipe calls `cuspidal`
python3 - "$BIN" <<'PY'
import subprocess, sys
bin = sys.argv[1]
def gen(seed, l1):
    return subprocess.run([bin, "generate", "--count", "10", "--seed", str(seed), "--L1", l1],
                          check=True, capture_output=True, text=True).stdout.splitlines()
short, long2, long3, long4 = (gen(11, "10..25:4"), gen(12, "10..25:12"), gen(13, "11..24:12"),
                              gen(14, "10.5..24.5:12"))
with open("designs.jsonl", "w") as f:
    for i in range(10):
        f.write("\n".join([short[i], long2[i], long3[i], long4[i]]) + "\n")
PY
EXPECTED=$(( 10 * 4 + 3 * 10 * 12 ))
shard_lines() { [ -f "out/shard-$1.jsonl" ] && wc -l < "out/shard-$1.jsonl" || echo 0; }
state() { scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
running_with_lines() { [ "$(state "$1")" = RUNNING ] && [ "$(shard_lines "$2")" -ge "$3" ]; }
# the cuspidal processes (batch parent, workers) of shard K of this test; shell builtins only
# (fast, and procps need not be installed)
shard_pids() {
  local d c cmd
  for d in /proc/[0-9]*; do
    { read -r c < "$d/comm"; } 2> /dev/null || continue
    [ "$c" = cuspidal ] || continue
    [ "$(readlink "$d/cwd" 2> /dev/null)" = "$T/run" ] || continue
    { mapfile -d '' cmd < "$d/cmdline"; } 2> /dev/null || continue
    [[ " ${cmd[*]} " == *" --output out/shard-$1.jsonl "* ]] && echo "${d#/proc/}"
  done
  return 0
}
state_is() { local s; s=$(state "$1"); for w in "${@:2}"; do [ "$s" = "$w" ] && return 0; done; return 1; }

# ---- the documented submission (docs/batch.md, "Slurm job array"), with the test's sizes
mkdir -p logs out
export SHARDS=4 INPUT=designs.jsonl
jid=$(sbatch --parsable --array=1-$SHARDS --cpus-per-task=1 "$SRC/scripts/cluster/cusps.sbatch")
mid=$(sbatch --parsable --dependency=afterany:"$jid" "$SRC/scripts/cluster/cusps-merge.sbatch")
echo "submitted ($(elapsed) s): array $jid, merge $mid"
scontrol update JobId="${jid}_4" TimeLimit=1   # minutes: Slurm's smallest limit

# The three faults, each as soon as its task runs and has written some lines (the order in which
# the tasks get a CPU varies):
#  2: scancel mid-run, then scontrol requeue;
#  3: scontrol requeue while it runs (what a pre-emption with PreemptMode=REQUEUE does);
#  4: SIGSTOP, so that it overruns its 1-minute limit; Slurm then sends SIGCONT, SIGTERM (the
#     batch syncs and stops) and SIGKILL after KillWait.
f2= f3= f4=
end=$(( $(date +%s) + 90 ))
until [ -n "$f2" ] && [ -n "$f3" ] && [ -n "$f4" ]; do
  [ "$(date +%s)" -lt "$end" ] || fail "timed out waiting for tasks 2, 3, 4 to run (done: ${f2:+2 }${f3:+3 }${f4:+4})"
  if [ -z "$f4" ] && running_with_lines "${jid}_4" 4 4; then
    shard4=$(shard_pids 4)
    [ -n "$shard4" ] || fail "no cuspidal process of task 4"
    # shellcheck disable=SC2086
    kill -STOP $shard4 || fail "task 4 ended before it could be stopped (pids $shard4)"
    n4=$(shard_lines 4)
    [ "$n4" -lt 120 ] || fail "task 4 finished before it was stopped"
    echo "task 4 stopped at $n4 of 120 lines, left to its time limit ($(elapsed) s)"
    f4=1
  fi
  if [ -z "$f2" ] && running_with_lines "${jid}_2" 2 8; then
    scancel "${jid}_2"
    wait_for 30 "task ${jid}_2 cancelled" state_is "${jid}_2" CANCELLED
    n2=$(shard_lines 2)
    [ "$n2" -lt 120 ] || fail "task 2 finished before the cancel ($n2 lines): make its shard longer"
    [ ! -e out/shard-2.done ] || fail "a cancelled task marked its shard done"
    scontrol requeue "${jid}_2"
    echo "task 2 cancelled with $n2 of 120 lines, requeued ($(elapsed) s)"
    f2=1
  fi
  if [ -z "$f3" ] && running_with_lines "${jid}_3" 3 8; then
    scontrol requeue "${jid}_3"
    wait_for 30 "task ${jid}_3 back in the queue" state_is "${jid}_3" PENDING REQUEUED
    n3=$(shard_lines 3)
    [ "$n3" -lt 120 ] || fail "task 3 finished before the requeue ($n3 lines)"
    echo "task 3 requeued while running, $n3 of 120 lines ($(elapsed) s)"
    f3=1
  fi
  sleep 0.2
done

# the unsharded reference meanwhile, on the CPU that the stopped task 4 holds and leaves idle
"$BIN" batch --input designs.jsonl --output ref.jsonl --threads 1 --quiet &
REF_PID=$!
tasks_done() { for k in "$@"; do state_is "${jid}_$k" COMPLETED || return 1; done; }
wait_for 120 "tasks 1-3 to complete" tasks_done 1 2 3
wait_for 150 "task ${jid}_4 to reach its time limit" state_is "${jid}_4" TIMEOUT
n4=$(shard_lines 4)
[ "$n4" -lt 120 ] || fail "task 4 finished before its time limit"
grep -q "DUE TO TIME LIMIT" logs/cusps-4.log || fail "task 4: no time-limit message in logs/cusps-4.log"
echo "task 4 timed out with $n4 of 120 lines ($(elapsed) s)"
# afterany: the merge job runs now, finds shard 4 unfinished and says so
wait_for 60 "the merge job $mid to end" state_is "$mid" COMPLETED FAILED CANCELLED TIMEOUT
[ "$(state "$mid")" = FAILED ] || fail "merge job $mid: $(state "$mid"), expected FAILED (shard 4 unfinished)"
grep -q "shards not finished: 4 (of 4)" logs/cusps-merge.log || fail "the merge did not name shard 4"
[ ! -e all.jsonl ] || fail "a merge was written with a shard unfinished"
# the documented recovery: requeue the task (with its limit back), submit the merge again
scontrol requeue "${jid}_4"
scontrol update JobId="${jid}_4" TimeLimit=04:00:00
mid=$(sbatch --parsable --dependency=afterany:"$jid" "$SRC/scripts/cluster/cusps-merge.sbatch")
echo "task 4 requeued, merge $mid submitted again ($(elapsed) s)"
wait_for 90 "task ${jid}_4 to complete" tasks_done 4
wait_for 60 "the merge job $mid to end" state_is "$mid" COMPLETED FAILED CANCELLED TIMEOUT
[ "$(state "$mid")" = COMPLETED ] || fail "merge job $mid: $(state "$mid")"
echo "array and merge done ($(elapsed) s)"

# the logs: the requeued tasks ran twice and the second run resumed; one worker per 1-CPU task
for k in 2 3 4; do
  [ "$(grep -c '^cusps.sbatch: shard' "logs/cusps-$k.log")" -eq 2 ] || fail "task $k: not two runs in logs/cusps-$k.log"
  grep -Eq "slices +[0-9]+ \([1-9][0-9]* already in the output" "logs/cusps-$k.log" \
    || fail "task $k: the second run did not resume (logs/cusps-$k.log)"
done
grep -q "INTERRUPTED" logs/cusps-2.log || fail "task 2: no INTERRUPTED summary after scancel"
grep -q "INTERRUPTED" logs/cusps-4.log || fail "task 4: no INTERRUPTED summary at its time limit"
grep -q ", 1 workers)" logs/cusps-1.log || fail "task 1: --threads did not follow the 1-CPU allocation"
for k in 1 2 3 4; do [ -e "out/shard-$k.done" ] || fail "shard $k not marked done"; done

# ---- the merged file equals an unsharded run of the same input
wait "$REF_PID" || fail "the unsharded reference run failed"
"$BIN" merge --output ref-sorted.jsonl ref.jsonl --quiet
python3 "$HERE/same_lines.py" all.jsonl ref-sorted.jsonl "$EXPECTED" || fail "merged shards differ from the unsharded run"
grep -h "throughput" logs/cusps-*.log | sed 's/^/  /'
echo "slurm_array: all checks passed ($(elapsed) s)"
