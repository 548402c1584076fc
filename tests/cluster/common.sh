# Shared by the cluster tests (sourced after T, HERE, START and DEADLINE are set): failing,
# skipping, bounded waits and the final sweep of the processes the test marked with
# CUSPIDAL_CLUSTER_TEST.
skip() { echo "SKIP: $*"; exit 77; }
elapsed() { echo $(( $(date +%s) - START )); }
fail() { echo "FAIL ($(elapsed) s): $*" >&2; exit 1; }
# wait_for SECONDS WHAT COMMAND...: poll COMMAND every 0.2 s, fail naming WHAT after SECONDS
# (and never after DEADLINE).
wait_for() {
  local limit=$1 what=$2; shift 2
  local end=$(( $(date +%s) + limit ))
  [ "$end" -le "$DEADLINE" ] || end=$DEADLINE
  until "$@"; do
    [ "$(date +%s)" -lt "$end" ] || fail "timed out after $limit s waiting for $what"
    sleep 0.2
  done
}
# Kills every process still marked with this test's folder, waits up to 10 s for them to go,
# and returns 1 (saying which) when some are left.
kill_marked() {
  python3 "$HERE/kill_marked.py" "$T" KILL > /dev/null || true
  for _ in $(seq 1 40); do
    [ -z "$(python3 "$HERE/kill_marked.py" "$T" --list)" ] && break
    sleep 0.25
  done
  local left
  left=$(python3 "$HERE/kill_marked.py" "$T" --list)
  [ -z "$left" ] || { echo "FAIL: processes left running: $left" >&2; return 1; }
}
