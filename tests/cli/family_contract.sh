#!/usr/bin/env bash
# The command contract of `cuspidal family` (issue 27), from outside: bad --vary (and the other
# flags) exit 2 naming the flag; the summary's and the rows' JSON keys; a row's payload is what
# `cuspidal design --json` writes for that member (timings and threads aside); a run killed by
# SIGKILL again and again, and a torn last line, then resumed, leaves every row exactly once,
# equal to an uninterrupted run's; SIGINT exits 130 with whole rows; the map is written.
# Usage: family_contract.sh BIN SRC_DIR
set -u
bin="$1"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
base=20,64/5,9,5,3,4   # a3y = 9.6 makes the base similar to the platform

# Bad input: exit 2, the flag named.
check_bad() {  # flag, args...
  local flag="$1"; shift
  err=$("$bin" family "$@" 2>&1 >/dev/null); code=$?
  if [ $code -ne 2 ] || ! printf '%s' "$err" | grep -q -- "$flag"; then
    echo "FAIL: family $*: exit $code, '$err' (expected 2 naming $flag)"; fail=1
  fi
}
for spec in a3y a3y=1..2 b7=1..2:3 a3y=2..1:3 a3y=1..1:2 a3y=1..2:0 a3y=1..2:10001 a3y=1..2:x a3y=x..2:3 "=1..2:3" \
            a3y=1e-400..2:3; do
  check_bad --vary --geometry "$base" --vary "$spec" --no-progress
done
check_bad --geometry --geometry 1,2,3 --vary a3y=1..2:3 --no-progress
check_bad --resume --geometry "$base" --vary a3y=9..10:2 --resume --no-progress
check_bad --L1 --geometry "$base" --vary a3y=9..10:2 --L1 5..2 --no-progress
check_bad --L1 --geometry "$base" --vary a3y=9..10:2 --L1 -1..inf --no-progress
check_bad --threads --geometry "$base" --vary a3y=9..10:2 --threads 0 --no-progress
check_bad --timeout --geometry "$base" --vary a3y=9..10:2 --timeout soon --no-progress
check_bad --plot --geometry "$base" --vary a3y=9..10:2 --plot map.gif --no-progress
check_bad --retry-timeouts --geometry "$base" --vary a3y=9..10:2 --output "$tmp/x.jsonl" --retry-timeouts --no-progress
check_bad --output --geometry "$base" --vary a3y=9..10:2 --output "$tmp/no/such/dir/rows.jsonl" --no-progress

# Three rows, with an invalid one beside (scale 0 has no platform): the keys of everything.
t0=$(date +%s%N)
"$bin" family --geometry "$base" --vary a3y=9..10.2:3 --output "$tmp/ref.jsonl" --threads 2 --json --no-progress \
  --plot "$tmp/map.svg" >"$tmp/ref.json" || { echo "FAIL: family exited $?"; exit 1; }
t1=$(date +%s%N)
echo "family of 3 rows: $(( (t1 - t0) / 1000000 )) ms"
[ -s "$tmp/map.svg" ] && grep -q "between rows" "$tmp/map.svg" || { echo "FAIL: the map"; fail=1; }
"$bin" design --geometry 20,12.8,9.6,5,3,4 --json --no-progress >"$tmp/design.json" || { echo "FAIL: design"; fail=1; }
"$bin" family --geometry 12,6,8,6,5,5 --vary scale=0..1:2 --json --no-progress >"$tmp/bad.json" ||
  { echo "FAIL: family with an invalid member exited $?"; fail=1; }
python3 - "$tmp" <<'EOF' || { echo "FAIL: JSON keys, rows against design"; fail=1; }
import json, sys
from fractions import Fraction as F
tmp = sys.argv[1]
s = json.load(open(tmp + "/ref.json"))
for k in ["command", "geometry", "vary", "L1_from", "L1_to", "output", "members", "rows", "rows_computed",
          "rows_already_done", "rows_missing", "stale_rows", "interrupted", "certified", "rows_certified", "max_count",
          "max_count_rows", "count_changes", "not_certified", "errors", "special", "row_summaries", "resume", "threads",
          "timings_ms"]:
    assert k in s, "summary: missing key " + k
assert s["command"] == "family" and s["vary"] == {"name": "a3y", "from": "9", "to": "10.2", "members": 3}, s["vary"]
assert s["rows"] == 3 and s["rows_computed"] == 3 and s["rows_missing"] == 0 and s["interrupted"] is False
assert s["special"] == [{"value": "9.6", "classes": ["similar"]}], s["special"]
rows = [json.loads(l) for l in open(tmp + "/ref.jsonl")]
assert sorted(F(r["value"]) for r in rows) == [F(9), F(48, 5), F(51, 5)]
for r in rows:
    for k in ["vary", "value", "geometry", "special", "certified", "max_count", "counts", "design", "time_ms"]:
        assert k in r, "row: missing key " + k
    assert r["geometry"]["a3y"] == r["value"] and r["geometry"]["a2"] == "20" and r["geometry"]["a3x"] == "12.8"
    assert r["counts"] == [iv["count"] if iv["certified"] else None for iv in r["design"]["intervals"]]
    assert r["max_count"] == r["design"]["max_count"] and r["certified"] == r["design"]["certified"]
