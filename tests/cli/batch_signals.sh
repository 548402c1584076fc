#!/usr/bin/env bash
# cuspidal batch: one run per output (a second batch on a running output exits 2), SIGTERM stops
# a batch cleanly (exit 130, whole lines only, no worker left) and --resume finishes it; a worker
# that dies (here: out of its --memory-limit) gives an error line, and --retry-errors redoes it.
# Usage: batch_signals.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Enough slices that the first run is still going when the second starts (a pool of workers
# does about 60 slices/s on 2 cores).
"$BIN" generate --count 160 --seed 5 --output "$T/in.jsonl"
"$BIN" batch --input "$T/in.jsonl" --output "$T/ref.jsonl" --threads 2 --quiet

"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --threads 1 --quiet &
pid=$!
for _ in $(seq 1 400); do
  [ -s "$T/out.jsonl" ] && break
  sleep 0.05
done
set +e
"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --threads 1 --resume --quiet 2> "$T/err.txt"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "a second batch on a running output exited $rc"
grep -q -- "--output" "$T/err.txt" && grep -q "in use" "$T/err.txt" || fail "lock message: $(cat "$T/err.txt")"
echo "OK: second batch refused"

kill -TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
[ "$rc" -eq 130 ] || fail "SIGTERM: exit $rc, expected 130"
n=$(wc -l < "$T/out.jsonl")
[ "$n" -lt 160 ] || fail "the batch finished before SIGTERM"
tail -c 1 "$T/out.jsonl" | od -An -c | grep -q '\\n' || fail "SIGTERM left a partial line"
sleep 0.3
if pgrep -f -- "$T/in.jsonl" > /dev/null; then fail "workers outlived SIGTERM"; fi
echo "OK: SIGTERM after $n lines"
"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --threads 2 --resume --quiet
strip() { python3 -c '
import json, sys
rows = []
for l in open(sys.argv[1]):
    d = json.loads(l); d.pop("time_ms", None); rows.append(json.dumps(d, sort_keys=True))
print("\n".join(sorted(rows)))' "$1"; }
diff <(strip "$T/out.jsonl") <(strip "$T/ref.jsonl") > /dev/null || fail "resume after SIGTERM differs"
echo "OK: resumed after SIGTERM"

# Workers without enough memory: error lines (bad_alloc or an abort in GMP), the batch goes on.
head -n 4 "$T/in.jsonl" > "$T/small.jsonl"
"$BIN" batch --input "$T/small.jsonl" --output "$T/mem.jsonl" --threads 2 --memory-limit 12 --quiet 2> /dev/null
python3 - "$T/mem.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 4 and all('error' in r and r.get('L1') and r.get('id') for r in rows), rows
print("OK: out-of-memory workers give error lines:", rows[0]['error'])
PY
"$BIN" batch --input "$T/small.jsonl" --output "$T/mem.jsonl" --threads 2 --resume --retry-errors --quiet
python3 - "$T/mem.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 4 and all('count' in r for r in rows), rows
print("OK: --retry-errors")
PY
echo "batch_signals: all checks passed"
