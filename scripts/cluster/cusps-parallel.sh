#!/bin/bash
# GNU parallel recipe of docs/batch.md: SHARDS shards of $INPUT, JOBS at a time with THREADS
# workers each, into out/shard-K.jsonl, then merged into all.jsonl. After a failure (a killed
# shard: parallel exits non-zero, nothing is merged) run the same line again: it resumes.
#   SHARDS=8 JOBS=4 THREADS=2 INPUT=designs.jsonl bash cusps-parallel.sh
set -euo pipefail
N=${SHARDS:-8}
mkdir -p out
parallel -j "${JOBS:-4}" --halt never --joblog out/parallel.log \
  cuspidal batch --input "${INPUT:-designs.jsonl}" --output out/shard-{}.jsonl --shard {}/"$N" \
    --threads "${THREADS:-2}" --resume --quiet \
  ::: $(seq 1 "$N")
cuspidal merge --output all.jsonl $(seq -f 'out/shard-%g.jsonl' 1 "$N")