# The summary's maximum and changes, recomputed from the rows.
ordered = sorted(rows, key=lambda r: F(r["value"]))
assert s["max_count"] == max(r["max_count"] for r in rows)
assert [c["value"] for c in s["count_changes"]] == [b["value"] for a, b in zip(ordered, ordered[1:]) if a["counts"] != b["counts"]]
# A row's payload is `design` alone on the member, timings and threads aside.
d = json.load(open(tmp + "/design.json"))
row = next(r for r in rows if r["value"] == "9.6")["design"]
for x in (d, row):
    x.pop("timings_ms"); x.pop("threads")
assert row == d, "the row differs from design run alone"
b = json.load(open(tmp + "/bad.json"))
assert len(b["errors"]) == 1 and b["errors"][0]["value"] == "0" and b["errors"][0]["error"].startswith("d1:"), b["errors"]
assert b["certified"] is False and b["rows"] == 2
EOF

# Killed by SIGKILL again and again (at instants from start-up to mid-row), a torn line added by
# hand, resumed until done: every row once, the same rows as an uninterrupted run.
out="$tmp/k.jsonl"
args=(family --geometry "$base" --vary a3y=9..10.2:5 --output "$out" --threads 2 --no-progress --json)
kills=0
for delay in 0.05 0.5 4 4 5 6 8 10 15; do
  "$bin" "${args[@]}" --resume >/dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1 $(python3 -c "print(max(1, round($delay / 0.05)))")); do
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  if kill -0 $pid 2>/dev/null; then
    kill -KILL $pid 2>/dev/null && kills=$((kills + 1))
    wait $pid 2>/dev/null
  else
    wait $pid 2>/dev/null && break
  fi
done
sleep 0.3
if pgrep -f -- "$out" >/dev/null; then echo "FAIL: a process outlived the kills"; pgrep -af -- "$out"; fail=1; fi
printf '{"vary":"a3y","value":"9.3","geom' >>"$out"   # a torn last line
"$bin" "${args[@]}" --resume >"$tmp/k.json" || { echo "FAIL: the last resume exited $?"; fail=1; }
echo "killed $kills times"
python3 - "$tmp" <<'EOF' || { echo "FAIL: resumed rows"; fail=1; }
import json, sys
from fractions import Fraction as F
tmp = sys.argv[1]
lines = open(tmp + "/k.jsonl").read().split("\n")
assert lines[-1] == "", "the output does not end with a whole line"
rows = [json.loads(l) for l in lines[:-1]]
values = [F(r["value"]) for r in rows]
assert sorted(values) == [F(9), F(93, 10), F(48, 5), F(99, 10), F(51, 5)], values
s = json.load(open(tmp + "/k.json"))
assert s["rows"] == 5 and s["rows_missing"] == 0 and s["certified"] is True, s
def strip(r):
    r = dict(r); r.pop("time_ms"); r["design"] = dict(r["design"]); r["design"].pop("timings_ms"); r["design"].pop("threads")
    return r
ref = {r["value"]: strip(r) for r in (json.loads(l) for l in open(tmp + "/ref.jsonl"))}
for r in rows:
    if r["value"] in ref:
        assert strip(r) == ref[r["value"]], "row " + r["value"] + " differs from the uninterrupted run's"
EOF

# --timeout is per row: a row it stops is written, not certified, with the reason; a resume keeps it
# unless --retry-timeouts, which computes it again.
"$bin" family --geometry zein2006 --vary a3y=10..11:2 --timeout 0.5 --output "$tmp/t.jsonl" --json --no-progress \
  >"$tmp/t.json" || { echo "FAIL: --timeout exited $?"; fail=1; }
"$bin" family --geometry zein2006 --vary a3y=10..11:2 --timeout 0.5 --output "$tmp/t.jsonl" --json --no-progress \
  --resume >"$tmp/t2.json" || { echo "FAIL: --timeout --resume exited $?"; fail=1; }
"$bin" family --geometry zein2006 --vary a3y=10..11:2 --timeout 0.5 --output "$tmp/t.jsonl" --json --no-progress \
  --resume --retry-timeouts >"$tmp/t3.json" || { echo "FAIL: --retry-timeouts exited $?"; fail=1; }
