#!/usr/bin/env bash
# Contract of `cuspidal dk` checked from outside: JSON keys and types, the 6 assembly modes of
# zein2006 at L = (14.98, 15.38, 12), exit status 2 with a message naming the field for bad
# input.   usage: dk_contract.sh <cuspidal binary> <source dir>
set -u
BIN="$1"
SRC="${2:-.}"
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

note() { echo "dk_contract: $*"; }
bad() { note "FAIL: $*"; fail=1; }

# 1. The reference point, JSON.
if ! "$BIN" dk --geometry zein2006 --L 14.98,15.38,12 --json >"$tmp/out.json" 2>"$tmp/err"; then
  bad "dk --json exited non-zero: $(cat "$tmp/err")"
fi
python3 - "$tmp/out.json" <<'PY' || fail=1
import json, sys, re
from fractions import Fraction
d = json.load(open(sys.argv[1]))
errors = []
for k in ("count", "on_singular_curve", "self_motion", "poses", "certified", "geometry", "L", "notes"):
    if k not in d: errors.append("missing key " + k)
if not errors:
    if d["count"] != 6: errors.append("count %r != 6" % d["count"])
    if d["self_motion"] is not False or "self_motion_reason" in d: errors.append("self_motion should be false, no reason")
    if not isinstance(d["on_singular_curve"], bool) or d["on_singular_curve"]: errors.append("on_singular_curve should be false")
    if d["certified"] is not True: errors.append("certified should be true")
    if len(d["poses"]) != d["count"]: errors.append("poses length != count")
    if d["L"] != ["14.98", "15.38", "12"]: errors.append("L echoed as %r" % d["L"])
    for k in ("a2", "a3x", "a3y", "d1", "d2", "d3"):
        if k not in d["geometry"]: errors.append("geometry lacks " + k)
    num = re.compile(r"^-?\d+(\.\d+)?(e-?\d+)?$")
    frac = re.compile(r"^-?\d+/\d+$")
    last = None
    a2, a3x, a3y, d1, d2, d3 = 15.91, 0.0, 10.0, 17.04, 16.54, 20.84
    L = (14.98, 15.38, 12.0)
    for i, p in enumerate(d["poses"]):
        for k in ("theta1", "alpha", "B1", "B2", "B3", "t1_interval", "multiplicity"):
            if k not in p: errors.append("pose %d lacks %s" % (i, k))
        if errors: break
        for k in ("theta1", "alpha"):
            if not isinstance(p[k], str) or not num.match(p[k]): errors.append("pose %d %s not a decimal string: %r" % (i, k, p[k]))
        B = []
        for k in ("B1", "B2", "B3"):
            v = p[k]
            if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, str) and num.match(x) for x in v)):
                errors.append("pose %d %s not [x, y] decimal strings: %r" % (i, k, v)); continue
            B.append((float(v[0]), float(v[1])))
        lo, hi = p["t1_interval"]
        if not (frac.match(lo) and frac.match(hi)): errors.append("pose %d t1_interval not p/q: %r" % (i, p["t1_interval"]))
        else:
            import math
            t = math.tan(float(p["theta1"]) / 2)
            if not (Fraction(lo) <= Fraction(hi)): errors.append("pose %d t1_interval reversed" % i)
            if not (float(Fraction(lo)) - 1e-9 <= t <= float(Fraction(hi)) + 1e-9): errors.append("pose %d theta1 outside t1_interval" % i)
            if last is not None and Fraction(lo) <= last: errors.append("t1 intervals not disjoint/sorted at pose %d" % i)
            last = Fraction(hi)
        if p["multiplicity"] != 1: errors.append("pose %d multiplicity %r" % (i, p["multiplicity"]))
        if len(B) == 3:
            A = [(0.0, 0.0), (a2, 0.0), (a3x, a3y)]
            for j in range(3):
                r = math.hypot(B[j][0] - A[j][0], B[j][1] - A[j][1])
                if abs(r - L[j]) > 1e-9: errors.append("pose %d leg %d length %r" % (i, j + 1, r))
            for (j, k, dd) in ((0, 1, d1), (1, 2, d2), (2, 0, d3)):
                if abs(math.hypot(B[j][0] - B[k][0], B[j][1] - B[k][1]) - dd) > 1e-9: errors.append("pose %d side %d%d" % (i, j + 1, k + 1))
if errors:
    print("dk_contract: FAIL: " + "; ".join(errors)); sys.exit(1)
