#!/usr/bin/env bash
# The GNU parallel recipe of docs/batch.md, run for real: scripts/cluster/cusps-parallel.sh
# unchanged (4 shards, 2 at a time, 1 worker each); one shard's `cuspidal batch` is SIGKILLed
# mid-run, so parallel reports a failed job and the script writes no merge; the same line run
# again resumes every shard (the finished ones compute nothing) and merges, and all.jsonl must
# equal an unsharded `cuspidal batch` of the same input line by line, time_ms apart.
# Skips (status 77) when GNU parallel is missing. Leaves no process and no file behind.
# Usage: parallel_shards.sh BIN SRC_DIR
set -euo pipefail
BIN=$(readlink -f "$1")
SRC=$(cd "$2" && pwd)
HERE=$SRC/tests/cluster
# shellcheck source=tests/cluster/common.sh
source "$HERE/common.sh"
python3 "$HERE/docs_match.py" "$SRC" cusps-parallel.sh || { echo "FAIL: docs/batch.md and scripts/cluster/ differ" >&2; exit 1; }
command -v parallel > /dev/null || skip "GNU parallel missing (Debian 12: parallel)"
parallel --version 2> /dev/null | grep -q "GNU parallel" || skip "parallel is not GNU parallel (moreutils?)"

T=$(mktemp -d /tmp/cuspidal-parallel.XXXXXX)
export CUSPIDAL_CLUSTER_TEST=$T     # marks every process of the recipe for the clean-up
export PARALLEL_HOME=$T/parallel-home TMPDIR=$T/tmp   # parallel's own files stay in $T
mkdir -p "$PARALLEL_HOME" "$TMPDIR" "$T/run"
START=$(date +%s)
DEADLINE=$(( START + 180 ))
RECIPE_PID=
cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  if [ -n "$RECIPE_PID" ]; then kill -TERM "$RECIPE_PID" 2> /dev/null || true; fi
  python3 "$HERE/kill_marked.py" "$T" KILL > /dev/null || true
  [ -z "$RECIPE_PID" ] || wait "$RECIPE_PID" 2> /dev/null || true
  kill_marked || rc=1
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

# ---- the input: 4 shards, shard 2 (input lines 2, 6, 10, ...) the long one
cd "$T/run"
export PATH="$(dirname "$BIN"):$PATH"   # the recipe calls `cuspidal`
python3 - "$BIN" <<'PY'
import subprocess, sys
bin = sys.argv[1]
def gen(seed, l1):
    return subprocess.run([bin, "generate", "--count", "10", "--seed", str(seed), "--L1", l1],
                          check=True, capture_output=True, text=True).stdout.splitlines()
short, long2 = gen(21, "10..25:4"), gen(22, "10..25:12")
with open("designs.jsonl", "w") as f:
    for i in range(10):
        f.write("\n".join([short[i], long2[i], short[(i + 3) % 10], short[(i + 7) % 10]]) + "\n")
PY
EXPECTED=$(( 10 * 4 * 3 + 10 * 12 ))
shard_lines() { [ -f "out/shard-$1.jsonl" ] && wc -l < "out/shard-$1.jsonl" || echo 0; }
# the pid of shard 2's `cuspidal batch` parent (its workers are its children, same command line)
shard2_pid() {
  local p pp
  for p in $(pgrep -f -- "--output out/shard-2.jsonl" || true); do
    [ "$(cat "/proc/$p/comm" 2> /dev/null)" = cuspidal ] || continue
    [ "$(readlink "/proc/$p/cwd" 2> /dev/null)" = "$T/run" ] || continue
    pp=$(awk '{print $4}' "/proc/$p/stat" 2> /dev/null) || continue
    [ "$(cat "/proc/$pp/comm" 2> /dev/null)" = cuspidal ] && continue
    echo "$p"; return 0
  done
  return 1
}
shard2_running() { [ "$(shard_lines 2)" -ge 8 ] && shard2_pid > /dev/null; }

# ---- the documented line (docs/batch.md, "GNU parallel"), with the test's sizes
export SHARDS=4 JOBS=2 THREADS=1 INPUT=designs.jsonl
bash "$SRC/scripts/cluster/cusps-parallel.sh" > run1.log 2>&1 &
RECIPE_PID=$!
wait_for 90 "shard 2 running with output" shard2_running
pid=$(shard2_pid)
kill -KILL "$pid"
n2=$(shard_lines 2)
set +e; wait "$RECIPE_PID"; rc1=$?; set -e
RECIPE_PID=
echo "shard 2 (pid $pid) SIGKILLed with $n2 of 120 lines; the recipe exited $rc1 ($(elapsed) s)"
[ "$rc1" -ne 0 ] || fail "the recipe succeeded although a shard was killed"
[ "$n2" -lt 120 ] || fail "shard 2 finished before the kill: make it longer"
[ ! -e all.jsonl ] || fail "a merge was written after a failed shard"
awk 'NR > 1 && ($7 != 0 || $8 != 0) {bad++} END {exit bad == 1 ? 0 : 1}' out/parallel.log \
  || { cat out/parallel.log >&2; fail "parallel's joblog does not show exactly one failed shard"; }
for k in 1 3 4; do [ "$(shard_lines "$k")" -eq 40 ] || fail "shard $k: $(shard_lines "$k") lines, expected 40"; done
sums=$(md5sum out/shard-1.jsonl out/shard-3.jsonl out/shard-4.jsonl)

# ---- the same line again: resumes, finishes shard 2, merges
timeout $(( DEADLINE - $(date +%s) )) bash "$SRC/scripts/cluster/cusps-parallel.sh" > run2.log 2>&1 \
  || { cat run2.log >&2; fail "the rerun of the recipe failed"; }
echo "rerun done ($(elapsed) s)"
[ "$sums" = "$(md5sum out/shard-1.jsonl out/shard-3.jsonl out/shard-4.jsonl)" ] \
  || fail "the rerun changed a finished shard"
[ "$(shard_lines 2)" -eq 120 ] || fail "shard 2: $(shard_lines 2) lines after the rerun, expected 120"

"$BIN" batch --input designs.jsonl --output ref.jsonl --threads 2 --quiet
"$BIN" merge --output ref-sorted.jsonl ref.jsonl --quiet
python3 "$HERE/same_lines.py" all.jsonl ref-sorted.jsonl "$EXPECTED" || fail "merged shards differ from the unsharded run"
echo "parallel_shards: all checks passed ($(elapsed) s)"
