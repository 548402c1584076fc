#!/usr/bin/env bash
# cuspidal batch holds its records, not its lines (issue 24, item 4): an input of 3 million
# blank lines around a few records (good, bad, whitespace-only lines) is read with a peak RSS
# within 20 MB of the same records without the blank lines (the code that kept a place per line
# used about 110 MB more); the output holds exactly the records' lines, at their line numbers;
# shards of it merge into the unsplit run, a resume after a cut output loses and doubles
# nothing, and a CSV output full of blank rows is resumed as flat. Usage: batch_memory.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
BOUND_KB=20000

"$BIN" generate --count 3 --seed 24 --output "$T/gen.jsonl"
mapfile -t good < "$T/gen.jsonl"
bad='{"id": "bad", "a2": "15.9x", "a3x": "0", "a3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84", "L1": "1"}'
# The compact input: the records on lines 1..5 (a whitespace-only line among them).
printf '%s\n' "${good[0]}" "$bad" "${good[1]}" $'  \t' "${good[2]}" > "$T/small.jsonl"
# The same records on lines 1, 1000002, 2000003 (2000004 whitespace) and 3000005, blank lines between.
blanks() { head -c "$1" /dev/zero | tr '\0' '\n'; }
{
  echo "${good[0]}"; blanks 1000000
  echo "$bad"; blanks 1000000
  echo "${good[1]}"; printf '  \t\n'; blanks 1000000
  echo "${good[2]}"
} > "$T/big.jsonl"
[ "$(wc -l < "$T/big.jsonl")" -eq 3000005 ] || fail "big input has $(wc -l < "$T/big.jsonl") lines"

rss() {  # rss OUT CMD...: runs CMD, peak RSS in KB into OUT
  local out=$1; shift
  /usr/bin/time -q -f %M -o "$out" "$@"
}
rss "$T/small.rss" "$BIN" batch --input "$T/small.jsonl" --output "$T/small.out" --threads 1 --quiet
rss "$T/big.rss" "$BIN" batch --input "$T/big.jsonl" --output "$T/big.out" --threads 1 --quiet
small=$(cat "$T/small.rss") big=$(cat "$T/big.rss")
echo "peak RSS: $small KB for the records alone, $big KB with 3 million blank lines"
[ "$big" -le $((small + BOUND_KB)) ] || fail "3 million blank lines cost $((big - small)) KB (bound $BOUND_KB KB)"

# The output: the records' lines, each at its line of the big input.
same() {  # same A B [MAP]: the lines of A and B agree (time_ms aside; A's line numbers mapped)
  python3 - "$@" <<'PY'
import json, sys
mapping = {1: 1, 2: 1000002, 3: 2000003, 5: 3000005} if len(sys.argv) > 3 else None
def rows(path, remap):
    out = []
    for l in open(path, encoding="utf-8"):
        d = json.loads(l); d.pop("time_ms", None)
        if remap: d["line"] = mapping[d["line"]]
        out.append(json.dumps(d, sort_keys=True))
    return sorted(out)
a, b = rows(sys.argv[1], mapping is not None), rows(sys.argv[2], False)
if a != b:
    sys.exit("differ:\n" + "\n".join(sorted(set(a) ^ set(b)))[:2000])
PY
}
[ "$(wc -l < "$T/small.out")" -eq 4 ] || fail "the records alone gave $(wc -l < "$T/small.out") lines"
same "$T/small.out" "$T/big.out" map || fail "the output of the big input is not the records' lines"
grep -q '"line":1000002,"error":"a2: ' "$T/big.out" || fail "the bad record's error line"
echo "OK: the records' lines, at their line numbers"

# Shards of the big input: each as flat, merged they equal the unsplit run.
for k in 1 2 3; do
  rss "$T/shard$k.rss" "$BIN" batch --input "$T/big.jsonl" --output "$T/shard$k.out" --shard "$k/3" --threads 1 --quiet
  [ "$(cat "$T/shard$k.rss")" -le $((small + BOUND_KB)) ] || fail "shard $k/3 used $(cat "$T/shard$k.rss") KB"
done
"$BIN" merge --output "$T/merged.out" --quiet "$T/shard1.out" "$T/shard2.out" "$T/shard3.out"
same "$T/big.out" "$T/merged.out" || fail "the merged shards differ from the unsplit run"
echo "OK: shards"

# A resume after the output lost its last lines and got a torn one: the same lines again.
head -n 1 "$T/big.out" > "$T/resumed.out"
printf '{"id":"gen-24-2","line":20' >> "$T/resumed.out"
rss "$T/resume.rss" "$BIN" batch --input "$T/big.jsonl" --output "$T/resumed.out" --resume --threads 1 --quiet
[ "$(cat "$T/resume.rss")" -le $((small + BOUND_KB)) ] || fail "resume used $(cat "$T/resume.rss") KB"
same "$T/big.out" "$T/resumed.out" || fail "the resumed output differs from the unsplit run"
echo "OK: resume"

# A CSV output resumed a row at a time: 10 million blank rows (not batch lines: dropped) cost
# nothing either (the whole file was read before: 45.6 MB for 10 million, 113 MB for 30 million).
"$BIN" batch --input "$T/small.jsonl" --output "$T/small.csv" --threads 1 --quiet
{ cat "$T/small.csv"; blanks 10000000; } > "$T/blank-rows.csv"
rss "$T/csv.rss" "$BIN" batch --input "$T/small.jsonl" --output "$T/blank-rows.csv" --resume --threads 1 --quiet
[ "$(cat "$T/csv.rss")" -le $((small + BOUND_KB)) ] || fail "a CSV resume over 10 million blank rows used $(cat "$T/csv.rss") KB"
[ "$(wc -l < "$T/blank-rows.csv")" -eq 5 ] || fail "the CSV resume kept $(wc -l < "$T/blank-rows.csv") rows"
"$BIN" merge --output "$T/from-csv.jsonl" --quiet "$T/blank-rows.csv"
same "$T/small.out" "$T/from-csv.jsonl" || fail "the resumed CSV output differs"
echo "OK: CSV resume"
echo "batch_memory: all checks passed"