PY

# 2. The table form runs and says 6.
if ! "$BIN" dk --geometry zein2006 --L 14.98,15.38,12 >"$tmp/table" 2>&1; then bad "table form exited non-zero"; fi
grep -q "assembly modes: 6" "$tmp/table" || bad "table does not report 6 assembly modes"

# 3. Flat platform and a fraction input run (exit 0, certified JSON).
"$BIN" dk --geometry zein2006b --L 2,11/5,1.7 --json >"$tmp/flat.json" 2>"$tmp/err" || bad "zein2006b exited non-zero: $(cat "$tmp/err")"
python3 -c "import json,sys; d=json.load(open('$tmp/flat.json')); sys.exit(0 if d['certified'] and d['count']==len(d['poses']) else 1)" ||
  bad "zein2006b output not certified/consistent"

# 4. Self-motion points (a base congruent to the platform, L1 = L2 = L3): self_motion true with its
# reason, count -1, no poses, on_singular_curve true (every pose of a self-motion is singular),
# certified (an exact decision); the points near them answered as usual.
for args in "5,16/5,12/5,5,3,4 9,9,9 1" "6,3,4,6,5,5 7,7,7 1" "13,144/13,60/13,13,5,12 7,7,7 1" \
            "5,16/5,12/5,5,3,4 9,9,9.000001 0" "5,16/5,12/5,5,3,4 9.001,9,9 0" "6,3,4,6,5,5 7,7.0001,7 0" \
            "5,16/5,-12/5,5,3,4 9,9,9 0"; do
  set -- $args
  "$BIN" dk --geometry "$1" --L "$2" --json >"$tmp/sm.json" 2>"$tmp/err" || { bad "dk $1 at $2 exited non-zero"; continue; }
  python3 - "$tmp/sm.json" "$3" "$1 at $2" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1])); want = sys.argv[2] == "1"; where = sys.argv[3]
err = []
if d.get("self_motion") is not want: err.append("self_motion %r" % d.get("self_motion"))
if d["certified"] is not True: err.append("not certified")
if want:
    if d["count"] != -1 or d["poses"]: err.append("count %r, %d poses" % (d["count"], len(d["poses"])))
    if d["on_singular_curve"] is not True: err.append("on_singular_curve should be true")
    if "infinitely many" not in d.get("self_motion_reason", ""): err.append("reason %r" % d.get("self_motion_reason"))
else:
    if d["count"] != len(d["poses"]) or d["count"] < 0: err.append("count %r" % d["count"])
    if "self_motion_reason" in d: err.append("a reason without a self-motion")
for e in err: print("dk_contract: FAIL: %s: %s" % (where, e))
sys.exit(1 if err else 0)
PY
done
"$BIN" dk --geometry 6,3,4,6,5,5 --L 7,7,7 | grep -q "assembly modes: infinitely many (a self-motion)" ||
  bad "the table does not say self-motion"

# 5. Bad input: exit status 2 and a message naming the field.
expect_bad() {  # expect_bad <field regex> args...
  local field="$1"; shift
  "$BIN" dk "$@" >"$tmp/o" 2>"$tmp/e"
  local rc=$?
  if [ "$rc" -ne 2 ]; then bad "'$*' exited $rc, expected 2"; return; fi
  grep -Eq -e "$field" "$tmp/e" || bad "'$*': message does not name $field: $(cat "$tmp/e")"
}
expect_bad '--L' --geometry zein2006 --L abc
expect_bad 'L1' --geometry zein2006 --L abc,15.38,12
expect_bad 'L2' --geometry zein2006 --L 14.98,1/0,12
expect_bad 'L2' --geometry zein2006 --L 14.98,-15.38,12
expect_bad 'L3' --geometry zein2006 --L 14.98,15.38,-1
expect_bad 'L1' --geometry zein2006 --L 0,15.38,12
expect_bad 'L3' --geometry zein2006 --L 14.98,15.38,0
expect_bad '--L' --geometry zein2006
expect_bad '--L' --geometry zein2006 --L 14.98,15.38
expect_bad '--L' --geometry zein2006 --L 14.98,15.38,12,1
expect_bad '--geometry' --geometry nonsense --L 14.98,15.38,12
expect_bad '--digits' --geometry zein2006 --L 14.98,15.38,12 --digits 0

if [ "$fail" -ne 0 ]; then note "FAILED"; exit 1; fi
note "ok"
exit 0
