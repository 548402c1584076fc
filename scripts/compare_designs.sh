#!/usr/bin/env bash
# Two binaries classify the same seeded designs identically: `design --json` of each of the
# `cuspidal generate --count N --seed S --format csv` designs (its six numbers), timings and
# thread counts removed, must be byte-identical between BASE and NEW (issue 28: a speed change
# leaves every certified answer as it was). Usage:
#   scripts/compare_designs.sh BASE_BIN NEW_BIN [count=20] [seed=28] [threads=2]
# Exit status 0 when every design agrees, 1 otherwise (the first lines of each diff printed).
set -euo pipefail
base="$1"; new="$2"; count="${3:-20}"; seed="${4:-28}"; threads="${5:-2}"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
# Timings and threads say how the run went, not what it found.
strip='del(.. | .timings_ms?) | del(.. | .threads?)'
# The rows without the header line: id,a2,a3x,a3y,d1,d2,d3,L1.
"$new" generate --count "$count" --seed "$seed" --format csv | tail -n +2 > "$scratch/designs.csv"
failed=0; n=0
while IFS=',' read -r -a row; do
  # The six numbers a2,a3x,a3y,d1,d2,d3 of the row (after its id).
  spec="$(IFS=','; echo "${row[*]:1:6}")"
  n=$((n + 1))
  for which in base new; do
    bin="$base"; [[ "$which" == new ]] && bin="$new"
    start=$(date +%s.%N)
    "$bin" design --geometry "$spec" --json --threads "$threads" --no-progress 2> /dev/null \
      | jq -S "$strip" > "$scratch/$n.$which.json" || echo "exit status $?" >> "$scratch/$n.$which.json"
    printf '%s %s %.2f s\n' "$spec" "$which" "$(echo "$(date +%s.%N) - $start" | bc)"
  done
  if ! diff -u "$scratch/$n.base.json" "$scratch/$n.new.json" > "$scratch/$n.diff"; then
    echo "DIFFERENT $spec"; head -30 "$scratch/$n.diff"; failed=1
  fi
done < "$scratch/designs.csv"
echo "$n designs compared: $([[ $failed == 0 ]] && echo identical || echo 'some differ')"
exit $failed
