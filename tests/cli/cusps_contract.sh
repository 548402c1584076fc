#!/usr/bin/env bash
# The command contract of `cuspidal cusps` (issue 2), checked from outside: JSON keys, the
# paper's slice, and exit status 2 with a message for every kind of bad input.
set -u
bin="$1"; src="$2"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

out=$("$bin" cusps --geometry zein2006 --L1 14.98 --json) || { echo "FAIL: zein2006 run exited $?"; exit 1; }
printf '%s' "$out" | python3 -c '
import json, sys
o = json.load(sys.stdin)
for k in ["geometry", "L1", "field", "resultant_degree", "q_degree", "removed_factors", "route", "count",
          "certified", "cusps", "timings_ms"]:
    assert k in o, "missing key " + k
assert set(o["geometry"]) == {"a2", "a3x", "a3y", "d1", "d2", "d3"}
assert o["geometry"]["a2"] == "15.91" and o["L1"] == "14.98"
assert set(o["field"]) >= {"D", "rational"} and o["field"]["rational"] is False
assert o["q_degree"] == 24 and o["count"] == 6 and o["certified"] is True
for f in o["removed_factors"]:
    assert set(f) >= {"degree", "multiplicity", "real_roots", "reason"}
prev = -10
for c in o["cusps"]:
    assert set(c) >= {"theta1", "alpha", "L2", "L3", "t1_interval"}
    th = float(c["theta1"]); assert th >= prev; prev = th
    import math; assert -math.pi < float(c["alpha"]) <= math.pi
    lo, hi = c["t1_interval"]
    from fractions import Fraction as F
    assert F(lo) <= F(hi)
    assert len(c["L2"].replace("-", "").replace(".", "").lstrip("0")) >= 15
assert set(o["timings_ms"]) >= {"build", "resultant", "factor", "isolate", "backsubstitute", "total"}
' || { echo "FAIL: JSON contract"; fail=1; }

# --digits: N significant digits.
"$bin" cusps --geometry zein2006 --L1 14.98 --json --digits 30 | python3 -c '
import json, sys
o = json.load(sys.stdin)
assert all(len(c["L3"].replace(".", "").lstrip("0")) >= 30 for c in o["cusps"])' || { echo "FAIL: --digits 30"; fail=1; }

# Cusps on exact fibers reach the digits asked: t1 = 1/7 and alpha = pi (15/2,0,10,3,5,4 at L1 =
# 14, whose cusp is the rational pose L2 = 4.9, L3 = 16.8), the special lines' crossings of a
# similar and a congruent design, the removed factors of a nearly special design. Certified,
# every value with N significant digits (or 0), the 30- and 60-digit values the 200-digit ones
# to one unit of their last digit; the nearly special slice has the count of Whitney's route.
for args in "15/2,0,10,3,5,4 14" "12,6,8,6,5,5 5" "5,16/5,12/5,5,3,4 9" \
            "12,6.001,8,6,5,5 5.000600031998080952754955893736"; do
  set -- $args
  for d in 30 60 200; do
    "$bin" cusps --geometry "$1" --L1 "$2" --digits $d --json >"$tmp/d$d.json" || { echo "FAIL: $1 at $2 --digits $d exited $?"; fail=1; }
  done
  "$bin" cusps --geometry "$1" --L1 "$2" --route whitney --json >"$tmp/w.json" || { echo "FAIL: $1 at $2 --route whitney"; fail=1; }
  python3 - "$tmp" "$1 at $2" <<'PY' || { echo "FAIL: exact-fiber digits, $1 at $2"; fail=1; }
import json, sys
from decimal import Decimal, getcontext
getcontext().prec = 400
tmp, where = sys.argv[1], sys.argv[2]
runs = {d: json.load(open("%s/d%d.json" % (tmp, d))) for d in (30, 60, 200)}
w = json.load(open(tmp + "/w.json"))
err = []
def sig(s): return len(s.lstrip("-").split("e")[0].replace(".", "").lstrip("0"))
for d, o in runs.items():
    if o["certified"] is not True or o["uncertified_reasons"]: err.append("--digits %d: %r" % (d, o["uncertified_reasons"]))
    for c in o["cusps"]:
        for k in ("theta1", "alpha", "L2", "L3"):
            if c[k] != "0" and sig(c[k]) != d: err.append("--digits %d: %s = %s" % (d, k, c[k]))