python3 - "$tmp" <<'EOF2' || { echo "FAIL: --timeout rows"; fail=1; }
import json, sys
tmp = sys.argv[1]
s, s2, s3 = (json.load(open(tmp + f)) for f in ("/t.json", "/t2.json", "/t3.json"))
assert s["certified"] is False and len(s["not_certified"]) == 2, s["not_certified"]
assert all("time limit" in n["reason"] for n in s["not_certified"]), s["not_certified"]
assert s2["rows_computed"] == 0 and s2["rows_already_done"] == 2
assert s3["rows_computed"] == 2 and s3["resume"]["retried_timeouts"] == 2
rows = [json.loads(l) for l in open(tmp + "/t.jsonl")]
assert len(rows) == 2 and all(r["design"]["stopped_by_time"] for r in rows)
EOF2

# SIGINT: exit 130, whole rows only; a resume finishes.
rm -f "$out"
"$bin" "${args[@]}" >/dev/null 2>"$tmp/int.err" &
pid=$!
sleep 3
kill -INT $pid
wait $pid; code=$?
[ $code -eq 130 ] || [ $code -eq 0 ] || { echo "FAIL: SIGINT: exit $code"; fail=1; }
python3 -c "import json,sys; [json.loads(l) for l in open(sys.argv[1])]" "$out" || { echo "FAIL: SIGINT left a torn row"; fail=1; }
"$bin" "${args[@]}" --resume >"$tmp/i.json" || { echo "FAIL: resume after SIGINT exited $?"; fail=1; }
python3 -c "
import json,sys
s=json.load(open(sys.argv[1])); assert s['rows'] == 5 and s['rows_missing'] == 0, s
assert len(open(sys.argv[2]).read().splitlines()) == 5" "$tmp/i.json" "$out" || { echo "FAIL: resume after SIGINT"; fail=1; }

# Joint limits: each row is `design --limits` alone on its member (timings, threads and the
# mode-change search aside); rows_without_cusp_inside_limits are the certified rows whose every
# interval counts 0 inside the box; a resume with other limits, bad limits and --limits with
# --at-L1 exit 2 naming the flag.
lim=(--geometry 12,5,0,6,4,2 --vary a2=11..13:3 --L1 2..10 --no-progress --json)
"$bin" family "${lim[@]}" --limits L2=0.5..3 --output "$tmp/l.jsonl" > "$tmp/l.json" || { echo "FAIL: family --limits"; fail=1; }
"$bin" family "${lim[@]}" --limits L2=100..200 > "$tmp/l0.json" || { echo "FAIL: family --limits (empty box)"; fail=1; }
python3 - "$tmp" "$bin" <<'EOF3' || { echo "FAIL: family --limits rows"; fail=1; }
import json, subprocess, sys
tmp, bin_ = sys.argv[1], sys.argv[2]
s = json.load(open(tmp + "/l.json"))
assert s["limits"] == {"L2": ["0.5", "3"]}, s.get("limits")
rows = [json.loads(l) for l in open(tmp + "/l.jsonl")]
assert len(rows) == 3
for r in rows:
    g = ",".join(r["geometry"][k] for k in ("a2", "a3x", "a3y", "d1", "d2", "d3"))
    alone = json.loads(subprocess.run([bin_, "sweep", "--geometry", g, "--from", "2", "--to", "10", "--limits", "L2=0.5..3",
                                       "--json", "--threads", "2", "--no-progress"], capture_output=True, text=True, check=True).stdout)
    row = r["design"]
    for x in (row, alone):
        for k in ("timings_ms", "threads", "mode_change_within_limits", "command"):
            x.pop(k, None)
    assert row == alone, "a row with limits differs from the classification run alone on " + g
assert s["rows_without_cusp_inside_limits"] == [r["value"] for r in rows if r["certified"] and r["max_count"] == 0]
e = json.load(open(tmp + "/l0.json"))
assert e["certified"] and sorted(e["rows_without_cusp_inside_limits"]) == sorted(r["value"] for r in rows)
EOF3
refused_limits() {
  local name=$1
  shift
  "$bin" "$@" > /dev/null 2> "$tmp/lerr.txt"; code=$?
  [ $code -eq 2 ] && grep -q -- "$name" "$tmp/lerr.txt" || { echo "FAIL: $* exited $code: $(cat "$tmp/lerr.txt")"; fail=1; }
}
refused_limits --resume family "${lim[@]}" --limits L2=0.6..3 --output "$tmp/l.jsonl" --resume
refused_limits --limits family "${lim[@]}" --limits L2=3..1
refused_limits --limits family --geometry 12,5,0,6,4,2 --vary a3y=1..2:3 --limits L2=1..3 --at-L1 5 --no-progress

[ $fail -eq 0 ] && echo "family_contract: all checks passed"
exit $fail
