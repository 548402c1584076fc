#!/bin/bash
# Slurm job array of docs/batch.md: task K computes shard K/N of $INPUT into out/shard-K.jsonl,
# resuming what an earlier run of the task left there, and marks it finished (out/shard-K.done).
#   mkdir -p logs out; export SHARDS=16 INPUT=designs.jsonl
#   jid=$(sbatch --parsable --array=1-$SHARDS cusps.sbatch)
#   sbatch --dependency=afterany:$jid cusps-merge.sbatch
#SBATCH --job-name=cusps
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=logs/cusps-%a.log
set -euo pipefail
N=${SHARDS:-16}                     # the number of shards: keep it for every run of the array
K=${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=1-N}
[ "$K" -ge 1 ] && [ "$K" -le "$N" ] || { echo "cusps.sbatch: task $K outside 1..$N" >&2; exit 2; }
CPUS=${SLURM_CPUS_PER_TASK:-1}
echo "cusps.sbatch: shard $K/$N, run $((${SLURM_RESTART_COUNT:-0} + 1)), job $SLURM_JOB_ID," \
     "$CPUS CPUs on $(hostname -s), $(date -u +%FT%TZ)"
mkdir -p out
rm -f "out/shard-$K.done"
# --resume always: the first run starts from nothing, a requeued or resubmitted task continues.
# --threads from the allocation: its default (the affinity mask) is the allocation only where
# Slurm binds tasks to CPUs (task/affinity, task/cgroup). No srun: the batch runs in the batch
# step, so it gets Slurm's SIGTERM once and writes its summary straight into the log.
cuspidal batch --input "${INPUT:-designs.jsonl}" --output "out/shard-$K.jsonl" --shard "$K/$N" \
     --threads "$CPUS" --timeout 600 --memory-limit 4000 --resume --no-progress
touch "out/shard-$K.done"