if w["certified"] and w["count"] != runs[30]["count"]: err.append("count %d, Whitney's route %d" % (runs[30]["count"], w["count"]))
for d in (30, 60):
    if len(runs[d]["cusps"]) != len(runs[200]["cusps"]): err.append("cusp counts differ"); break
    for a, b in zip(runs[d]["cusps"], runs[200]["cusps"]):
        for k in ("theta1", "alpha", "L2", "L3"):
            x, y = Decimal(a[k]), Decimal(b[k])
            if x == 0 or y == 0:
                if x != y: err.append("%s: %s against %s" % (k, a[k], b[k]))
                continue
            ulp = Decimal(10) ** (x.copy_abs().adjusted() - d + 1)
            if abs(x - y) > ulp * Decimal("1.01"): err.append("%s: %s against %s" % (k, a[k], b[k]))
if where.startswith("15/2,"):
    c = runs[200]["cusps"]
    if len(c) != 1 or Decimal(c[0]["L2"]) != Decimal("4.9") or Decimal(c[0]["L3"]) != Decimal("16.8"): err.append("the cusp is not L = (4.9, 16.8)")
for e in err: print("cusps_contract: %s: %s" % (where, e))
sys.exit(1 if err else 0)
PY
done

# Same slice from six numbers and from a JSON file.
printf '{"a2": "15.91", "a3x": 0, "a3y": 10, "d1": 17.04, "d2": "16.54", "d3": "20.84"}' > "$tmp/g.json"
c1=$("$bin" cusps --geometry 15.91,0,10,17.04,16.54,20.84 --L1 1498/100 --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["count"])')
c2=$("$bin" cusps --geometry "$tmp/g.json" --L1 14.98 --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["count"])')
[ "$c1" = 6 ] && [ "$c2" = 6 ] || { echo "FAIL: six numbers / JSON file gave $c1 / $c2"; fail=1; }

# The readable table.
"$bin" cusps --geometry zein2006b --L1 5 --explain | grep -q "certified" || { echo "FAIL: table"; fail=1; }

# Bad input: exit status 2 and a message on stderr naming the problem.
printf '{"a2": "15.91", "a3x": 0, "a3y": 10, "d1": 17.04, "d2": "16.54"}' > "$tmp/missing.json"
printf '{"a2": "15.91", "a3x": ' > "$tmp/broken.json"
expect_bad() {
  local what="$1"; shift
  err=$("$bin" "$@" 2>&1 >/dev/null); code=$?
  if [ $code -ne 2 ] || [ -z "$err" ]; then echo "FAIL ($what): exit $code, message '$err'"; fail=1; fi
}
expect_bad "empty L1" cusps --geometry zein2006 --L1 ""
expect_bad "abc" cusps --geometry zein2006 --L1 abc
expect_bad "huge exponent" cusps --geometry zein2006 --L1 1e999999
expect_bad "1/0" cusps --geometry zein2006 --L1 1/0
expect_bad "L1 = 0" cusps --geometry zein2006 --L1 0
expect_bad "L1 < 0" cusps --geometry zein2006 --L1 -3
expect_bad "zero side" cusps --geometry 15.91,0,10,0,16.54,20.84 --L1 5
expect_bad "negative side" cusps --geometry 15.91,0,10,17.04,-16.54,20.84 --L1 5
expect_bad "zero base" cusps --geometry 0,0,10,17.04,16.54,20.84 --L1 5
expect_bad "triangle inequality" cusps --geometry 15.91,0,10,1,1,3 --L1 5
expect_bad "coincident base points" cusps --geometry 15.91,0,0,17.04,16.54,20.84 --L1 5
"$bin" cusps --geometry 15.91,4,0,17.04,16.54,20.84 --L1 5 --json >/dev/null || { echo "FAIL: a collinear base (three distinct points) is refused"; fail=1; }
expect_bad "five numbers" cusps --geometry 15.91,0,10,17.04,16.54 --L1 5
expect_bad "bad number in geometry" cusps --geometry 15.91,x,10,17.04,16.54,20.84 --L1 5
expect_bad "unknown preset" cusps --geometry nosuchpreset --L1 5
expect_bad "missing JSON key" cusps --geometry "$tmp/missing.json" --L1 5
expect_bad "broken JSON" cusps --geometry "$tmp/broken.json" --L1 5
expect_bad "missing --L1" cusps --geometry zein2006
expect_bad "unknown flag" cusps --geometry zein2006 --L1 5 --frobnicate
expect_bad "bad digits" cusps --geometry zein2006 --L1 5 --digits many
# --threads is read ahead of the parser (the engine's threads start first): its bad values are
# still the parser's exit 2, in both spellings, and any valid count gives the same report.
for bad in 0 65 x -1 ""; do
  expect_bad "--threads '$bad'" cusps --geometry zein2006 --L1 5 --threads "$bad"
  expect_bad "--threads='$bad'" cusps --geometry zein2006 --L1 5 "--threads=$bad"
