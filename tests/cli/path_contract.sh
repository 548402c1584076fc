#!/usr/bin/env bash
# Contract of `cuspidal path` checked from outside: JSON keys and types for zein2006 at a point
# of the 4-mode region of L1 = 14.98, the ends of every path against `cuspidal dk --json`, every
# vertex's pose against its joint values (Python, double precision), the figure and the
# animation files, a --free-L1 path at (27, 30.857, 2.787), and exit status 2 naming the flag for bad
# input.
#   usage: path_contract.sh <cuspidal binary> <source dir>
set -u
BIN="$1"
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
bad() { echo "path_contract: FAIL: $*"; fail=1; }

P=14.98,21.978,23.832
"$BIN" dk --geometry zein2006 --L $P --json >"$tmp/dk.json" || bad "dk failed"
if ! "$BIN" path --geometry zein2006 --L $P --from-mode 1 --json --plot "$tmp/p.svg" --animate "$tmp/a.svg" \
    >"$tmp/out.json" 2>"$tmp/err"; then
  bad "path --json exited non-zero: $(cat "$tmp/err")"
fi
python3 - "$tmp/out.json" "$tmp/dk.json" <<'PY' || fail=1
import json, math, sys
d = json.load(open(sys.argv[1]))
dk = json.load(open(sys.argv[2]))
err = []
for k in ("geometry", "L", "from_mode", "paths", "unreachable"):
    if k not in d: err.append("missing key " + k)
if not err:
    g = {k: float(v) for k, v in d["geometry"].items()}
    p = (g["d1"]**2 + g["d3"]**2 - g["d2"]**2) / (2 * g["d1"])
    q = math.sqrt(g["d3"]**2 - p * p)
    def legs(L1, t, a):
        b1 = (L1 * math.cos(t), L1 * math.sin(t))
        b2 = (b1[0] + g["d1"] * math.cos(a), b1[1] + g["d1"] * math.sin(a))
        b3 = (b1[0] + p * math.cos(a) - q * math.sin(a), b1[1] + p * math.sin(a) + q * math.cos(a))
        return math.hypot(b2[0] - g["a2"], b2[1]), math.hypot(b3[0] - g["a3x"], b3[1] - g["a3y"])
    def gap(a, b): return abs(math.remainder(a - b, 2 * math.pi))
    n = len(dk["poses"])
    if d["L"] != ["14.98", "21.978", "23.832"]: err.append("L %r" % d["L"])
    if d["from_mode"] != 1: err.append("from_mode")
    seen = sorted([x["to_mode"] for x in d["paths"]] + [x["mode"] for x in d["unreachable"]])
    if seen != [m for m in range(1, n + 1) if m != 1]: err.append("modes covered %r" % seen)
    if not d["paths"]: err.append("no path from mode 1")
    for x in d["unreachable"]:
        if not isinstance(x["certified"], bool) or not x["reason"]: err.append("unreachable entry %r" % x)
    for path in d["paths"]:
        for k in ("to_mode", "certified", "cusps_encircled", "min_abs_det_normalized", "vertices"):
            if k not in path: err.append("path lacks " + k)
        if path["certified"] is not True: err.append("a path in paths is not certified")
        if not (isinstance(path["min_abs_det_normalized"], (int, float)) and 0 < path["min_abs_det_normalized"] <= 1):
            err.append("min_abs_det_normalized %r" % path["min_abs_det_normalized"])
        v = path["vertices"]
        if [v[0]["L1"], v[0]["L2"], v[0]["L3"]] != d["L"] or [v[-1]["L1"], v[-1]["L2"], v[-1]["L3"]] != d["L"]:
            err.append("the loop does not start and end at L")
        for x in v:
            L2, L3 = legs(float(x["L1"]), float(x["theta1"]), float(x["alpha"]))
            if abs(L2 - float(x["L2"])) > 1e-8 or abs(L3 - float(x["L3"])) > 1e-8:
                err.append("vertex pose %r does not give its joint values (%g, %g)" % (x, L2, L3))
        for end, mode in ((v[0], 1), (v[-1], path["to_mode"])):
            pose = dk["poses"][mode - 1]
            if gap(float(end["theta1"]), float(pose["theta1"])) + gap(float(end["alpha"]), float(pose["alpha"])) > 1e-9:
                err.append("end pose %r is not dk pose %d" % (end, mode))
