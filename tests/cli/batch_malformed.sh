#!/usr/bin/env bash
# cuspidal batch: a bad record never stops the batch. Malformed lines (bad numbers, missing
# keys, invalid geometry, garbage bytes, invalid UTF-8, invalid JSON, non-objects, bad L1)
# each give one error record naming the line (and the id when readable) and the reason; the
# good lines complete. Blank lines are ignored. The same for CSV input. Timeouts give timeout
# records and --resume --retry-timeouts computes them. Bad flags exit 2 naming the flag.
# Usage: batch_malformed.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

Z='"a2":"15.91","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","d3":"20.84"'
{
  echo "{\"id\":\"good-1\",$Z,\"L1\":\"14.98\"}"                                          # 1
  echo "{\"id\":\"bad-number\",\"a2\":\"15.9x\",\"a3x\":\"0\",\"a3y\":\"10\",\"d1\":\"17.04\",\"d2\":\"16.54\",\"d3\":\"20.84\",\"L1\":\"14.98\"}"  # 2
  echo "{\"id\":\"missing-d2\",\"a2\":\"15.91\",\"a3x\":\"0\",\"a3y\":\"10\",\"d1\":\"17.04\",\"d3\":\"20.84\",\"L1\":\"14.98\"}"  # 3
  echo ""                                                                                  # 4 (blank: ignored)
  echo "{\"id\":\"triangle\",\"a2\":\"15.91\",\"a3x\":\"0\",\"a3y\":\"10\",\"d1\":\"1\",\"d2\":\"1\",\"d3\":\"20.84\",\"L1\":\"14.98\"}"  # 5
  printf '\xff\xfe\x00garbage\x01\x02\n'                                                     # 6
  printf '{"id":"bad-utf8-\xc3(","a2":"1"}\n'                                              # 7
  echo 'this is not JSON'                                                                  # 8
  echo '[1, 2, 3]'                                                                         # 9
  echo "{\"id\":7,\"a2\":15.91,\"a3x\":0,\"a3y\":10,\"d1\":17.04,\"d2\":16.54,\"d3\":20.84,\"L1\":[14.98,\"15\",{\"from\":\"16\",\"to\":\"17\",\"slices\":3}]}"  # 10
  echo "{\"id\":\"negative-L1\",$Z,\"L1\":\"-1\"}"                                          # 11
  echo "{\"id\":\"collinear\",\"a2\":\"15.91\",\"a3x\":\"0\",\"a3y\":\"0\",\"d1\":\"17.04\",\"d2\":\"16.54\",\"d3\":\"20.84\",\"L1\":\"1\"}"  # 12
  printf '{"id":"crlf-preset","geometry":"zein2006","L1":"14.98"}\r\n'                      # 13
  echo "{\"id\":\"no-L1\",$Z}"                                                             # 14
  echo "{$Z,\"L1\":\"14.98\"}"                                                             # 15 (no id)
  echo "{\"id\":{\"x\":1},$Z,\"L1\":\"14.98\"}"                                            # 16
  echo "{\"id\":\"empty-L1-list\",$Z,\"L1\":[]}"                                           # 17
  echo "{\"id\":\"bad-range\",$Z,\"L1\":{\"from\":\"1\",\"to\":\"2\"}}"                    # 18
  echo "{\"id\":\"huge-exponent\",$Z,\"L1\":\"1e99999\"}"                                  # 19
  echo "   "                                                                               # 20 (blank)
  echo "{\"id\":\"good-2\",$Z,\"L1\":\"5\"}"                                               # 21
  printf '{"id":"unterminated","a2":"15.91"'                                               # 22 (no newline at the end)
} > "$T/in.jsonl"

"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --threads 2 2> "$T/summary.txt" || fail "batch exited $?"
cat "$T/summary.txt"
python3 - "$T/out.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1], encoding='utf-8')]
by_line = {}
for r in rows:
    by_line.setdefault(r['line'], []).append(r)
errors = {  # line: (id or None, words the reason must contain)
    2: ('bad-number', 'a2'), 3: ('missing-d2', 'd2'), 5: ('triangle', 'triangle'),
    6: (None, 'UTF-8'), 7: (None, 'UTF-8'), 8: (None, 'JSON'), 9: (None, 'object'),
    11: ('negative-L1', 'positive'), 12: ('collinear', 'collinear'), 14: ('no-L1', 'L1'),
    15: (None, 'id'), 16: (None, 'id'), 17: ('empty-L1-list', 'empty'), 18: ('bad-range', 'slices'),
    19: ('huge-exponent', 'exponent'), 22: (None, 'JSON'),
}
good = {1: ('good-1', ['14.98']), 10: (7, ['14.98', '15', '16', '16.5', '17']),
        13: ('crlf-preset', ['14.98']), 21: ('good-2', ['5'])}
problems = []
for line in set(by_line) - set(errors) - set(good):
    problems.append(f"unexpected output for line {line}: {by_line[line]}")
for line, (id_, word) in errors.items():
    rs = by_line.get(line, [])
    if len(rs) != 1 or 'error' not in rs[0]:
        problems.append(f"line {line}: expected one error record, got {rs}")
        continue
    r = rs[0]
    if r.get('id') != id_:
        problems.append(f"line {line}: id {r.get('id')!r}, expected {id_!r}")
    if word not in r['error']:
        problems.append(f"line {line}: reason {r['error']!r} lacks {word!r}")
