#!/usr/bin/env bash
# cuspidal batch --shard K/N and cuspidal merge: the 4 shards of a split are disjoint, cover
# the input, and merged they equal the unsplit run (line by line after merge's sort, time_ms
# removed). Merge drops duplicates (a shard given twice, a shard rerun), keeps a result over a
# timeout, skips a torn last line, and writes a sorted file (by line, then L1).
# Usage: batch_shards.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$BIN" generate --count 30 --seed 77 --L1 "12.5;21" --output "$T/in.jsonl"
# bad lines are sharded too (by their line number)
echo '{"id":"bad","a2":"0","a3x":"0","a3y":"10","d1":"1","d2":"1","d3":"1","L1":"1"}' >> "$T/in.jsonl"
printf 'garbage\n\n' >> "$T/in.jsonl"
"$BIN" generate --count 3 --seed 78 >> "$T/in.jsonl"

"$BIN" batch --input "$T/in.jsonl" --output "$T/all.jsonl" --threads 2 --quiet
for k in 1 2 3 4; do
  "$BIN" batch --input "$T/in.jsonl" --output "$T/shard$k.jsonl" --threads 2 --shard "$k/4" --quiet
done
"$BIN" merge --output "$T/merged.jsonl" "$T/shard1.jsonl" "$T/shard2.jsonl" "$T/shard3.jsonl" "$T/shard4.jsonl"
"$BIN" merge --output "$T/all-sorted.jsonl" "$T/all.jsonl" --quiet

strip() { python3 -c '
import json, sys
for l in open(sys.argv[1], encoding="utf-8"):
    d = json.loads(l); d.pop("time_ms", None); print(json.dumps(d, sort_keys=True))' "$1"; }

python3 - "$T" <<'PY'
import json, sys, os
T = sys.argv[1]
keys = {}
for k in range(1, 5):
    for l in open(os.path.join(T, f"shard{k}.jsonl")):
        r = json.loads(l)
        key = (r['line'], r.get('L1'))
        if key in keys:
            sys.exit(f"{key} in shards {keys[key]} and {k}")
        keys[key] = k
        if (r['line'] - 1) % 4 != k - 1:
            sys.exit(f"line {r['line']} in shard {k}")
allk = {(json.loads(l)['line'], json.loads(l).get('L1')) for l in open(os.path.join(T, "all.jsonl"))}
if set(keys) != allk:
    sys.exit("the shards do not cover the unsplit run")
print(f"OK: 4 disjoint shards, {len(keys)} records")
PY
[ "$(wc -l < "$T/all.jsonl")" -eq 65 ] || fail "unsplit run: $(wc -l < "$T/all.jsonl") lines, expected 65"
diff <(strip "$T/merged.jsonl") <(strip "$T/all-sorted.jsonl") > /dev/null || fail "merged shards differ from the unsplit run"
echo "OK: merged shards equal the unsplit run line by line"

# The merged file is sorted by input line, then L1 by value.
python3 - "$T/merged.jsonl" <<'PY'
import json, sys
from fractions import Fraction
rows = [json.loads(l) for l in open(sys.argv[1])]
order = [(r['line'], 'L1' in r, Fraction(r['L1']) if 'L1' in r else 0) for r in rows]
assert order == sorted(order), "merge output not sorted by line then L1"
print("OK: sorted")
PY

# Duplicates: a shard given twice, the unsplit run on top: still the same file.
"$BIN" merge --output "$T/merged2.jsonl" "$T/shard3.jsonl" "$T/shard1.jsonl" "$T/shard2.jsonl" "$T/shard3.jsonl" \
  "$T/shard4.jsonl" "$T/all.jsonl" --quiet
diff <(strip "$T/merged2.jsonl") <(strip "$T/merged.jsonl") > /dev/null || fail "merge did not drop duplicates"
echo "OK: duplicates dropped"

# A result beats a timeout for the same key; a torn last line is skipped with a warning.
head -n 1 "$T/shard1.jsonl" | python3 -c '
import json, sys
r = json.loads(sys.stdin.readline())
print(json.dumps({"id": r["id"], "line": r["line"], "L1": r["L1"], "timeout": True, "timeout_s": 1, "time_ms": 1000}))' > "$T/timeouts.jsonl"
printf '{"id":"gen-77-1","line":1,"L1":"12.' >> "$T/timeouts.jsonl"
"$BIN" merge --output "$T/merged3.jsonl" "$T/timeouts.jsonl" "$T/shard1.jsonl" "$T/shard2.jsonl" "$T/shard3.jsonl" \
  "$T/shard4.jsonl" 2> "$T/merge3.txt"
grep -q "incomplete last line" "$T/merge3.txt" || fail "merge did not report the torn line"
diff <(strip "$T/merged3.jsonl") <(strip "$T/merged.jsonl") > /dev/null || fail "a timeout displaced a result"
echo "OK: result over timeout, torn line skipped"

# Merging in place (output = one of the inputs) is safe.
cp "$T/shard1.jsonl" "$T/inplace.jsonl"
"$BIN" merge --output "$T/inplace.jsonl" "$T/inplace.jsonl" "$T/shard2.jsonl" "$T/shard3.jsonl" "$T/shard4.jsonl" --quiet
diff <(strip "$T/inplace.jsonl") <(strip "$T/merged.jsonl") > /dev/null || fail "in-place merge"
echo "batch_shards: all checks passed"