for e in err: print("path_contract: FAIL:", e)
sys.exit(1 if err else 0)
PY
grep -q "<svg" "$tmp/p.svg" 2>/dev/null || bad "--plot wrote no SVG"
grep -q "<animate" "$tmp/a.svg" 2>/dev/null || bad "--animate wrote no animated SVG"

# --free-L1: zein2006 (27, 30.857, 2.787), modes 1 -> 3 (same sign): not a certified path in the
# slice, a certified path changing L1 with the flag.
F=27,30.857,2.787
"$BIN" path --geometry zein2006 --L $F --from-mode 1 --to-mode 3 --json >"$tmp/fixed.json" || bad "path (fixed L1) failed"
"$BIN" path --geometry zein2006 --L $F --from-mode 1 --to-mode 3 --free-L1 --json >"$tmp/free.json" || bad "path --free-L1 failed"
python3 - "$tmp/fixed.json" "$tmp/free.json" <<'PY' || fail=1
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
err = []
if a["paths"] or [u["certified"] for u in a["unreachable"]] != [False]: err.append("fixed L1: %r" % a["unreachable"])
if len(b["paths"]) != 1 or b["unreachable"]: err.append("free L1: no single path")
else:
    p = b["paths"][0]
    if not (p["certified"] and p["changes_L1"] and p["to_mode"] == 3 and p.get("via_L1")): err.append("free path %r" % p.get("via_L1"))
    if set(v["L1"] for v in p["vertices"]) != {"27", p.get("via_L1")}: err.append("vertex slices")
    v = p["vertices"]
    if [v[0]["L1"], v[0]["L2"], v[0]["L3"]] != b["L"] or [v[-1]["L1"], v[-1]["L2"], v[-1]["L3"]] != b["L"]: err.append("ends")
for e in err: print("path_contract: FAIL:", e)
sys.exit(1 if err else 0)
PY

# min |det J| (normalised) of a certified path is a positive number (it read 0 at (30, 30, 30), a
# NaN row norm of J in one step), also in the text form.
"$BIN" path --geometry zein2006 --L 30,30,30 --from-mode 1 --to-mode 3 --json >"$tmp/b.json" 2>"$tmp/err" ||
  bad "path at (30, 30, 30) exited non-zero: $(cat "$tmp/err")"
python3 - "$tmp/b.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
ps = d["paths"]
if len(ps) != 1 or not ps[0]["certified"]: print("path_contract: FAIL: (30, 30, 30) 1 -> 3 not one certified path"); sys.exit(1)
m = ps[0]["min_abs_det_normalized"]
if not (isinstance(m, (int, float)) and 0 < m <= 1): print("path_contract: FAIL: (30, 30, 30) min_abs_det_normalized %r" % m); sys.exit(1)
PY
"$BIN" path --geometry zein2006 --L 30,30,30 --from-mode 1 --to-mode 3 | grep -q "(normalised) >= 0," &&
  bad "(30, 30, 30): the text form says >= 0"

