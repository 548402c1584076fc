#!/usr/bin/env bash
# Design records in batch (issue 27, docs/batch.md "Design records"), from outside: `generate
# --design` writes them; a mixed input (seeded designs, a congruent design whose classification
# is not certified, a range, joint limits, slices, bad design records) gives one line per record,
# and each design line's payload equals `cuspidal design --json` (or `sweep --method
# critical-values`) run alone on that record, timings apart; bad records are error lines naming
# the key; --timeout gives a line that says what is undecided, and --resume --retry-timeouts
# computes it again; a run SIGKILLed mid-way and resumed equals an uninterrupted one; the CSV
# output carries max_count and interval_count and merges back to the same JSON lines.
# Usage: batch_designs.sh BIN SRC_DIR
set -u
bin="$1"
src="$2"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
say_fail() { echo "FAIL: $*"; fail=1; }

# ---- generate --design: every record asks for every L1; with --L1 it is bad input naming --design
"$bin" generate --count 3 --seed 27 --design --output "$tmp/gen.jsonl" || say_fail "generate --design exited $?"
[ "$(grep -c '"L1":"all"' "$tmp/gen.jsonl")" -eq 3 ] || say_fail "generate --design: $(cat "$tmp/gen.jsonl")"
"$bin" generate --count 2 --seed 27 --design --output "$tmp/gen.csv" || say_fail "generate --design csv exited $?"
[ "$(tail -n +2 "$tmp/gen.csv" | grep -c ',all$')" -eq 2 ] || say_fail "generate --design csv: $(cat "$tmp/gen.csv")"
err=$("$bin" generate --count 2 --seed 27 --design --L1 15 2>&1 >/dev/null); code=$?
{ [ $code -eq 2 ] && printf '%s' "$err" | grep -q -- --design; } || say_fail "generate --design --L1: exit $code, '$err'"

# ---- the mixed input (line 1 the congruent design, line 2 slices: the CSV checks below reuse them)
python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
small = {"a2": "20", "a3x": "12.8", "a3y": "9", "d1": "5", "d2": "3", "d3": "4"}
recs = [
    # congruent to the platform: design says certified false (its cusps lie on removed factors)
    {"id": "congruent", "a2": "5", "a3x": "16/5", "a3y": "12/5", "d1": "5", "d2": "3", "d3": "4", "L1": "all"},
    dict(small, id="slice", L1=["15", "20"]),
    dict(small, id="whole", L1="all"),
    # a range of L1 (sweep --method critical-values) with joint limits (--limits)
    dict(small, id="range-limits", a3y="10.2", L1="all", limits="L2=0..20,L3=5..inf", **{"from": "10", "to": "25"}),
    # bad design records: each an error line naming its key
    dict(small, id="bad-from", L1="all", **{"from": "-1"}),
    dict(small, id="bad-to", L1="all", **{"from": "5", "to": "5"}),
    dict(small, id="bad-list", L1=["all", "15"]),
    dict(small, id="bad-limits", L1="all", limits="L1=30..40", to="20"),
    dict(small, id="bad-geometry", d3="40", L1="all"),
]
with open(f"{tmp}/in.jsonl", "w") as f:
    for r in recs:
        f.write(json.dumps(r) + "\n")
PY
"$bin" batch --input "$tmp/in.jsonl" --output "$tmp/out.jsonl" --threads 2 --no-progress 2>"$tmp/summary.txt"
code=$?
[ $code -eq 0 ] || say_fail "batch exited $code: $(cat "$tmp/summary.txt")"
grep -q "3 design records" "$tmp/summary.txt" || say_fail "the summary does not count 3 design records: $(cat "$tmp/summary.txt")"
grep -q "^  designs     3 lines" "$tmp/summary.txt" || say_fail "the summary has no designs line: $(cat "$tmp/summary.txt")"

# Each design line against the command run alone (two at a time); the bad ones name their key.
python3 - "$bin" "$tmp" <<'PY' || fail=1
import json, subprocess, sys
from concurrent.futures import ThreadPoolExecutor
bin, tmp = sys.argv[1], sys.argv[2]
recs = [json.loads(l) for l in open(f"{tmp}/in.jsonl")]
lines = [json.loads(l) for l in open(f"{tmp}/out.jsonl")]
bad = 0
def no(msg):
    global bad
    print("FAIL:", msg); bad = 1
by_key = {}
for l in lines:
    key = (l["line"], l.get("L1"))
    if key in by_key: no(f"key {key} twice")
    by_key[key] = l
if len(lines) != 10: no(f"{len(lines)} lines, expected 10 (3 designs, 2 slices, 5 bad records)")
def strip(d):
    d = dict(d); d.pop("timings_ms", None); d.pop("threads", None); return d  # run details