for line, (id_, L1s) in good.items():
    rs = by_line.get(line, [])
    if sorted(r.get('L1') for r in rs) != sorted(L1s):
        problems.append(f"line {line}: slices {[r.get('L1') for r in rs]}, expected {L1s}")
    for r in rs:
        if r.get('id') != id_ or 'error' in r or r.get('count') is None or r.get('certified') is not True \
                or not isinstance(r.get('cusps'), list) or len(r['cusps']) != r['count'] or 'time_ms' not in r:
            problems.append(f"line {line}: bad result record {r}")
z = [r for r in by_line.get(1, [])] + [r for r in by_line.get(13, [])]
if any(r['count'] != 6 for r in z):
    problems.append("zein2006 at L1 = 14.98 should have 6 cusps")
if problems:
    sys.exit("\n".join(problems))
print(f"OK: {len(rows)} records, {len(errors)} error records, {sum(len(v[1]) for v in good.values())} results")
PY
grep -q "records     20 (16 bad)" "$T/summary.txt" || fail "summary: records"

# The cusps array is exactly the one of `cuspidal cusps --json`.
"$BIN" cusps --geometry zein2006 --L1 14.98 --json > "$T/cusps.json"
python3 - "$T/out.jsonl" "$T/cusps.json" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1], encoding='utf-8')]
ref = json.load(open(sys.argv[2]))
r = [x for x in rows if x['line'] == 1][0]
assert r['cusps'] == ref['cusps'], "cusps differ from cusps --json"
assert r['count'] == ref['count'] and r['certified'] == ref['certified']
print("OK: cusps array as in cusps --json")
PY

# CSV input with a header row: the same columns, L1 lists (;) and ranges (from..to:slices).
cat > "$T/in.csv" <<CSV
id,a2,a3x,a3y,d1,d2,d3,L1
z,15.91,0,10,17.04,16.54,20.84,14.98
"quoted, id",15.91,0,10,17.04,16.54,20.84,14.98;15
bad,15.91,0,10,17.04,16.54,x,14.98
short,15.91,0,10
range,15.91,0,10,17.04,16.54,20.84,14..15:3
CSV
"$BIN" batch --input "$T/in.csv" --output "$T/csv.jsonl" --threads 2 --quiet
python3 - "$T/csv.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1], encoding='utf-8')]
got = sorted((r['line'], r.get('id'), r.get('L1'), 'error' in r) for r in rows)
want = sorted([(2, 'z', '14.98', False), (3, 'quoted, id', '14.98', False), (3, 'quoted, id', '15', False),
               (4, 'bad', None, True), (5, None, None, True),
               (6, 'range', '14', False), (6, 'range', '14.5', False), (6, 'range', '15', False)])
assert got == want, f"CSV: got {got}"
print("OK: CSV input")
PY

# Timeouts: each slice takes far longer than 5 ms, so each one is abandoned and recorded.
"$BIN" generate --count 3 --seed 11 --output "$T/g.jsonl"
"$BIN" batch --input "$T/g.jsonl" --output "$T/to.jsonl" --threads 2 --timeout 0.005 --quiet
python3 - "$T/to.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 3 and all(r.get('timeout') is True and r.get('id') and r.get('L1') for r in rows), rows
print("OK: timeout records")
PY
"$BIN" batch --input "$T/g.jsonl" --output "$T/to.jsonl" --threads 2 --resume --retry-timeouts --quiet
python3 - "$T/to.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 3 and all('count' in r for r in rows), rows
print("OK: --retry-timeouts")
PY

# Bad command lines: exit status 2 and the flag named.
expect2() {
  local flag=$1
  shift
  set +e
  "$BIN" "$@" > /dev/null 2> "$T/err.txt"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "'$*' exited $rc, expected 2"
  grep -q -- "$flag" "$T/err.txt" || fail "'$*': message does not name $flag: $(cat "$T/err.txt")"
}
I="$T/g.jsonl"
O="$T/x.jsonl"
expect2 --input batch --output "$O"
expect2 --output batch --input "$I"
expect2 --input batch --input "$T/does-not-exist.jsonl" --output "$O"
expect2 --threads batch --input "$I" --output "$O" --threads 0
expect2 --threads batch --input "$I" --output "$O" --threads two
expect2 --timeout batch --input "$I" --output "$O" --timeout -1
expect2 --timeout batch --input "$I" --output "$O" --timeout soon
expect2 --shard batch --input "$I" --output "$O" --shard 5/4
expect2 --shard batch --input "$I" --output "$O" --shard 0/4
expect2 --shard batch --input "$I" --output "$O" --shard 1-4
expect2 --format batch --input "$I" --output "$O" --format xml
expect2 --fsync batch --input "$I" --output "$O" --fsync sometimes
expect2 --bogus batch --input "$I" --output "$O" --bogus
expect2 --output batch --input "$I" --output "$I"
expect2 --output batch --input "$I" --output "$T/no-such-dir/x.jsonl"
expect2 --retry-timeouts batch --input "$I" --output "$O" --retry-timeouts
printf 'id,a2,a3x\n1,2,3\n' > "$T/bad-header.csv"
expect2 --input batch --input "$T/bad-header.csv" --output "$O"
expect2 --count generate --seed 1
expect2 --seed generate --count 3
expect2 --seed generate --count 3 --seed -4
expect2 --L1 generate --count 3 --seed 1 --L1 -2
expect2 --output merge "$T/to.jsonl"
expect2 "$T/missing.jsonl" merge --output "$O" "$T/missing.jsonl"
expect2 --bogus merge --output "$O" --bogus "$T/to.jsonl"
[ "$(cat "$I" | wc -l)" -eq 3 ] || fail "the input was damaged"
echo "batch_malformed: all checks passed"
