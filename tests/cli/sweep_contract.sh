#!/usr/bin/env bash
# The command contract of `cuspidal sweep` (issue 4), checked from outside: the JSON keys, exact
# L1 strings in increasing order, located transitions re-checked with `cuspidal cusps`, --at,
# --csv, --plot, thread-count independence, SIGINT, and exit status 2 for every bad input.
set -u
bin="$1"; src="$2"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# A short sweep across the 2 -> 4 transition of zein2006 (intervals only sampled: budget 0).
"$bin" sweep --geometry zein2006 --from 2 --to 2.8 --slices 3 --at 2.5 --json --certify-budget 0 >"$tmp/a.json" \
  || { echo "FAIL: sweep exited $?"; exit 1; }
python3 - "$tmp/a.json" <<'EOF' || { echo "FAIL: JSON contract"; fail=1; }
import json, sys
from fractions import Fraction as F
o = json.load(open(sys.argv[1]))
for k in ["geometry", "slices", "transitions", "intervals", "interrupted"]:
    assert k in o, "missing key " + k
assert o["geometry"]["a2"] == "15.91" and o["interrupted"] is False
L = [s["L1"] for s in o["slices"]]
assert L == ["2", "2.4", "2.5", "2.8"], L
assert all(F(a) < F(b) for a, b in zip(L, L[1:]))
for s in o["slices"]:
    assert set(s) >= {"L1", "count", "certified"} and s["certified"] is True
count = {s["L1"]: s["count"] for s in o["slices"]}
assert count["2"] == 2 and count["2.8"] == 4, count
assert len(o["transitions"]) >= 1
for t in o["transitions"]:
    assert set(t) >= {"L1_low", "L1_high", "count_below", "count_above"}
    lo, hi = F(t["L1_low"]), F(t["L1_high"])
    assert lo < hi and (hi - lo) <= F(1, 10**10) * lo, (lo, hi)
    below = [s for s in o["slices"] if F(s["L1"]) <= lo]
    above = [s for s in o["slices"] if F(s["L1"]) >= hi]
    assert below[-1]["count"] == t["count_below"] and above[0]["count"] == t["count_above"]
assert len(o["intervals"]) == len(o["transitions"]) + 1
for iv in o["intervals"]:
    assert set(iv) >= {"L1_low", "L1_high", "count", "certified", "method"}
    assert iv["certified"] is False and iv["sampled"] is True
    assert F(iv["L1_low"]) <= F(iv["L1_high"])
EOF

# Each bracket, re-checked by the one-slice command at its two ends.
python3 - "$tmp/a.json" "$bin" <<'EOF' || { echo "FAIL: transition ends re-checked by cusps"; fail=1; }
import json, subprocess, sys
o = json.load(open(sys.argv[1]))
for t in o["transitions"]:
    for L, want in ((t["L1_low"], t["count_below"]), (t["L1_high"], t["count_above"])):
        c = json.loads(subprocess.check_output([sys.argv[2], "cusps", "--geometry", "zein2006", "--L1", L, "--json"]))
        assert c["certified"] and c["count"] == want, (L, c["count"], want)
EOF

# --csv: a header and one row per slice.
"$bin" sweep --geometry zein2006 --from 2 --to 2.8 --slices 3 --csv --certify-budget 0 >"$tmp/a.csv" \
  || { echo "FAIL: --csv exited $?"; fail=1; }
python3 - "$tmp/a.csv" <<'EOF' || { echo "FAIL: CSV contract"; fail=1; }
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert rows[0] == ["L1", "count", "certified", "L1_exact"], rows[0]
assert [r[0] for r in rows[1:]] == ["2", "2.4", "2.8"], rows
assert [r[1] for r in rows[1:]] == ["2", "4", "4"] and all(r[2] == "true" for r in rows[1:]), rows
EOF

# The output does not depend on --threads (timings and the thread count aside).
"$bin" sweep --geometry zein2006 --from 2 --to 2.8 --slices 3 --at 2.5 --json --certify-budget 0 --threads 2 \
  >"$tmp/b.json" || { echo "FAIL: --threads 2 exited $?"; fail=1; }
python3 - "$tmp/a.json" "$tmp/b.json" <<'EOF' || { echo "FAIL: --threads 1 and 2 differ"; fail=1; }
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for o in (a, b):
    for k in ("timings_ms", "threads", "engine_calls", "prover_calls"):
        o.pop(k, None)
assert a == b
EOF

