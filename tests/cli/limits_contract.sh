#!/usr/bin/env bash
# Input limits (docs/architecture.md): numbers whose exact value needs more than 100 digits, and
# designs or slices whose lengths span more than a factor 10^12, get exit 2 naming the field at
# once, instead of a computation that would run for minutes; a design inside the limits is
# answered. Usage: limits_contract.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

refused() {  # refused FIELD CMD...: exit 2 within 5 s, the message names FIELD
  local field=$1; shift
  local start end rc
  start=$(date +%s%N)
  set +e
  timeout 30 "$BIN" "$@" > /dev/null 2> "$T/err.txt"; rc=$?
  set -e
  end=$(date +%s%N)
  [ "$rc" -eq 2 ] || fail "$* exited $rc"
  grep -q -- "$field" "$T/err.txt" || fail "$*: the message does not name $field: $(head -c 300 "$T/err.txt")"
  [ $(( (end - start) / 1000000 )) -lt 5000 ] || fail "$* took $(( (end - start) / 1000000 )) ms"
  [ "$(wc -c < "$T/err.txt")" -lt 1000 ] || fail "$*: the message echoes the whole value"
}

big=$(python3 -c 'print("1" * 10000)')
refused L1 cusps --geometry zein2006 --L1 1e-400
refused L1 cusps --geometry zein2006 --L1 1e+999
refused L1 cusps --geometry zein2006 --L1 "$big"
refused L1 cusps --geometry zein2006 --L1 1e-30
refused L1 dk --geometry zein2006 --L 1e-30,15,12
refused L1 curves --geometry zein2006 --L1 1e-400 --out "$T/c"
refused L1 sweep --geometry zein2006 --from 1e-30 --to 2e-30 --slices 5 --no-progress
refused a2 cusps --geometry "1e-20,0,10,17.04,16.54,20.84" --L1 3
refused d1 cusps --geometry "15.91,0,10,${big},16.54,20.84" --L1 3
refused a3y cusps --geometry "15.91,0,1/${big},17.04,16.54,20.84" --L1 3
echo "OK: beyond the limits: exit 2 naming the field, at once"

# Inside the limits: answered, certified.
"$BIN" cusps --geometry zein2006 --L1 0.001 --json > "$T/small.json"
grep -q '"certified": true' "$T/small.json" || fail "L1 = 0.001 not certified"
"$BIN" cusps --geometry "159.1e-1,0,1e1,1704/100,16.54,20.84" --L1 14.98 --json > "$T/forms.json"
grep -q '"count": 6' "$T/forms.json" || fail "exponent forms of zein2006"
echo "OK: inside the limits: answered"
