#!/bin/bash
# Joins the shards of cusps.sbatch into all.jsonl once every shard has finished (docs/batch.md,
# "Slurm job array"). Submit it after the array with --dependency=afterany:<array job id>
# (afterok never fires once a task was cancelled, even after the task is requeued and completes),
# with the same SHARDS in the environment. A shard without its out/shard-K.done marker (a task
# cancelled or timed out and not requeued) stops the merge with status 1 and the shards' numbers:
# requeue them (scontrol requeue <array job id>_K) and submit this file again.
#SBATCH --job-name=cusps-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --open-mode=append
#SBATCH --output=logs/cusps-merge.log
set -euo pipefail
N=${SHARDS:-16}
missing=()
files=()
for k in $(seq 1 "$N"); do
  [ -e "out/shard-$k.done" ] || missing+=("$k")
  files+=("out/shard-$k.jsonl")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cusps-merge: shards not finished: ${missing[*]} (of $N); requeue them and submit the merge again" >&2
  exit 1
fi
cuspidal merge --output all.jsonl "${files[@]}"
