#!/usr/bin/env bash
# Formats: generate picks CSV or JSON Lines by the output's extension (or --format), batch reads
# both and its results echo the geometry (exactly), batch and merge write CSV for a .csv output
# name and read CSV outputs back (shards, merge, resume), and `cuspidal help CMD` is the
# command's --help.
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

# CSV outputs: generate -> batch (two shards) -> merge in CSV equals the JSON Lines run, and a
# CSV output with a torn last row is resumed to the same.
"$BIN" batch --input "$T/g.csv" --output "$T/r1.csv" --shard 1/2 --quiet
"$BIN" batch --input "$T/g.csv" --output "$T/r2.csv" --shard 2/2 --quiet
"$BIN" merge --output "$T/all.csv" "$T/r1.csv" "$T/r2.csv" 2> /dev/null
head -n 1 "$T/all.csv" | grep -q '^id,line,a2,' || fail "merge --output .csv did not write CSV"
"$BIN" merge --output "$T/back.jsonl" "$T/all.csv" 2> /dev/null
"$BIN" batch --input "$T/g.csv" --output "$T/whole.csv" --quiet
size=$(wc -c < "$T/whole.csv")
head -c $((size - 40)) "$T/whole.csv" > "$T/torn.csv"
"$BIN" batch --input "$T/g.csv" --output "$T/torn.csv" --resume --quiet
"$BIN" merge --output "$T/torn.jsonl" "$T/torn.csv" 2> /dev/null
python3 - "$T/from-csv.jsonl" "$T/back.jsonl" "$T/torn.jsonl" <<'PY'
import json, sys
strip = lambda p: sorted(json.dumps({k: v for k, v in json.loads(l).items() if k != "time_ms"}, sort_keys=True) for l in open(p))
ref = strip(sys.argv[1])
for p in sys.argv[2:]:
    assert strip(p) == ref, p
print("OK: CSV outputs round-trip through batch, shards, merge and a resume")
PY

# An id with a line break stays one CSV row: a resume keeps it, a merge keeps it.
printf '%s\n' '{"id":"two\nlines","geometry":"zein2006b","L1":"5"}' > "$T/nl.jsonl"
"$BIN" batch --input "$T/nl.jsonl" --output "$T/nl.csv" --quiet
[ "$(wc -l < "$T/nl.csv")" -eq 2 ] || fail "a line break in an id split the CSV row"
"$BIN" batch --input "$T/nl.jsonl" --output "$T/nl.csv" --resume 2> "$T/resume.txt"
grep -q "1 already in the output, 0 computed now" "$T/resume.txt" || fail "resume of a CSV row with a line break: $(cat "$T/resume.txt")"
"$BIN" merge --output "$T/nl-merged.jsonl" "$T/nl.csv" 2> /dev/null
grep -q '"id":"two\\nlines"' "$T/nl-merged.jsonl" || fail "merge lost the row with a line break"
echo "OK: a line break inside a field keeps its CSV row"

# sweep --csv-files: slices, transitions and intervals as three CSV files that agree.
"$BIN" sweep --geometry zein2006b --from 2 --to 10 --slices 30 --csv --csv-files "$T/sw" --no-progress > "$T/sw-stdout.csv"
cmp -s "$T/sw-stdout.csv" "$T/sw-slices.csv" || fail "--csv-files slices differ from --csv on standard output"
python3 - "$T/sw" <<'PY'
import csv, sys
from fractions import Fraction
rows = lambda name: list(csv.DictReader(open(sys.argv[1] + name)))
F = lambda x: Fraction(x)
slices, trans, ivs = rows("-slices.csv"), rows("-transitions.csv"), rows("-intervals.csv")
assert slices and ivs, "empty files"
for s in slices:
    inside = [iv for iv in ivs if F(iv["L1_low"]) <= F(s["L1"]) <= F(iv["L1_high"])]
    assert all(int(iv["count"]) == int(s["count"]) for iv in inside), (s, inside)
for a, b in zip(ivs, ivs[1:]):  # consecutive intervals meet at a transition of their counts
    t = [t for t in trans if F(t["L1_low"]) == F(a["L1_high"]) and F(t["L1_high"]) == F(b["L1_low"])]
    assert len(t) == 1 and int(t[0]["count_below"]) == int(a["count"]) and int(t[0]["count_above"]) == int(b["count"])
print("OK: sweep --csv-files: slices, transitions and intervals agree")
PY

for c in cusps dk curves sweep design batch merge generate; do
  diff <("$BIN" help "$c") <("$BIN" "$c" --help) > /dev/null || fail "help $c differs from $c --help"
done
set +e
"$BIN" help no-such-command > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || fail "help of an unknown command: exit $rc"
echo "OK: cuspidal help CMD"