# --step, --from/--to as fractions, a slice list from --at alone.
"$bin" sweep --geometry zein2006 --from 14 --to 16 --step 1 --json --certify-budget 0 | python3 -c '
import json, sys; o = json.load(sys.stdin); assert [s["L1"] for s in o["slices"]] == ["14", "15", "16"]
assert all(s["count"] == 6 for s in o["slices"]) and o["transitions"] == []' || { echo "FAIL: --step"; fail=1; }
"$bin" sweep --geometry zein2006 --at 27,31,2 --json --certify-budget 0 --tolerance 1/1000 | python3 -c '
import json, sys; o = json.load(sys.stdin); assert [s["L1"] for s in o["slices"]] == ["2", "27", "31"]
assert [s["count"] for s in o["slices"]] == [2, 8, 4], o["slices"]' || { echo "FAIL: --at alone"; fail=1; }

# --plot: an SVG (parsed as XML) and, with Cairo, a PNG.
"$bin" sweep --geometry zein2006 --from 14 --to 16 --slices 2 --certify-budget 0 --plot "$tmp/c.svg" >/dev/null \
  || { echo "FAIL: --plot svg exited $?"; fail=1; }
python3 -c 'import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); assert r.tag.endswith("svg")
t = "".join(r.itertext()); assert "L1" in t and "cusp" in t' "$tmp/c.svg" || { echo "FAIL: SVG"; fail=1; }
"$bin" sweep --geometry zein2006 --from 14 --to 16 --slices 2 --certify-budget 0 --plot "$tmp/c.png" >/dev/null 2>"$tmp/png.err"
st=$?
if [ $st -eq 0 ]; then
  head -c 8 "$tmp/c.png" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "FAIL: PNG magic"; fail=1; }
elif [ $st -ne 2 ] || ! grep -q "Cairo" "$tmp/png.err"; then
  echo "FAIL: --plot png exited $st"; fail=1
fi

# SIGINT: stops cleanly, prints the partial JSON with "interrupted": true, exit status 130.
"$bin" sweep --geometry zein2006 --from 1 --to 40 --slices 400 --json --certify-budget 0 >"$tmp/int.json" 2>/dev/null &
pid=$!
sleep 2
kill -INT $pid
wait $pid
st=$?
[ $st -eq 130 ] || { echo "FAIL: SIGINT exit status $st (expected 130)"; fail=1; }
python3 -c 'import json, sys; o = json.load(open(sys.argv[1])); assert o["interrupted"] is True
assert 0 < len(o["slices"]) < 400, len(o["slices"])' "$tmp/int.json" || { echo "FAIL: partial JSON after SIGINT"; fail=1; }

# --grid: the slice-figure grid (Fig. 4 style); exit 1 with a message while it is not available.
"$bin" sweep --geometry zein2006 --at 2,27 --grid "$tmp/grid.svg" --certify-budget 0 >/dev/null 2>"$tmp/grid.err"
st=$?
if [ $st -eq 0 ]; then
  [ -s "$tmp/grid.svg" ] || { echo "FAIL: --grid wrote no file"; fail=1; }
elif [ $st -ne 1 ] || ! grep -q "not available" "$tmp/grid.err"; then
  echo "FAIL: --grid exited $st"; fail=1
fi


# The default route, critical values (issue 9): every interval certified, identical for 1 and 2
# threads (timings aside); design over the whole half-line; --from 0 --to inf.
"$bin" sweep --geometry zein2006b --from 2 --to 40 --json --threads 1 >"$tmp/cv1.json" || { echo "FAIL: critical-values sweep exited $?"; fail=1; }
"$bin" sweep --geometry zein2006b --from 2 --to 40 --json --threads 2 >"$tmp/cv2.json" || { echo "FAIL: critical-values sweep (2 threads) exited $?"; fail=1; }
python3 - "$tmp/cv1.json" "$tmp/cv2.json" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["method"] == "critical-values" and a["certified"] is True, a["method"]
assert all(i["certified"] is True and i["method"] == "critical-values" for i in a["intervals"])
for t in a["transitions"]:
    for k in ("L1_low", "L1_high", "count_below", "count_above", "degree", "kind", "kinds"):
        assert k in t, k
for d in (a, b):
    d.pop("timings_ms"); d.pop("threads")
assert a == b, "the output depends on --threads"
PY
"$bin" design --geometry zein2006b --json >"$tmp/design.json" || { echo "FAIL: design exited $?"; fail=1; }
python3 - "$tmp/design.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("geometry", "intervals", "transitions", "max_count", "max_count_intervals", "critical_polynomial_degree", "timings_ms"):
    assert k in d, k
