#!/usr/bin/env bash
# cuspidal curves: the files asked for are written (SVG, PNG under 300 KB with the requested
# size, CSV with one row per vertex, JSON with branches, joints, cusps and regions), --space
# selects the figures, and bad input exits 2 naming the field.
# Usage: curves_contract.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

png_size() {  # prints "W H" from the IHDR chunk
  od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'
}

# 1. Everything, both spaces, with a zoom inset.
"$BIN" curves --geometry zein2006 --L1 14.98 --out "$T/all" --format svg,png,csv,json --size 700x600 \
  --inset 0.55,1.25,3.55,4.05 > "$T/all.out" || fail "curves exited $?"
for f in pose.svg pose.png joint.svg joint.png joint-zoom.svg joint-zoom.png curves.csv curves.json; do
  [ -s "$T/all/$f" ] || fail "missing or empty $f"
done
for f in pose.png joint.png joint-zoom.png; do
  [ "$(head -c 8 "$T/all/$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f is not a PNG"
  [ "$(png_size "$T/all/$f")" = "700 600" ] || fail "$f has size $(png_size "$T/all/$f"), expected 700 600"
  [ "$(stat -c %s "$T/all/$f")" -lt 307200 ] || fail "$f is 300 KB or more"
done
for f in pose.svg joint.svg joint-zoom.svg; do
  head -c 200 "$T/all/$f" | grep -q '<svg' || fail "$f has no <svg> root"
  grep -q 'width="700' "$T/all/$f" || fail "$f: width is not 700"
  [ "$(stat -c %s "$T/all/$f")" -lt 307200 ] || fail "$f is 300 KB or more"
  if command -v python3 > /dev/null; then
    python3 -c "import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])" "$T/all/$f" || fail "$f does not parse as XML"
  fi
done
[ "$(head -n1 "$T/all/curves.csv")" = "branch,vertex,theta1,alpha,L2,L3" ] || fail "CSV header"
[ "$(wc -l < "$T/all/curves.csv")" -gt 1000 ] || fail "CSV has too few vertices"
awk -F, 'NR > 1 && NF != 6 { exit 1 }' "$T/all/curves.csv" || fail "CSV rows must have 6 fields"
grep -q '6 cusps' "$T/all.out" || fail "summary should report 6 cusps: $(cat "$T/all.out")"
if command -v python3 > /dev/null; then
  python3 - "$T/all/curves.json" <<'PY' || fail "JSON content"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["L1"] == "14.98" and d["equation"] == "eq6" and d["certified"] is True
assert len(d["cusps"]) == 6 and d["cusps_certified"] is True
kinds = [j["kind"] for j in d["joints"]]
assert kinds.count("fold") == 2, kinds
modes = {r["assembly_modes"] for r in d["regions"]}
assert {2, 4, 6} <= modes, modes
n = sum(len(b["vertices"]) for b in d["branches"])
assert n > 1000
for b in d["branches"]:
    assert b["start_joint"] >= 0 and b["end_joint"] >= 0
    assert all(len(v) == 4 for v in b["vertices"])
PY
fi

# 2. --space joint: no pose figure; --format png only.
"$BIN" curves --geometry zein2006b --L1 5 --out "$T/joint" --space joint --format png --quiet || fail "joint-only run"
[ -s "$T/joint/joint.png" ] || fail "joint.png missing"
[ ! -e "$T/joint/pose.png" ] || fail "pose.png written with --space joint"
[ ! -e "$T/joint/joint.svg" ] || fail "svg written with --format png"
[ ! -e "$T/joint/curves.csv" ] || fail "csv written with --format png"

# 3. --space pose, csv only, a geometry given as six numbers, --name prefix.
"$BIN" curves --geometry 15.91,0,10,17.04,16.54,20.84 --L1=14.98 --out "$T/pose" --space pose --format csv,svg \
  --name fig2- --quiet || fail "pose-only run"
[ -s "$T/pose/fig2-pose.svg" ] && [ -s "$T/pose/fig2-curves.csv" ] || fail "prefixed files missing"
[ ! -e "$T/pose/fig2-joint.svg" ] || fail "joint figure written with --space pose"

# 3b. --limits (docs/limits.md): the box on the joint figure, the shading on the pose figure, the
# cusps and regions inside the box in the JSON; a cusp inside exactly when its L2, L3 (the JSON's
# own decimals, none near a bound here) lie in the box.
"$BIN" curves --geometry zein2006 --L1 14.98 --out "$T/lim" --format svg,json --limits L2=5..30,L3=2..28 \
  > "$T/lim.out" || fail "curves --limits exited $?"
grep -q "joint limits: L2 in \[5, 30\], L3 in \[2, 28\]" "$T/lim/joint.svg" || fail "joint.svg does not draw the box"
grep -q "legs outside the joint limits" "$T/lim/pose.svg" || fail "pose.svg does not shade the poses outside"
grep -q "2 cusp(s) inside" "$T/lim.out" || fail "summary: $(cat "$T/lim.out")"
python3 - "$T/lim/curves.json" <<'PY' || fail "curves --limits JSON"
import json, sys
d = json.load(open(sys.argv[1]))
err = []
for k in ("limits", "cusps_within_limits", "cusps_inside_limits", "cusps_within_limits_decided", "regions_inside_limits"):
    if k not in d: err.append("missing key " + k)
if not err:
    if d["limits"] != {"L2": ["5", "30"], "L3": ["2", "28"]}: err.append("limits %r" % d["limits"])
    inside = lambda x, y: 5 <= x <= 30 and 2 <= y <= 28
    w = d["cusps_within_limits"]
    if len(w) != len(d["cusps"]): err.append("one entry per cusp")
    for c, j in zip(d["cusps"], w):
        want = "inside" if inside(float(c["L2"]), float(c["L3"])) else "outside"
        if j["within"] != want: err.append("cusp %d: %s, expected %s" % (j["cusp"], j["within"], want))
    if d["cusps_inside_limits"] != sum(j["within"] == "inside" for j in w) or d["cusps_inside_limits"] != 2:
        err.append("cusps_inside_limits %r" % d["cusps_inside_limits"])
    if d["cusps_within_limits_decided"] is not True: err.append("undecided")
    for r in d["regions"]:
        if r.get("within_limits") is not inside(float(r["L2"]), float(r["L3"])): err.append("region %r" % r)
    if d["regions_inside_limits"] != sum(r["within_limits"] for r in d["regions"]): err.append("regions_inside_limits")
for e in err: print("FAIL:", e, file=sys.stderr)
sys.exit(1 if err else 0)
PY
# without --limits: none of these keys
"$BIN" curves --geometry zein2006 --L1 14.98 --out "$T/nolim" --format json --space joint --no-regions --quiet ||
  fail "curves without limits"
! grep -q '"limits"\|within_limits' "$T/nolim/curves.json" || fail "limits keys without --limits"


# 4. A curve that cannot be decided is an answer, not an internal error: a collinear base
# congruent to its flat platform (the platform is the base: alpha = 0 is a double line of the
# singular curve, Res_t(G, dG/dt) = 0) exits 0 with "certified": false, says what is undecided
# (the curves, hence the regions) on stdout and in the JSON, and still writes its files.
set +e
"$BIN" curves --geometry 2,1,0,2,1,1 --L1 5 --out "$T/multiple" --format json,csv,svg --no-progress \
  > "$T/multiple.out" 2> "$T/multiple.err"
rc=$?
set -e
[ "$rc" -eq 0 ] || fail "an undecided curve must exit 0, got $rc: $(cat "$T/multiple.err")"
grep -q '"certified": false' "$T/multiple/curves.json" || fail "curves.json should say \"certified\": false"
grep -q 'multiple component' "$T/multiple/curves.json" || fail "curves.json should name the multiple component"
grep -q 'NOT certified' "$T/multiple.out" || fail "stdout should say NOT certified: $(cat "$T/multiple.out")"
grep -q 'undecided: curves' "$T/multiple.out" || fail "stdout should name the undecided curves"
[ -s "$T/multiple/joint.svg" ] && [ -s "$T/multiple/pose.svg" ] || fail "the figures of an undecided curve are written"
if command -v python3 > /dev/null; then
  python3 - "$T/multiple/curves.json" "$T/all/curves.json" <<'PY' || fail "JSON of an undecided curve"
import json, sys
d = json.load(open(sys.argv[1]))
full = json.load(open(sys.argv[2]))
assert set(full) - {"inset_regions"} <= set(d), set(full) - set(d)  # every key of a certified answer
assert d["certified"] is False and d["interrupted"] is False and d["stopped_by_time"] is False
assert d["undecided"] == ["curves", "regions"], d["undecided"]
assert "Res_t(G, dG/dt) vanishes identically" in d["uncertified_reason"], d["uncertified_reason"]
assert d["branches"] == [] and d["regions"] == [] and d["cusps_certified"] is False
PY
fi

# 5. Bad input: exit 2, the field named on stderr, nothing written.
expect2() {
  local field=$1; shift
  set +e
  "$BIN" curves "$@" > "$T/out.txt" 2> "$T/err.txt"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "expected exit 2 for: $* (got $rc)"
  grep -q -- "$field" "$T/err.txt" || fail "stderr should name $field for: $*: $(cat "$T/err.txt")"
}
expect2 --geometry --geometry nosuchpreset --L1 14.98 --out "$T/bad"
expect2 d3 --geometry 15.91,0,10,1,1,20.84 --L1 14.98 --out "$T/bad"
expect2 --L1 --geometry zein2006 --L1 0 --out "$T/bad"
expect2 --L1 --geometry zein2006 --L1 -2 --out "$T/bad"
expect2 --L1 --geometry zein2006 --L1 abc --out "$T/bad"
expect2 --out --geometry zein2006 --L1 14.98
expect2 --space --geometry zein2006 --L1 14.98 --out "$T/bad" --space config
expect2 --format --geometry zein2006 --L1 14.98 --out "$T/bad" --format svg,gif
expect2 --format --geometry zein2006 --L1 14.98 --out "$T/bad" --format ''
expect2 --size --geometry zein2006 --L1 14.98 --out "$T/bad" --size big
expect2 --inset --geometry zein2006 --L1 14.98 --out "$T/bad" --inset 1,2,3
expect2 --frobnicate --geometry zein2006 --L1 14.98 --out "$T/bad" --frobnicate 1
for spec in 30..5 -1..5 L4=1..2 abc "L3=4..3" ""; do
  expect2 --limits --geometry zein2006 --L1 14.98 --out "$T/bad" --limits "$spec"
done
expect2 --L1 --geometry zein2006 --L1 14.98 --out "$T/bad" --limits L1=15..20
[ ! -e "$T/bad" ] || fail "bad input must not create the output directory"
echo "curves contract: ok"
