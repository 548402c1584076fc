#!/usr/bin/env bash
# The command contract of `cuspidal design` (issues 9 and 24), checked from outside: the counts
# it claims at rational critical values and inside its intervals against `cuspidal cusps`, the
# included/excluded ends, --timeout (stopped_by_time, what is undecided), SIGINT and SIGTERM
# within a second, and exit status 2 for bad flags.
set -u
bin="$1"; src="$2"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# The isosceles design: a cusp reaches a zero leg at L1 = 15 and 18, where the count is 1.
"$bin" design --geometry 12,6,8,6,5,5 --json --no-progress >"$tmp/d.json" || { echo "FAIL: design exited $?"; exit 1; }
python3 - "$tmp/d.json" "$bin" <<'EOF' || { echo "FAIL: design against cusps"; fail=1; }
import json, subprocess, sys
from fractions import Fraction as F
o = json.load(open(sys.argv[1])); exe = sys.argv[2]
for k in ["certified", "interrupted", "stopped_by_time", "events_undecided", "undecided", "intervals", "transitions"]:
    assert k in o, "missing key " + k
assert o["stopped_by_time"] is False and o["interrupted"] is False
def cusps(x):
    r = json.loads(subprocess.run([exe, "cusps", "--geometry", "12,6,8,6,5,5", "--L1", x, "--json"],
                                  capture_output=True, text=True, check=True).stdout)
    assert r["certified"], x
    return r["count"]
def claimed(x):
    x = F(x)
    for iv in o["intervals"]:
        lo = F(iv["L1_low"]); hi = None if iv["L1_high"] == "inf" else F(iv["L1_high"])
        if (lo < x or (lo == x and iv["L1_low_included"])) and (hi is None or x < hi or (x == hi and iv["L1_high_included"])):
            return iv["count"]
    return None
for x in ["15", "18", "14.9", "15.1", "17.5", "18.5", "10", "30"]:
    assert claimed(x) == cusps(x), (x, claimed(x), cusps(x))
assert claimed("15") == 1 and claimed("18") == 1
for iv in o["intervals"]:
    for k in ["L1_low_included", "L1_high_included", "count_holds_everywhere", "undecided_at"]:
        assert k in iv, "missing interval key " + k
EOF

# --timeout: the run stops and says what is undecided (exit 0, stopped_by_time).
"$bin" design --geometry zein2006 --json --no-progress --timeout 1 >"$tmp/t.json" 2>"$tmp/t.err"; rc=$?
[ $rc -eq 0 ] || { echo "FAIL: --timeout 1 exited $rc"; fail=1; }
python3 - "$tmp/t.json" <<'EOF' || { echo "FAIL: --timeout output"; fail=1; }
import json, sys
o = json.load(open(sys.argv[1]))
assert o["stopped_by_time"] is True and o["certified"] is False
assert o["undecided"], "nothing listed as undecided"
EOF

# The sampled sweep's --timeout the same way (a watcher sets the flag it polls).
"$bin" sweep --geometry zein2006 --from 0.05 --to 40 --slices 400 --timeout 1 --json --no-progress >"$tmp/st.json" 2>/dev/null; rc=$?
[ $rc -eq 0 ] || { echo "FAIL: sweep --slices --timeout 1 exited $rc"; fail=1; }
python3 -c "import json,sys; o=json.load(open(sys.argv[1])); assert o['stopped_by_time'] is True and o['interrupted'] is False" \
  "$tmp/st.json" || { echo "FAIL: sweep --slices --timeout: JSON"; fail=1; }

# SIGINT and SIGTERM: the run stops within a second and reports what it did.
for sig in INT TERM; do
  "$bin" design --geometry zein2006 --json --no-progress >"$tmp/s.json" 2>/dev/null &
  pid=$!
  sleep 2
  t0=$(date +%s%N)
  kill -$sig $pid
  wait $pid; rc=$?
  t1=$(date +%s%N)
  ms=$(( (t1 - t0) / 1000000 ))
  [ $rc -eq 130 ] || { echo "FAIL: SIG$sig: exit $rc, expected 130"; fail=1; }
  [ $ms -lt 1500 ] || { echo "FAIL: SIG$sig: took $ms ms to stop"; fail=1; }
  python3 -c "import json,sys; o=json.load(open(sys.argv[1])); assert o['interrupted'] is True and o['certified'] is False" \
    "$tmp/s.json" || { echo "FAIL: SIG$sig: JSON"; fail=1; }
  echo "SIG$sig stopped design in $ms ms"
done

# The route: a flat platform takes Whitney's route in design as in cusps, whatever --route says;
# a design that cannot be classified (congruent) names the sampled route as its fallback.
for cmd in "design --geometry 12,5,0,6,4,2 --route paper --json --no-progress" \
           "cusps --geometry 12,5,0,6,4,2 --L1 10 --route paper --json"; do
  # shellcheck disable=SC2086
  "$bin" $cmd >"$tmp/r.json" 2>/dev/null
  python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['route'] == 'whitney-pose-map'" "$tmp/r.json" \
    || { echo "FAIL: $cmd: not Whitney's route"; fail=1; }
