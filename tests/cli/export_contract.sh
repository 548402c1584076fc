#!/usr/bin/env bash
# cusps --export: the slice's exact polynomials read back by sympy (tests/cli/check_export.py):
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
echo "export_contract: all checks passed"
