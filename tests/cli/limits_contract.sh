#!/usr/bin/env bash
# Input limits (docs/architecture.md): numbers whose exact value needs more than 100 digits,
# designs or slices whose lengths span more than a factor 10^12, files that are devices or
# folders or too large, lines too long, counts too large, flags given twice: exit 2 naming the
# field at once (under 5 s and 500 MB), with the echoed value cut, instead of a computation or
# a read without end; a design inside the limits is answered. Usage: limits_contract.sh BIN SRC_DIR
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
  timeout 30 /usr/bin/time -q -f %M -o "$T/rss.txt" "$BIN" "$@" > /dev/null 2> "$T/err.txt"; rc=$?
  set -e
  end=$(date +%s%N)
  [ "$rc" -eq 2 ] || fail "$* exited $rc"
  grep -q -- "$field" "$T/err.txt" || fail "$*: the message does not name $field: $(head -c 300 "$T/err.txt")"
  [ $(( (end - start) / 1000000 )) -lt 5000 ] || fail "$* took $(( (end - start) / 1000000 )) ms"
  [ "$(wc -c < "$T/err.txt")" -lt 1000 ] || fail "$*: the message echoes the whole value"
  [ "$(cat "$T/rss.txt")" -lt 512000 ] || fail "$* used $(cat "$T/rss.txt") KB"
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
refused L1 cusps --geometry zein2006 --L1 "$(python3 -c 'print("x" * 100000)')"

# Files: devices, folders, sockets and files beyond the byte limits.
mkdir "$T/dir"
python3 -c 'print("{\"a2\": " + "1" * 1000000 + ", \"a3x\": 0, \"a3y\": 10, \"d1\": 17.04, \"d2\": 16.54, \"d3\": 20.84}")' > "$T/huge.json"
for spec in /dev/zero /dev/urandom "$T/dir" "$T/huge.json"; do
  refused --geometry cusps --geometry "$spec" --L1 3
  refused --geometry dk --geometry "$spec" --L 3,4,5
  refused --geometry curves --geometry "$spec" --L1 3 --out "$T/c"
  refused --geometry sweep --geometry "$spec" --from 1 --to 2 --slices 2 --no-progress
done
refused --input batch --input /dev/zero --output "$T/o.jsonl"
refused --input batch --input "$T/dir" --output "$T/o.jsonl"
refused inputs merge --output "$T/m.jsonl" /dev/zero
refused inputs merge --output "$T/m.jsonl" "$T/dir"
[ ! -e "$T/o.jsonl" ] && [ ! -e "$T/m.jsonl" ] || fail "a refused run created its output"
# a FIFO nobody writes is read as empty, without waiting for a writer
mkfifo "$T/fifo"
refused --geometry cusps --geometry "$T/fifo" --L1 3
# counts and repeated flags
refused --count generate --count 5000001 --seed 1
refused --slices sweep --geometry zein2006 --from 14 --to 15 --slices 1000000000 --no-progress
refused --L1 cusps --geometry zein2006 --L1 14 --L1 15
refused --threads batch --input "$T/dir" --output "$T/o.jsonl" --threads 1 --threads=2
echo "OK: beyond the limits: exit 2 naming the field, at once"

# A batch goes on past records beyond the limits: a line over 1 MiB, a malformed CSV L1 range.
{
  echo '{"id": "ok", "geometry": "zein2006", "L1": "14.98"}'
  python3 -c 'print("{\"id\": \"long\", \"pad\": \"" + "x" * 1100000 + "\"}")'
  echo '{"id": "ok2", "geometry": "zein2006", "L1": "15"}'
} > "$T/long.jsonl"
"$BIN" batch --input "$T/long.jsonl" --output "$T/long.out" --quiet
[ "$(grep -c '"certified":true' "$T/long.out")" -eq 2 ] || fail "the records around a long line"
grep -q '"line":2,"error":"the line has 1100[0-9]* bytes, more than the limit of 1 MiB"' "$T/long.out" || fail "long line: $(grep '"line":2' "$T/long.out" | head -c 300)"
printf 'id,a2,a3x,a3y,d1,d2,d3,L1\n1,15.91,0,10,17.04,16.54,20.84,1..2\n' > "$T/range.csv"
"$BIN" batch --input "$T/range.csv" --output "$T/range.out" --quiet
grep -q '"error":"L1: range .1\.\.2. must be written from..to:slices' "$T/range.out" || fail "CSV range: $(cat "$T/range.out")"
# out of its memory limit a worker answers one clean error line: no allocator's own message
echo '{"id": "m", "geometry": "zein2006", "L1": "14.98"}' > "$T/mem.jsonl"
"$BIN" batch --input "$T/mem.jsonl" --output "$T/mem.out" --memory-limit 1 --quiet 2> "$T/mem.err"
if [ -z "${CUSPIDAL_SANITIZED:-}" ]; then
  grep -q '"error":"out of memory (memory limit 1 MB)"' "$T/mem.out" || fail "memory limit: $(cat "$T/mem.out")"
  [ ! -s "$T/mem.err" ] || fail "memory limit: stderr says $(head -c 300 "$T/mem.err")"
else  # AddressSanitizer cannot start under a 1 MB address space: an error line all the same
  grep -q '"line":1,"L1":"14.98","error":' "$T/mem.out" || fail "memory limit: $(cat "$T/mem.out")"
fi
echo "OK: a batch goes on past records beyond the limits"

# SIGTERM while a large input is read: exit 130 at once, the output untouched.
"$BIN" generate --count 100000 --seed 2 --output "$T/big.jsonl"
"$BIN" batch --input "$T/big.jsonl" --output "$T/big.out" --quiet &
pid=$!
sleep 0.5
start=$(date +%s%N)
kill -TERM $pid
set +e
wait $pid
rc=$?
set -e
[ "$rc" -eq 130 ] || fail "SIGTERM while reading the input: exit $rc"
[ $(( ($(date +%s%N) - start) / 1000000 )) -lt 2000 ] || fail "SIGTERM while reading: slow to stop"
[ ! -e "$T/big.out" ] || fail "SIGTERM while reading: the output was created"
echo "OK: SIGTERM while reading the input"

# Inside the limits: answered, certified.
"$BIN" cusps --geometry zein2006 --L1 0.001 --json > "$T/small.json"
grep -q '"certified": true' "$T/small.json" || fail "L1 = 0.001 not certified"
"$BIN" cusps --geometry "159.1e-1,0,1e1,1704/100,16.54,20.84" --L1 14.98 --json > "$T/forms.json"
grep -q '"count": 6' "$T/forms.json" || fail "exponent forms of zein2006"
echo "OK: inside the limits: answered"