done
ref=$("$bin" cusps --geometry zein2006 --L1 5 --json --threads 1 | python3 -c 'import json,sys; o=json.load(sys.stdin); o.pop("timings_ms"); print(json.dumps(o, sort_keys=True))')
for t in "--threads=2" "--threads 3" "--threads 64"; do
  got=$("$bin" cusps --geometry zein2006 --L1 5 --json $t | python3 -c 'import json,sys; o=json.load(sys.stdin); o.pop("timings_ms"); print(json.dumps(o, sort_keys=True))')
  [ -n "$ref" ] && [ "$got" = "$ref" ] || { echo "FAIL: $t changed the report"; fail=1; }
done
expect_bad "unknown command" frobnicate
err=$("$bin" cusps --geometry zein2006 --L1 abc 2>&1 >/dev/null)
printf '%s' "$err" | grep -q "L1" || { echo "FAIL: message does not name L1: $err"; fail=1; }
# Numbers in a geometry file follow the JSON grammar: the message names the flag and the key.
for bad in 1.2.3 --5; do
  printf '{"a2": %s, "a3x": 0, "a3y": 10, "d1": 17.04, "d2": 16.54, "d3": 20.84}' "$bad" > "$tmp/num.json"
  expect_bad "number $bad in a geometry file" cusps --geometry "$tmp/num.json" --L1 5
  err=$("$bin" cusps --geometry "$tmp/num.json" --L1 5 2>&1 >/dev/null)
  printf '%s' "$err" | grep -q -- "--geometry" && printf '%s' "$err" | grep -q "a2" ||
    { echo "FAIL: number $bad: message does not name --geometry and a2: $err"; fail=1; }
