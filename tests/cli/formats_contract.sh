#!/usr/bin/env bash
# Formats: generate picks CSV or JSON Lines by the output's extension (or --format), batch reads
# both and its results echo the geometry (exactly), a .csv name for a JSON Lines output is refused (exit 2)
# instead of silently written, and `cuspidal help CMD` is the command's --help.
# Usage: formats_contract.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$BIN" generate --count 3 --seed 9 --output "$T/g.csv"
head -n 1 "$T/g.csv" | grep -q '^id,a2,a3x,a3y,d1,d2,d3,L1$' || fail "generate --output .csv did not write CSV"
"$BIN" generate --count 3 --seed 9 --output "$T/g.jsonl"
head -n 1 "$T/g.jsonl" | grep -q '^{' || fail "generate --output .jsonl did not write JSON Lines"
"$BIN" generate --count 3 --seed 9 --format csv > "$T/stdout.csv"
cmp -s "$T/stdout.csv" "$T/g.csv" || fail "--format csv on standard output differs from --output .csv"

"$BIN" batch --input "$T/g.csv" --output "$T/from-csv.jsonl" --quiet
"$BIN" batch --input "$T/g.jsonl" --output "$T/from-jsonl.jsonl" --quiet
python3 - "$T/g.jsonl" "$T/from-csv.jsonl" "$T/from-jsonl.jsonl" <<'PY'
import json, sys
from fractions import Fraction
records = [json.loads(l) for l in open(sys.argv[1])]
keys = ("a2", "a3x", "a3y", "d1", "d2", "d3")
for path in sys.argv[2:]:
    rows = sorted((json.loads(l) for l in open(path)), key=lambda r: r["id"])
    assert len(rows) == len(records), path
    for rec, row in zip(sorted(records, key=lambda r: r["id"]), rows):
        # The geometry echoed exactly (in the canonical decimal spelling: 19.20 is 19.2).
        assert {k: Fraction(v) for k, v in row["geometry"].items()} == {k: Fraction(rec[k]) for k in keys}, path
        assert row["L1"] == rec["L1"] and "count" in row
# The same slices whichever the input format (timings aside, and the CSV header shifts lines).
strip = lambda p: sorted(json.dumps({k: v for k, v in json.loads(l).items() if k not in ("time_ms", "line")}, sort_keys=True) for l in open(p))
assert strip(sys.argv[2]) == strip(sys.argv[3])
print("OK: CSV and JSON Lines inputs give the same results, with the geometry echoed")
PY

set +e
"$BIN" batch --input "$T/g.csv" --output "$T/out.csv" 2> "$T/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--output" "$T/err.txt" || fail "batch --output .csv: exit $rc, $(cat "$T/err.txt")"
[ ! -e "$T/out.csv" ] || fail "batch --output .csv created the file"
set +e
"$BIN" merge --output "$T/m.csv" "$T/from-csv.jsonl" 2> "$T/err.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--output" "$T/err.txt" || fail "merge --output .csv: exit $rc"
echo "OK: a .csv name for JSON Lines output is refused"

for c in cusps dk curves sweep design batch merge generate; do
  diff <("$BIN" help "$c") <("$BIN" "$c" --help) > /dev/null || fail "help $c differs from $c --help"
done
set +e
"$BIN" help no-such-command > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "help of an unknown command: exit $rc"
echo "OK: cuspidal help CMD"
