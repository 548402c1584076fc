#!/bin/bash
# Joins the shards of cusps.sbatch into all.jsonl when every one has finished (docs/batch.md).
# Submit after the array with --dependency=afterany:<array job> and the same SHARDS; a shard
# without out/shard-K.done stops it (status 1, the shards named): requeue those tasks, submit again.
#SBATCH --job-name=cusps-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --open-mode=append
#SBATCH --output=logs/cusps-merge.log
set -euo pipefail
N=${SHARDS:-16}
missing=() files=()
for k in $(seq 1 "$N"); do
  [ -e "out/shard-$k.done" ] || missing+=("$k")
  files+=("out/shard-$k.jsonl")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cusps-merge: shards not finished: ${missing[*]} (of $N); requeue them, submit the merge again" >&2
  exit 1
fi
cuspidal merge --output all.jsonl "${files[@]}"