done
printf '{"a2": 15.91, "a3x": 0, "a3y": 10, "d1": 17.04, "d2": 16.54, "d3": 20.84, "d3": 1}' > "$tmp/dup.json"
err=$("$bin" cusps --geometry "$tmp/dup.json" --L1 5 2>&1 >/dev/null); code=$?
[ $code -eq 2 ] && printf '%s' "$err" | grep -q 'duplicate key "d3"' || { echo "FAIL: duplicate key: exit $code, '$err'"; fail=1; }
err=$("$bin" cusps --geometry "$tmp/missing.json" --L1 5 2>&1 >/dev/null)
printf '%s' "$err" | grep -q "d3" || { echo "FAIL: message does not name d3: $err"; fail=1; }
# --limits (docs/limits.md): bad limits exit 2 naming --limits, an L1 outside its range exit 2
# naming --L1; the JSON keys of a bounded slice; without --limits none of them.
expect_flag() {
  local what="$1" flag="$2"; shift 2
  err=$("$bin" "$@" 2>&1 >/dev/null); code=$?
  if [ $code -ne 2 ] || ! printf '%s' "$err" | grep -q -- "$flag"; then
    echo "FAIL ($what): exit $code, message '$err' does not name $flag"; fail=1
  fi
}
expect_flag "limits 30..5" --limits cusps --geometry zein2006 --L1 14.98 --limits 30..5
expect_flag "limits -1..5" --limits cusps --geometry zein2006 --L1 14.98 --limits -1..5
expect_flag "limits L2 twice" "--limits L2" cusps --geometry zein2006 --L1 14.98 --limits L2=1..5,L2=2..6
expect_flag "limits malformed" --limits cusps --geometry zein2006 --L1 14.98 --limits 5-30
expect_flag "limits unknown leg" --limits cusps --geometry zein2006 --L1 14.98 --limits L4=1..2
expect_flag "limits inf lower" --limits cusps --geometry zein2006 --L1 14.98 --limits inf..5
expect_flag "limits empty" --limits cusps --geometry zein2006 --L1 14.98 --limits ""
expect_flag "L1 outside its range" --L1 cusps --geometry zein2006 --L1 14.98 --limits L1=15..30
expect_flag "L1 outside the common range" --L1 cusps --geometry zein2006 --L1 4 --limits 5..30
# The geometry file's "limits" applies without the flag; the flag overrides it.
printf '{"a2": "15.91", "a3x": "0", "a3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84", "limits": {"L1": ["15", "30"]}}' > "$tmp/lim.json"
expect_flag "L1 outside the file's range" --L1 cusps --geometry "$tmp/lim.json" --L1 14.98
"$bin" cusps --geometry "$tmp/lim.json" --L1 14.98 --limits L2=0..inf --json >/dev/null ||
  { echo "FAIL: --limits does not override the file's limits"; fail=1; }
"$bin" cusps --geometry zein2006 --L1 14.98 --limits L1=5..30,L2=0..2,L3=0..inf --json | python3 -c '
import json, sys
o = json.load(sys.stdin)
assert o["limits"] == {"L1": ["5", "30"], "L2": ["0", "2"], "L3": ["0", "inf"]}, o["limits"]
assert o["count"] == 6 and o["certified"] is True
n = 0
for c in o["cusps"]:
    inside = float(c["L2"]) <= 2
    assert c["within_limits"] is inside, c
    assert ("within_limits_reason" in c) == (not inside)
    n += inside
assert o["count_within_limits"] == n and 0 < n < 6, n
' || { echo "FAIL: --limits JSON keys"; fail=1; }
"$bin" cusps --geometry zein2006 --L1 14.98 --json | python3 -c '
import json, sys
o = json.load(sys.stdin)
assert "limits" not in o and "count_within_limits" not in o
assert all("within_limits" not in c for c in o["cusps"])' || { echo "FAIL: keys of --limits without it"; fail=1; }
# A cusp at a bound exactly (15/2,0,10,3,5,4 at L1 = 14: L2 = 4.9, L3 = 16.8): inside the closed
# ranges ending there, outside those just beside; the values printed at the digits asked.
for case in "L2=4.9..5 true" "L2=1..4.9 true" "L3=16.8..16.8 true" "L2=4.9000000000000000000000000000001..5 false" \
            "L3=1..16.799999999999999999999999999999 false"; do
  set -- $case
  "$bin" cusps --geometry 15/2,0,10,3,5,4 --L1 14 --limits "$1" --json | python3 -c '
import json, sys
o = json.load(sys.stdin)
c = o["cusps"][0]
assert c["within_limits"] is (sys.argv[1] == "true"), c
assert o["certified"] is True and c["L2"] == "4.90000000000000", c
' "$2" || { echo "FAIL: a cusp at the bound, --limits $1"; fail=1; }
done
out=$("$bin" cusps --geometry zein2006 --L1 14.98 --limits L2=0..2)
printf '%s' "$out" | grep -q "cusps within the limits L2 in \[0, 2\]" && printf '%s' "$out" | grep -q "inside" ||
  { echo "FAIL: the table with --limits: $out"; fail=1; }
"$bin" cusps --geometry zein2006 --L1 14.98 | grep -q "inside\|within the limits" && { echo "FAIL: the table without --limits mentions limits"; fail=1; }
exit $fail