assert d["intervals"][0]["L1_low"] == "0" and d["intervals"][-1]["L1_high"] == "inf"
assert all(i["certified"] for i in d["intervals"])
assert d["max_count"] == max(i["count"] for i in d["intervals"])
PY
"$bin" sweep --geometry zein2006b --from 0 --to inf --json >"$tmp/half.json" || { echo "FAIL: sweep --from 0 --to inf exited $?"; fail=1; }
python3 - "$tmp/half.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
assert d["from"] == "0" and d["to"] == "inf" and d["intervals"][-1]["L1_high"] == "inf"
PY
"$bin" sweep --geometry zein2006b --from 2 --to 3 --json --at-events --digits 20 >"$tmp/ev.json" || { echo "FAIL: --at-events exited $?"; fail=1; }
python3 - "$tmp/ev.json" <<'PY' || fail=1
import json, sys
from fractions import Fraction
d = json.load(open(sys.argv[1]))
assert d["transitions"], "no transition in [2, 3]"
for t in d["transitions"]:
    assert "certified_at_event" in t and "count_at_event" in t
    lo, hi = Fraction(t["L1_low"]), Fraction(t["L1_high"])
    assert lo == hi or (hi - lo) / lo < Fraction(1, 10**19), (lo, hi)
PY
"$bin" sweep --geometry zein2006b --from 2 --to 5 --plot "$tmp/cv.svg" >/dev/null && grep -q "<svg" "$tmp/cv.svg" || { echo "FAIL: critical-values --plot"; fail=1; }
"$bin" design --geometry zein2006b --digits x >/dev/null 2>"$tmp/err"; [ $? -eq 2 ] && grep -q -- --digits "$tmp/err" || { echo "FAIL: design --digits x"; fail=1; }

# Bad input: exit status 2 and a message naming the field.
expect_bad() {
  local field="$1"; shift
  "$bin" sweep "$@" >/dev/null 2>"$tmp/err"
  local st=$?
  if [ $st -ne 2 ]; then echo "FAIL: sweep $* exited $st (expected 2)"; fail=1; return; fi
  grep -q -- "$field" "$tmp/err" || { echo "FAIL: sweep $*: message does not name $field: $(cat "$tmp/err")"; fail=1; }
}
expect_bad --to --geometry zein2006 --from 5 --to 5
expect_bad --to --geometry zein2006 --from 6 --to 5
expect_bad --slices --geometry zein2006 --from 1 --to 5 --slices 0
expect_bad --slices --geometry zein2006 --from 1 --to 5 --slices 1
expect_bad --slices --geometry zein2006 --from 1 --to 5 --slices -3
expect_bad --from --geometry zein2006 --from -1 --to 5
expect_bad --from --geometry zein2006 --method sample --from 0 --to 5
expect_bad --at-events --geometry zein2006 --method sample --from 1 --to 5 --at-events
expect_bad --method --geometry zein2006 --method guess --from 1 --to 5
expect_bad --slices --geometry zein2006 --method critical-values --from 1 --to 5 --slices 4
expect_bad --to --geometry zein2006 --from 1 --to inf --method sample
expect_bad --step --geometry zein2006 --from 1 --to 5 --slices 4 --step 1
expect_bad --step --geometry zein2006 --from 1 --to 5 --step 0
expect_bad --step --geometry zein2006 --from 1 --to 5 --step 1e-9
expect_bad --from --geometry zein2006 --from 1.2.3 --to 5
expect_bad --to --geometry zein2006 --from 1 --to abc
expect_bad --at --geometry zein2006 --from 1 --to 5 --at 2,x
expect_bad --at --geometry zein2006 --from 1 --to 5 --at 2,
expect_bad --at --geometry zein2006 --at -2
expect_bad --to --geometry zein2006 --from 1
expect_bad --from --geometry zein2006
expect_bad --csv --geometry zein2006 --from 1 --to 5 --json --csv
expect_bad --threads --geometry zein2006 --from 1 --to 5 --threads 0
expect_bad --plot --geometry zein2006 --from 1 --to 5 --plot out.pdf
expect_bad --geometry --geometry nosuchpreset --from 1 --to 5
expect_bad --bogus --geometry zein2006 --from 1 --to 5 --bogus
expect_bad --tolerance --geometry zein2006 --from 1 --to 5 --tolerance 2

exit $fail