# Bad input: exit 2 and the flag named.
check2() {
  local flag="$1"; shift
  err=$("$BIN" path "$@" 2>&1 >/dev/null); code=$?
  [ $code -eq 2 ] && printf '%s' "$err" | grep -q -- "$flag" || bad "'$*': exit $code, '$err' (expected 2 naming $flag)"
}
check2 --from-mode --geometry zein2006 --L $P --from-mode 5
check2 --from-mode --geometry zein2006 --L $P --from-mode 0
check2 --from-mode --geometry zein2006 --L $P --from-mode two
check2 --to-mode --geometry zein2006 --L $P --from-mode 1 --to-mode 9
check2 --to-mode --geometry zein2006 --L $P --from-mode 2 --to-mode 2
check2 --L --geometry zein2006 --L 14.98,21.978 --from-mode 1
check2 --L --geometry zein2006 --L 14.98,abc,23.832 --from-mode 1
check2 --from-mode --geometry zein2006 --L $P
check2 --plot --geometry zein2006 --L $P --from-mode 1 --plot out.pdf
check2 --animate --geometry zein2006 --L $P --from-mode 1 --animate out.png
# A joint point on the singular curve: legs 2 and 3 through A1 (concurrent leg lines), exact.
check2 --L --geometry 10,0,-10,40,50,30 --L 50,20,30 --from-mode 1
# Self-motion points of congruent designs (the base congruent to the platform, equal legs): a
# continuum of assembly modes, so no mode numbers; exit 2 naming --L and saying why.
for args in "5,16/5,12/5,5,3,4 9,9,9" "6,3,4,6,5,5 7,7,7" "13,144/13,60/13,13,5,12 7,7,7"; do
  set -- $args
  check2 --L --geometry "$1" --L "$2" --from-mode 1 --to-mode 2
  "$BIN" path --geometry "$1" --L "$2" --from-mode 1 --to-mode 2 2>&1 >/dev/null | grep -q "self-motion" ||
    bad "$1 at $2: the message does not say self-motion"
done
# Near the self-motion point: an ordinary answer (exit 0, the modes numbered).
"$BIN" path --geometry 5,16/5,12/5,5,3,4 --L 9,9,9.001 --from-mode 1 --json >"$tmp/near.json" 2>"$tmp/err" ||
  bad "near the self-motion point: exit non-zero: $(cat "$tmp/err")"
python3 -c "import json,sys; d=json.load(open('$tmp/near.json')); sys.exit(0 if d['modes'] >= 2 else 1)" ||
  bad "near the self-motion point: fewer than two modes"

# Joint limits (docs/limits.md): zein2006 at (14.98, 17.106, 18.792), mode 2 -> 3. Inside
# L2 <= 35 a certified path, every vertex and the reported leg ranges inside the box, the
# tracker's leg enclosures around the ranges; inside L2 <= 30 not joined, with the reason.
Q=14.98,17.106,18.792
"$BIN" path --geometry zein2006 --L $Q --from-mode 2 --to-mode 3 --limits L2=0..35 --json --plot "$tmp/lim.svg" \
  >"$tmp/lim.json" 2>"$tmp/err" || bad "path --limits exited non-zero: $(cat "$tmp/err")"
"$BIN" path --geometry zein2006 --L $Q --from-mode 2 --to-mode 3 --limits L2=0..30 --json >"$tmp/lim30.json" \
  2>"$tmp/err" || bad "path --limits L2=0..30 exited non-zero: $(cat "$tmp/err")"
"$BIN" path --geometry zein2006 --L $Q --from-mode 2 --to-mode 3 --json >"$tmp/nolim.json" 2>"$tmp/err" ||
  bad "path without limits exited non-zero: $(cat "$tmp/err")"
python3 - "$tmp/lim.json" "$tmp/lim30.json" "$tmp/nolim.json" <<'PY' || fail=1
import json, sys
from fractions import Fraction as F
d, d30, free = (json.load(open(f)) for f in sys.argv[1:4])
err = []
if d.get("limits") != {"L2": ["0", "35"]}: err.append("limits %r" % d.get("limits"))
if len(d["paths"]) != 1: err.append("L2 <= 35: %d paths" % len(d["paths"]))
for p in d["paths"]:
    for k in ("within_limits", "leg_ranges", "leg_enclosures"):
        if k not in p: err.append("path lacks " + k)
    if p.get("within_limits") is not True: err.append("within_limits %r" % p.get("within_limits"))
    for x in p["vertices"]:
        if not F(0) <= F(x["L2"]) <= F(35): err.append("vertex L2 = %s outside [0, 35]" % x["L2"])
    for i, leg in enumerate(("L1", "L2", "L3")):
        lo, hi = (F(t) for t in p["leg_ranges"][leg])
        vs = [F(x[leg]) for x in p["vertices"]]
        if (lo, hi) != (min(vs), max(vs)): err.append("leg_ranges %s %r, vertices [%s, %s]" % (leg, p["leg_ranges"][leg], min(vs), max(vs)))
        elo, ehi = (F(t) for t in p["leg_enclosures"][leg])
        if not (elo <= lo and hi <= ehi): err.append("leg_enclosures %s %r do not hold %r" % (leg, p["leg_enclosures"][leg], p["leg_ranges"][leg]))
    if F(p["leg_ranges"]["L2"][1]) > 35: err.append("L2 range beyond 35")