def command(r):
    geometry = ",".join(r[k] for k in ("a2", "a3x", "a3y", "d1", "d2", "d3"))
    if "from" in r:
        cmd = ["sweep", "--geometry", geometry, "--method", "critical-values", "--from", r["from"], "--to", r["to"]]
    else:
        cmd = ["design", "--geometry", geometry]
    return cmd + (["--limits", r["limits"]] if "limits" in r else []) + ["--json", "--no-progress"]
designs = [(n, r) for n, r in enumerate(recs, 1) if r["L1"] == "all" and not r["id"].startswith("bad-")]
with ThreadPoolExecutor(2) as pool:
    alone = list(pool.map(lambda nr: json.loads(subprocess.run([bin] + command(nr[1]), check=True, capture_output=True,
                                                               text=True).stdout), designs))
expected_errors = {"bad-from": "from:", "bad-to": "to:", "bad-list": "L1[0]:", "bad-limits": "limits:", "bad-geometry": "d3:"}
for n, r in enumerate(recs, 1):
    if r["id"] in expected_errors:
        l = by_key.get((n, None))
        if not l or not l.get("error", "").startswith(expected_errors[r["id"]]):
            no(f"{r['id']}: {l} (expected an error naming {expected_errors[r['id']]})")
    elif r["L1"] != "all":
        for x in r["L1"]:
            l = by_key.get((n, x))
            if not l or "count" not in l: no(f"slice {x} of line {n}: {l}")
for (n, r), a in zip(designs, alone):
    l = by_key.get((n, "all"))
    if not l or "design" not in l:
        no(f"design record {r['id']}: {l}"); continue
    # design --limits answers one more question (a path search) that the batch does not compute
    a.pop("mode_change_within_limits", None)
    if strip(a) != strip(l["design"]):
        b = strip(l["design"])
        diff = [k for k in set(a) | set(b) if a.get(k) != b.get(k)]
        no(f"{r['id']}: the design line differs from {' '.join(command(r))} in {diff}")
    if l["max_count"] != a["max_count"] or l["certified"] != a["certified"] \
            or l["interval_count"] != len(a["intervals"]) or l["stopped_by_time"]:
        no(f"{r['id']}: summary keys {l['max_count']} {l['certified']} {l['interval_count']} against the command's")
    if l["certified"] == ("uncertified_reason" in l):
        no(f"{r['id']}: certified {l['certified']} with uncertified_reason {l.get('uncertified_reason')}")
    if r["id"] == "congruent" and (l["certified"] or "uncertified_reason" not in l):
        no(f"congruent: expected a line saying it is not certified, got certified {l['certified']}")
    if r["id"] == "whole" and not (l["certified"] and l["design"]["command"] == "design" and l["max_count"] >= 1):
        no(f"whole: expected a certified classification with cusps, got {str(l)[:300]}")
    if "limits" in r and "cusps_within_limits" not in l["design"]:
        no("range-limits: no cusps_within_limits in the design payload")
sys.exit(bad)
PY

# ---- --timeout: the classification stops itself, its line says so; --retry-timeouts finishes it
printf '\n\n' >"$tmp/one.jsonl"; sed -n 3p "$tmp/in.jsonl" >>"$tmp/one.jsonl"   # "whole", on line 3
"$bin" batch --input "$tmp/one.jsonl" --output "$tmp/t.jsonl" --threads 1 --timeout 0.2 --no-progress 2>"$tmp/t.txt" \
  || say_fail "batch --timeout exited $?"
python3 - "$tmp/t.jsonl" <<'PY' || fail=1
import json, sys
l = [json.loads(x) for x in open(sys.argv[1])]
ok = len(l) == 1 and l[0]["L1"] == "all" and (
    l[0].get("timeout") is True or
    (l[0]["stopped_by_time"] and not l[0]["certified"] and "uncertified_reason" in l[0] and l[0]["design"]["undecided"]))
if not ok: print("FAIL: a timed-out design record:", str(l)[:400]); sys.exit(1)
PY
grep -q "1 timeouts" "$tmp/t.txt" || say_fail "the stopped design is not a timeout in the summary: $(cat "$tmp/t.txt")"
"$bin" batch --input "$tmp/one.jsonl" --output "$tmp/t.jsonl" --threads 1 --resume --retry-timeouts --no-progress \
  2>/dev/null || say_fail "--retry-timeouts exited $?"
python3 - "$tmp/t.jsonl" "$tmp/out.jsonl" <<'PY' || fail=1
import json, sys
a = [json.loads(x) for x in open(sys.argv[1])]
b = [json.loads(x) for x in open(sys.argv[2]) if json.loads(x)["line"] == 3]
for d in a + b:
    d.pop("time_ms"); d["design"].pop("timings_ms")
if a != b: print("FAIL: the retried design line differs from the first run's:", str(a)[:300]); sys.exit(1)
PY

