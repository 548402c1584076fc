#!/bin/bash
# The Slurm job array of docs/batch.md ("Slurm job array"): task K computes shard K/N of the
# input into out/shard-K.jsonl, resuming whatever an earlier run of the task left there, and
# marks the shard finished with out/shard-K.done. Submit it from the directory holding the input:
#
#   mkdir -p logs out
#   jid=$(SHARDS=16 INPUT=designs.jsonl sbatch --parsable --array=1-16 cusps.sbatch)
#   sbatch --dependency=afterany:$jid cusps-merge.sbatch
#
# Environment (sbatch passes the submitting shell's): SHARDS = N, the number of shards (it must
# be the array's upper bound: --array=1-N; a subset such as --array=3,7 reruns those shards),
# INPUT = the designs file (default designs.jsonl). `cuspidal` must be on PATH.
# Options on sbatch's command line override the #SBATCH lines below (tests/cluster/slurm_array.sh
# submits this file unchanged with --array=1-4 --cpus-per-task=1).
#SBATCH --job-name=cusps
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=logs/cusps-%a.log
set -euo pipefail
N=${SHARDS:-16}
K=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=1-N}
if [ "$K" -lt 1 ] || [ "$K" -gt "$N" ]; then
  echo "cusps.sbatch: array task $K outside 1..$N (SHARDS=$N)" >&2
  exit 2
fi
CPUS=${SLURM_CPUS_PER_TASK:-1}
echo "cusps.sbatch: shard $K/$N, run $((${SLURM_RESTART_COUNT:-0} + 1)), job ${SLURM_JOB_ID}, $CPUS CPUs on $(hostname -s), $(date -u +%FT%TZ)"
mkdir -p out
rm -f "out/shard-$K.done"
# --resume always: the first run starts from nothing, a requeued, pre-empted or resubmitted task
# continues. --threads and srun's --cpus-per-task from the allocation: srun does not inherit
# --cpus-per-task from sbatch (Slurm >= 22.05), and the default of --threads (the CPU affinity
# mask) is the allocation only where the cluster binds tasks to CPUs (task/affinity, task/cgroup).
srun --cpus-per-task="$CPUS" cuspidal batch --input "${INPUT:-designs.jsonl}" \
     --output "out/shard-$K.jsonl" --shard "$K/$N" --threads "$CPUS" \
     --timeout 600 --memory-limit 4000 --resume --no-progress
touch "out/shard-$K.done"