if d30["paths"]: err.append("L2 <= 30: a path")
u = d30["unreachable"]
if len(u) != 1 or u[0]["certified"] is not False or u[0].get("joined_without_limits") is not True or "L2 up to" not in u[0]["reason"]:
    err.append("L2 <= 30: unreachable %r" % u)
if d30["certified"] is not False: err.append("L2 <= 30: certified")
# without limits: none of the keys of the bounded robot
if "limits" in free or any(k in p for p in free["paths"] for k in ("within_limits", "leg_ranges", "leg_enclosures")):
    err.append("keys of --limits without --limits")
if free["paths"] and max(F(x["L2"]) for x in free["paths"][0]["vertices"]) <= 35:
    err.append("the path without limits keeps L2 <= 35: the box does not test the mask")
for e in err: print("path_contract: FAIL:", e)
sys.exit(1 if err else 0)
PY
grep -q "joint limits: L2 in \[0, 35\]" "$tmp/lim.svg" || bad "the figure does not draw the joint limits"
# With limits a third panel: the legs along the path, each labelled with its exact range (the
# JSON's leg_ranges), and the bound L2 = 35 drawn across it.
python3 - "$tmp/lim.json" "$tmp/lim.svg" <<'PY' || fail=1
import json, sys
d, svg = json.load(open(sys.argv[1])), open(sys.argv[2], encoding="utf-8").read()
err = []
if ">Legs along the path, mode 2 \u2192 3<" not in svg: err.append("no panel of the legs along the path")
for leg, sub in (("L1", "\u2081"), ("L2", "\u2082"), ("L3", "\u2083")):
    lo, hi = d["paths"][0]["leg_ranges"][leg]
    if ">L%s in [%s, %s]<" % (sub, lo, hi) not in svg: err.append("no legend of %s in [%s, %s]" % (leg, lo, hi))
if ">L\u2082 limits [0, 35]<" not in svg: err.append("the legs panel does not draw L2's bound")
for e in err: print("path_contract: FAIL:", e)
sys.exit(1 if err else 0)
PY
# The geometry file's "limits", and --limits overriding it.
printf '{"a2": "15.91", "a3x": "0", "a3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84", "limits": {"L2": ["0", "30"]}}' >"$tmp/g.json"
"$BIN" path --geometry "$tmp/g.json" --L $Q --from-mode 2 --to-mode 3 | grep -q "limits: L2 in \[0, 30\]" ||
  bad "the geometry file's limits are not used"
"$BIN" path --geometry "$tmp/g.json" --L $Q --from-mode 2 --to-mode 3 --limits L2=0..35 | grep -q "mode 2 -> 3: certified path" ||
  bad "--limits does not override the geometry file's"
# Bad limits: exit 2 naming --limits; a joint point outside them: exit 2 naming --L.
for spec in 30..5 -1..5 L4=1..2 abc "L2=1..2,L2=3..4" ""; do
  check2 --limits --geometry zein2006 --L $Q --from-mode 2 --limits "$spec"
done
check2 --L --geometry zein2006 --L $Q --from-mode 2 --limits L2=0..17
check2 --L --geometry zein2006 --L $Q --from-mode 2 --limits L1=15..20
[ $fail -eq 0 ] && echo "path_contract: all checks passed"
exit $fail