# ---- SIGKILLed once a design line is out, with a torn line added, resumed: the uninterrupted lines
"$bin" batch --input "$tmp/in.jsonl" --output "$tmp/k.jsonl" --threads 2 --no-progress 2>/dev/null &
pid=$!
for _ in $(seq 1 400); do
  grep -q '"L1":"all"' "$tmp/k.jsonl" 2>/dev/null && break
  sleep 0.05
done
kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
before=$(grep -c . "$tmp/k.jsonl")
printf '{"id":"whole","line":3,"geo' >>"$tmp/k.jsonl"   # a torn last line, as a kill mid-write leaves
"$bin" batch --input "$tmp/in.jsonl" --output "$tmp/k.jsonl" --threads 2 --resume --no-progress 2>/dev/null \
  || say_fail "the resumed batch exited $?"
"$bin" merge --output "$tmp/k.sorted.jsonl" "$tmp/k.jsonl" --quiet
"$bin" merge --output "$tmp/ref.sorted.jsonl" "$tmp/out.jsonl" --quiet
python3 - "$tmp/k.sorted.jsonl" "$tmp/ref.sorted.jsonl" "$before" <<'PY' || fail=1
import json, sys
def load(p):
    out = []
    for x in open(p):
        d = json.loads(x); d.pop("time_ms", None)
        if "design" in d: d["design"].pop("timings_ms", None)
        out.append(json.dumps(d, sort_keys=True))
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b or len(a) != 10:
    print(f"FAIL: killed with {sys.argv[3]} lines and resumed: {len(a)} lines, the uninterrupted run {len(b)}, equal {a == b}")
    sys.exit(1)
PY

# ---- CSV: the runner's design columns; a resumed CSV output without them is rewritten with them
printf '\n' >"$tmp/c.jsonl"; sed -n 2p "$tmp/in.jsonl" >>"$tmp/c.jsonl"   # the slices alone, on line 2
"$bin" batch --input "$tmp/c.jsonl" --output "$tmp/c.csv" --threads 2 --no-progress 2>/dev/null || say_fail "CSV batch exited $?"
head -n 1 "$tmp/c.csv" | grep -qx 'id,line,a2,a3x,a3y,d1,d2,d3,L1,count,certified,error,timeout,cusps_L2_L3,time_ms,json' \
  || say_fail "CSV header of slices: $(head -n 1 "$tmp/c.csv")"
head -n 2 "$tmp/in.jsonl" >"$tmp/c2.jsonl"   # the congruent design record joins them
"$bin" batch --input "$tmp/c2.jsonl" --output "$tmp/c.csv" --threads 2 --resume --no-progress 2>"$tmp/c.txt" \
  || say_fail "CSV resume exited $?"
grep -q "2 already in the output, 1 computed now" "$tmp/c.txt" || say_fail "CSV resume: $(cat "$tmp/c.txt")"
head -n 1 "$tmp/c.csv" | grep -qx 'id,line,a2,a3x,a3y,d1,d2,d3,L1,count,max_count,interval_count,certified,error,timeout,cusps_L2_L3,time_ms,json' \
  || say_fail "CSV header with a design record: $(head -n 1 "$tmp/c.csv")"
"$bin" merge --output "$tmp/c.back.jsonl" "$tmp/c.csv" --quiet
python3 - "$tmp/c.back.jsonl" "$tmp/ref.sorted.jsonl" "$tmp/c.csv" <<'PY' || fail=1
import csv, json, sys
def load(p, keep=None):
    out = []
    for x in open(p):
        d = json.loads(x); d.pop("time_ms", None)
        if "design" in d: d["design"].pop("timings_ms", None)
        if keep is None or d["line"] in keep: out.append(d)
    return out
if load(sys.argv[1]) != load(sys.argv[2], {1, 2}): print("FAIL: the CSV output merged back differs"); sys.exit(1)
rows = list(csv.DictReader(open(sys.argv[3])))
if len(rows) != 3: print(f"FAIL: {len(rows)} CSV rows"); sys.exit(1)
for r in rows:
    j = json.loads(r["json"])
    cells = {k: r[k] for k in ("id", "L1", "count", "max_count", "interval_count", "certified", "timeout")}
    if j.get("L1") == "all":
        if r["max_count"] != str(j["max_count"]) or r["interval_count"] != str(j["interval_count"]) or r["count"] \
                or r["certified"] != "false" or r["timeout"] != "false":
            print("FAIL: a design row's cells:", cells); sys.exit(1)
    elif r["max_count"] or r["interval_count"] or not r["count"]:
        print("FAIL: a slice row's cells:", cells); sys.exit(1)
PY

[ $fail -eq 0 ] && echo "batch_designs: all checks passed"
exit $fail
