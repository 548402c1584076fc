#!/usr/bin/env bash
# cuspidal batch survives SIGKILL at any instant: 200 random geometries (plus a few bad lines)
# are run once uninterrupted, and once killed with SIGKILL many times -- once midway, then at
# random instants, some of them right at start-up (while --resume truncates or rewrites), once
# with a torn half line appended by hand -- and resumed each time. The final output must hold
# exactly the records of the uninterrupted run (order aside, time_ms removed): none lost, none
# duplicated, none half-written. No worker process may outlive a killed batch.
# Usage: batch_resume.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$BIN" generate --count 200 --seed 2024 --output "$T/in.jsonl"
{
  echo '{"id":"bad-number","a2":"15.9.1","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","d3":"20.84","L1":"14.98"}'
  echo '{"id":"no-L1","a2":"15.91","a3x":"0","a3y":"10","d1":"17.04","d2":"16.54","d3":"20.84"}'
  printf 'garbage \xff\xfe\n'
} >> "$T/in.jsonl"
[ "$(wc -l < "$T/in.jsonl")" -eq 203 ] || fail "generate wrote $(wc -l < "$T/in.jsonl") lines"

start=$(date +%s)
"$BIN" batch --input "$T/in.jsonl" --output "$T/ref.jsonl" --threads 2 --quiet
echo "uninterrupted run: $(( $(date +%s) - start )) s, $(wc -l < "$T/ref.jsonl") lines"
[ "$(wc -l < "$T/ref.jsonl")" -eq 203 ] || fail "uninterrupted run wrote $(wc -l < "$T/ref.jsonl") lines, expected 203"

# Every complete line of a (possibly killed) output is a whole JSON record; only the bytes
# after the last newline may be torn.
check_prefix() {
  python3 - "$1" <<'PY'
import json, sys
data = open(sys.argv[1], 'rb').read()
complete = data[:data.rfind(b'\n') + 1] if b'\n' in data else b''
for n, l in enumerate(complete.split(b'\n')[:-1], 1):
    try:
        json.loads(l.decode('utf-8'))
    except Exception as e:
        sys.exit(f"line {n} of the killed output is not a whole record: {e}: {l[:80]!r}")
PY
}

no_orphans() {
  sleep 0.3
  if pgrep -f -- "$T/in.jsonl" > /dev/null; then
    pgrep -af -- "$T/in.jsonl" >&2 || true
    fail "worker processes outlived a SIGKILLed batch"
  fi
}

out="$T/out.jsonl"
# 1. Killed midway: wait until about a third of the lines are there.
"$BIN" batch --input "$T/in.jsonl" --output "$out" --threads 2 --quiet &
pid=$!
for _ in $(seq 1 600); do
  [ -f "$out" ] && [ "$(wc -l < "$out")" -ge 70 ] && break
  sleep 0.05
done
kill -9 "$pid" 2> /dev/null || true
wait "$pid" 2> /dev/null || true
n=$(wc -l < "$out")
echo "killed midway with $n lines"
[ "$n" -ge 70 ] && [ "$n" -lt 203 ] || fail "the first kill was not midway ($n lines)"
check_prefix "$out"
no_orphans

# 2. A torn half line, as a kill in the middle of a write(2) of a long line would leave.
printf '{"id":"gen-2024-999","line":999,"L1":"12.3","count":6,"certified":tr' >> "$out"

# 3. Resumed and killed again at random instants (some during start-up), several times.
RANDOM=7
for delay in 0.02 0.05 0.1 0.2 0.4 $(for _ in 1 2 3 4 5; do echo "0.$(( RANDOM % 9 + 1 ))$(( RANDOM % 10 ))"; done) 1.1; do
  "$BIN" batch --input "$T/in.jsonl" --output "$out" --threads 2 --quiet --resume &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  check_prefix "$out"
done
no_orphans
echo "after the random kills: $(wc -l < "$out") lines"

# 4. Resumed to the end.
"$BIN" batch --input "$T/in.jsonl" --output "$out" --threads 2 --resume 2> "$T/summary.txt"
cat "$T/summary.txt"
grep -q "records     203 (3 bad)" "$T/summary.txt" || fail "summary: records"
grep -q "output      200 results (200 certified), 3 errors, 0 timeouts" "$T/summary.txt" || fail "summary: output"

python3 - "$T/ref.jsonl" "$out" <<'PY'
import json, sys
def load(path):
    data = open(path, 'rb').read()
    if not data.endswith(b'\n'):
        sys.exit(f"{path}: does not end with a newline")
    rows = []
    for l in data.decode('utf-8').split('\n')[:-1]:
        d = json.loads(l)
        d.pop('time_ms', None)
        rows.append(json.dumps(d, sort_keys=True))
    return rows
ref, out = load(sys.argv[1]), load(sys.argv[2])
keys = [(json.loads(r)['line'], json.loads(r).get('L1')) for r in out]
if len(set(keys)) != len(keys):
    sys.exit("duplicated records after resume")
if sorted(ref) != sorted(out):
    missing = set(ref) - set(out)
    extra = set(out) - set(ref)
    sys.exit(f"resumed output differs: {len(missing)} missing, {len(extra)} extra, e.g. {(list(missing) + list(extra))[:1]}")
print(f"OK: {len(out)} records, identical to the uninterrupted run")
PY

# 5. Resuming a finished output does nothing.
cp "$out" "$T/final.jsonl"
"$BIN" batch --input "$T/in.jsonl" --output "$out" --threads 2 --resume --quiet
cmp -s "$out" "$T/final.jsonl" || fail "resuming a complete output changed it"
echo "batch_resume: all checks passed"