done
"$bin" design --geometry 5,16/5,12/5,5,3,4 --json --no-progress >"$tmp/c.json" 2>/dev/null
python3 -c "import json,sys; o=json.load(open(sys.argv[1])); assert not o['certified'] and 'method sample' in o['fallback']" \
  "$tmp/c.json" || { echo "FAIL: a congruent design does not name the fallback"; fail=1; }

# Bad flags: exit 2 naming the flag.
for args in "--timeout -1" "--timeout x" "--timeout 1e9999" "--threads 0" "--digits 0"; do
  # shellcheck disable=SC2086
  "$bin" design --geometry 12,6,8,6,5,5 $args >/dev/null 2>"$tmp/e"; rc=$?
  flag=${args%% *}
  [ $rc -eq 2 ] || { echo "FAIL: design $args exited $rc"; fail=1; }
  grep -q -- "$flag" "$tmp/e" || { echo "FAIL: design $args: message does not name $flag"; cat "$tmp/e"; fail=1; }
done

# Joint limits (docs/limits.md, "Over L1"): the counts are of the cusps inside the limits, against
# `cuspidal cusps` filtered by the cusps' own L2 and L3; L1's range closes the run; the JSON keys.
"$bin" design --geometry 12,6,8,6,5,5 --limits L1=1..30,L2=2..8,L3=3..9 --json --no-progress >"$tmp/l.json" \
  || { echo "FAIL: design --limits exited $?"; fail=1; }
python3 - "$tmp/l.json" "$bin" <<'EOF2' || { echo "FAIL: design --limits against cusps"; fail=1; }
import json, subprocess, sys
from fractions import Fraction as F
o = json.load(open(sys.argv[1])); exe = sys.argv[2]
for k in ["limits", "cusps_within_limits", "intervals", "transitions", "critical_polynomials"]:
    assert k in o, "missing key " + k
assert o["limits"] == {"L1": ["1", "30"], "L2": ["2", "8"], "L3": ["3", "9"]}, o["limits"]
assert o["from"] == "1" and o["to"] == "30", (o["from"], o["to"])
assert all("transition_kind" in t for t in o["transitions"])
kinds = {p["kind"] for p in o["critical_polynomials"]}
assert {"limit:L1=1", "limit:L1=30", "limit:L2=2", "limit:L2=8", "limit:L3=3", "limit:L3=9"} <= kinds, kinds
def within(x):
    r = json.loads(subprocess.run([exe, "cusps", "--geometry", "12,6,8,6,5,5", "--L1", x, "--json"],
                                  capture_output=True, text=True, check=True).stdout)
    assert r["certified"], x
    return sum(1 for c in r["cusps"] if 2 < float(c["L2"]) < 8 and 3 < float(c["L3"]) < 9)
def claimed(x):
    x = F(x)
    for iv in o["intervals"]:
        lo = F(iv["L1_low"]); hi = F(iv["L1_high"])
        if (lo < x or (lo == x and iv["L1_low_included"])) and (x < hi or (x == hi and iv["L1_high_included"])):
            return iv["count"]
    return None
assert o["intervals"][0]["L1_low"] == "1" and o["intervals"][-1]["L1_high"] == "30"
for iv in o["intervals"]:
    if iv["L1_low"] == iv["L1_high"]:
        continue
    lo, hi = F(iv["L1_low"]), F(iv["L1_high"])
    x = lo + (hi - lo) / 3
    x = str(F(round(x * 10**9), 10**9))
    assert claimed(x) == within(x), (x, claimed(x), within(x))
EOF2
# design --limits and cusps --limits count the same at every rational L1 design counts on its own
# (its rational critical values and the ends of L1's range), where the flat platform on a collinear
# base has aligned cusps exactly on a bound (L2 = 2 at L1 = 4 and 8): one judgement, not two.
box="L1=4..12,L2=2..30,L3=1..11"
"$bin" design --geometry 12,5,0,6,4,2 --limits "$box" --json --no-progress >"$tmp/b.json" \
  || { echo "FAIL: design --limits $box exited $?"; fail=1; }
python3 - "$tmp/b.json" "$bin" "$box" <<'EOF2' || { echo "FAIL: design --limits against cusps --limits"; fail=1; }
import json, subprocess, sys
from fractions import Fraction as F
o = json.load(open(sys.argv[1])); exe, box = sys.argv[2], sys.argv[3]
points = {}
for iv in o["intervals"]:
    if iv["L1_low"] == iv["L1_high"] and iv["certified"]:
        points[iv["L1_low"]] = iv["count"]
    for c in iv["critical_values_inside"]:
        if c["L1_low"] == c["L1_high"] and c["certified_at_event"]:
            points[c["L1_low"]] = c["count_at_event"]
