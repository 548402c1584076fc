#!/bin/bash
# The GNU parallel recipe of docs/batch.md: N shards of the input, JOBS at a time with THREADS
# workers each, into out/shard-K.jsonl, then merged into all.jsonl. Run it from the directory
# holding the input:
#
#   SHARDS=8 JOBS=4 THREADS=2 INPUT=designs.jsonl bash cusps-parallel.sh
#
# A killed shard (or a killed run) makes parallel exit non-zero and no merge is written; run the
# same line again: every shard resumes (a finished one computes nothing) and the merge follows.
# `cuspidal` must be on PATH. tests/cluster/parallel_shards.sh runs this file unchanged.
set -euo pipefail
N=${SHARDS:-8}
mkdir -p out
parallel -j "${JOBS:-4}" --halt never --joblog out/parallel.log \
  cuspidal batch --input "${INPUT:-designs.jsonl}" --output out/shard-{}.jsonl --shard {}/"$N" \
    --threads "${THREADS:-2}" --resume --quiet \
  ::: $(seq 1 "$N")
cuspidal merge --output all.jsonl $(seq -f 'out/shard-%g.jsonl' 1 "$N")
