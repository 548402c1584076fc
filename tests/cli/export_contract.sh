#!/usr/bin/env bash
# cusps --export and design --export: the exact polynomials read back by sympy (tests/cli/check_export.py):
# the number of real roots of Q that sympy finds on its own equals the engine's count, N(Q) and
# every removed factor divide N(R) exactly, and the .json and .py forms carry the same
# polynomials; the Maple and Mathematica forms name every polynomial; a bad extension or an
# unwritable path exits 2 naming --export before any computation. Usage: export_contract.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
SRC=$2
PY=${PYTHON:-/usr/bin/python3}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# zein2006 at two slices (6 and 10 cusps), a platform whose field is Q (3-4-5 sides), and a
# seeded random design.
random=$("$BIN" generate --count 1 --seed 20261222 --format csv | tail -1 | cut -d, -f2-7)
for case in "zein2006 14.98" "zein2006 28.1" "15.91,0,10,3,4,5 12" "$random 9.5"; do
  set -- $case
  "$BIN" cusps --geometry "$1" --L1 "$2" --json --export "$T/p.py" > "$T/out.json"
  "$BIN" cusps --geometry "$1" --L1 "$2" --export "$T/p.json" > /dev/null
  count=$("$PY" -c 'import json,sys; print(json.load(open(sys.argv[1]))["count"])' "$T/out.json")
  found=$("$PY" "$SRC/tests/cli/check_export.py" "$T/p.py" "$T/p.json") || fail "$case: the export does not check"
  [ "$found" = "$count" ] || fail "$case: sympy finds $found real roots of Q, the engine $count cusps"
  echo "ok: $case: $count cusps, sympy agrees"
done
"$BIN" cusps --geometry zein2006 --L1 14.98 --export "$T/p.mpl" > /dev/null
"$BIN" cusps --geometry zein2006 --L1 14.98 --export "$T/p.m" > /dev/null
for n in Q eq6 eq11 R removed_1; do grep -q "^$n := " "$T/p.mpl" || fail "Maple form lacks $n"; done
for n in q eq6 eq11 r removed1; do grep -q "^$n = " "$T/p.m" || fail "Mathematica form lacks $n"; done

# design --export: Q(t1, L1) against the slice engine's Q at integer L1, the discriminant and the
# loci's resultants recomputed by sympy at those L1, and (K = Q) each critical polynomial's
# positive roots counted by sympy against the design's roots_in_range
# (tests/cli/check_design_export.py); a base similar to the platform (a repeated factor of Q)
# and a collinear base over K = Q(sqrt 7).
for case in "12,6,8,6,5,5 3 7" "12,5,0,6,4,5 3 --no-roots"; do
  set -- $case
  g=$1
  shift
  "$BIN" design --geometry "$g" --threads 2 --json --export "$T/d.py" > "$T/d.json"
  args=()
  for c in "$@"; do
    [ "$c" = "--no-roots" ] && { args+=(--no-roots); continue; }
    "$BIN" cusps --geometry "$g" --L1 "$c" --export "$T/s$c.py" > /dev/null
    args+=("$c" "$T/s$c.py")
  done
  made=$("$PY" "$SRC/tests/cli/check_design_export.py" "$T/d.py" "$T/d.json" "${args[@]}") ||
    fail "design $g: the export does not check"
  [ "$made" -ge 3 ] || fail "design $g: only $made checks made"
  echo "ok: design $g: $made checks against sympy and the slice engine"
done
"$BIN" design --geometry 12,6,8,6,5,5 --threads 2 --export "$T/d.mpl" > /dev/null
"$BIN" design --geometry 12,6,8,6,5,5 --threads 2 --export "$T/d.m" > /dev/null
for n in Q critical_discriminant critical_seam_theta1_pi; do grep -q "^$n := " "$T/d.mpl" || fail "design: Maple form lacks $n"; done
for n in q criticaldiscriminant; do grep -q "^$n = " "$T/d.m" || fail "design: Mathematica form lacks $n"; done

refused() {
  local start end rc
  start=$(date +%s%N)
  set +e
  "$BIN" "$@" > /dev/null 2> "$T/err.txt"; rc=$?
  set -e
  end=$(date +%s%N)
  [ "$rc" -eq 2 ] || fail "$* exited $rc"
  grep -q -- "--export" "$T/err.txt" || fail "$*: the message does not name --export: $(cat "$T/err.txt")"
  [ $(( (end - start) / 1000000 )) -lt 3000 ] || fail "$*: refused only after the computation"
}
refused cusps --geometry zein2006 --L1 14.98 --export "$T/p.txt"
refused cusps --geometry zein2006 --L1 14.98 --export "$T/no/such/dir/p.json"
refused design --geometry zein2006 --export "$T/p.txt"
refused design --geometry zein2006 --export "$T/no/such/dir/p.py"
echo "export_contract: all checks passed"