bounds = [F(2), F(30), F(1), F(11)]
on_bound = 0
for x, count in sorted(points.items(), key=lambda p: F(p[0])):
    r = json.loads(subprocess.run([exe, "cusps", "--geometry", "12,5,0,6,4,2", "--L1", x, "--limits", box, "--json"],
                                  capture_output=True, text=True, check=True).stdout)
    assert r["certified"], x
    assert r["count_within_limits"] == count, (x, count, r["count_within_limits"])
    if any(abs(F(c[k]) - b) < F(1, 10**12) for c in r["cusps"] for k in ("L2", "L3") for b in bounds):
        on_bound += 1
assert {"4", "8", "12"} <= set(points), sorted(points)
assert on_bound >= 2, on_bound
EOF2
# --limits 0..inf: the counts and critical values of a run without limits.
"$bin" sweep --geometry zein2006b --from 2 --to 3 --json --no-progress >"$tmp/n.json"
"$bin" sweep --geometry zein2006b --from 2 --to 3 --limits 0..inf --json --no-progress >"$tmp/z.json"
python3 - "$tmp/n.json" "$tmp/z.json" <<'EOF2' || { echo "FAIL: --limits 0..inf differs from no limits"; fail=1; }
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert "limits" not in a and "cusps_within_limits" not in a
for k in ["intervals", "critical_values", "critical_polynomials", "gaps", "certified"]:
    assert a[k] == b[k], k
assert [{k: v for k, v in t.items() if k != "transition_kind"} for t in b["transitions"]] == a["transitions"]
EOF2
# Bad limits exit 2 naming --limits; the sampled route refuses limits.
for args in "design --geometry zein2006 --limits 3..1" "design --geometry zein2006 --limits L4=1..2" \
            "design --geometry zein2006 --limits L2=x..3" "design --geometry zein2006 --limits L1=5..5" \
            "sweep --geometry zein2006 --from 1 --to 4 --limits L1=5..30" \
            "sweep --geometry zein2006 --from 1 --to 4 --method sample --limits L2=1..30" \
            "sweep --geometry zein2006 --from 1 --to 4 --slices 3 --limits 0..inf"; do
  # shellcheck disable=SC2086
  "$bin" $args >/dev/null 2>"$tmp/e"; rc=$?
  [ $rc -eq 2 ] || { echo "FAIL: $args exited $rc"; fail=1; }
  grep -q -- "--limits" "$tmp/e" || { echo "FAIL: $args: message does not name --limits"; cat "$tmp/e"; fail=1; }
done
# A geometry file's limits are the run's when --limits is absent (and refused by the sampled route).
printf '{"a2": "12", "a3x": "6", "a3y": "8", "d1": "6", "d2": "5", "d3": "5", "limits": {"L2": ["2", "8"]}}' >"$tmp/g.json"
"$bin" design --geometry "$tmp/g.json" --json --no-progress >"$tmp/f.json" 2>/dev/null
python3 -c "import json,sys; o=json.load(open(sys.argv[1])); assert o['limits'] == {'L2': ['2', '8']}" "$tmp/f.json" \
  || { echo "FAIL: the geometry file's limits were not used"; fail=1; }
"$bin" sweep --geometry "$tmp/g.json" --from 1 --to 4 --method sample >/dev/null 2>"$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--limits" "$tmp/e" || { echo "FAIL: sample with the file's limits: exit $rc"; fail=1; }
# design --csv: one row per interval, the same ends, counts and certificates as the JSON (the
# decimal column equal to the exact one as numbers); --json with --csv exits 2 naming --csv.
"$bin" design --geometry 12,6,8,6,5,5 --csv --threads 2 > "$tmp/d.csv" || { echo "FAIL: design --csv"; fail=1; }
"$bin" design --geometry 12,6,8,6,5,5 --json --threads 2 > "$tmp/d.json" || { echo "FAIL: design --json"; fail=1; }
python3 - "$tmp/d.csv" "$tmp/d.json" <<'EOF2' || { echo "FAIL: design --csv against --json"; fail=1; }
import csv, json, sys
from fractions import Fraction
rows = list(csv.DictReader(open(sys.argv[1])))
ivs = json.load(open(sys.argv[2]))["intervals"]
assert len(rows) == len(ivs) > 3, (len(rows), len(ivs))
for r, iv in zip(rows, ivs):
    assert r["L1_low_exact"] == iv["L1_low"] and r["L1_high_exact"] == iv["L1_high"], (r, iv)
    assert abs(float(r["L1_low"]) - float(Fraction(iv["L1_low"]))) <= 1e-12 * max(1, float(Fraction(iv["L1_low"])))
    assert r["L1_low_included"] == str(iv["L1_low_included"]).lower() and r["certified"] == str(iv["certified"]).lower()
    assert (r["count"] == str(iv["count"])) if iv["certified"] else r["count"] == ""
EOF2
"$bin" design --geometry 12,6,8,6,5,5 --csv --json > /dev/null 2> "$tmp/e"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--csv" "$tmp/e" || { echo "FAIL: --csv with --json: exit $rc"; fail=1; }
exit $fail
