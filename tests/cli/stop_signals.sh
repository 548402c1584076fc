#!/usr/bin/env bash
# The long commands stop when asked: each of design, path, cusps and curves is started on an input
# that runs for many seconds here, sent SIGINT (then, in another run, SIGTERM) after a second, and
# must exit within 2 s of it with status 130 and an answer that says it was interrupted and what is
# undecided (never a count or a path it did not finish); with --timeout 1 each must exit within
# 3 s of its start with status 0 and stopped_by_time. dk is fast on every input: a SIGINT held
# pending from its start (blocked by the parent before the exec) must still be answered as
# interrupted, and --timeout 0.001 either answers in full or says stopped_by_time.
# The times to stop are printed (docs/paths.md quotes them).
# Usage: stop_signals.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "stop_signals: FAIL: $*" >&2; exit 1; }
now() { date +%s.%N; }
since() { python3 -c "import sys; print('%.3f' % (float(sys.argv[2]) - float(sys.argv[1])))" "$1" "$2"; }

# name, then the command's arguments; JSON on stdout except for curves (curves.json in $T/NAME).
declare -A ARGS=(
  [design]="design --geometry zein2006 --json --no-progress"
  [path]="path --geometry zein2006 --L 1e12,1e12,1e12 --from-mode 1 --json --no-progress"
  [cusps]="cusps --geometry zein2006 --L1 1e12 --json --no-progress"
  [curves]="curves --geometry zein2006 --L1 14.98 --size 4000x4000 --grid 2000 --inset 10,20,10,20 --quiet --no-progress"
)
args_of() {  # NAME OUT_DIR
  local a=${ARGS[$1]}
  [ "$1" = curves ] && a="$a --out $2"
  echo "$a"
}
answer_of() {  # NAME OUT_DIR STDOUT_FILE: the JSON answer's file
  if [ "$1" = curves ]; then echo "$2/curves.json"; else echo "$3"; fi
}

# check_answer FILE NAME KEY: the JSON says KEY is true, certified is false and names what is
# undecided (design: the undecided L1 ranges; path, curves: undecided; cusps: count null).
check_answer() {
  python3 - "$@" <<'PY'
import json, sys
path, name, key = sys.argv[1:4]
d = json.load(open(path))
err = []
if d.get(key) is not True: err.append("%s is %r" % (key, d.get(key)))
other = "stopped_by_time" if key == "interrupted" else "interrupted"
if d.get(other) is not False: err.append("%s is %r" % (other, d.get(other)))
drawing = name == "curves" and str(d.get("stopped_while", "")).startswith("drawing the figures")
if drawing:
    # stopped after every part was decided: the data stand (certified as traced), figures not all written
    if d.get("undecided") != []: err.append("undecided %r while drawing" % d.get("undecided"))
elif d.get("certified") is not False: err.append("certified is %r" % d.get("certified"))
if drawing:
    pass
elif name == "design":
    if not d.get("undecided"): err.append("no undecided range")
elif name == "cusps":
    if d.get("count") is not None or d.get("cusps"): err.append("a count after a stop: %r" % d.get("count"))
    if not d.get("uncertified_reason"): err.append("no reason")
else:
    if not d.get("undecided"): err.append("nothing undecided")
    if not d.get("uncertified_reason"): err.append("no reason")
if name == "path" and d.get("paths"): err.append("a path listed after the stop")
if err:
    print("stop_signals: FAIL: %s: %s" % (name, "; ".join(err)))
    sys.exit(1)
PY
}

for name in design path cusps curves; do
  for sig in INT TERM; do
    out="$T/$name-$sig"
    mkdir -p "$out"
    # shellcheck disable=SC2046
    "$BIN" $(args_of "$name" "$out") > "$out/stdout" 2> "$out/stderr" &
    pid=$!
    sleep 1
    kill -0 "$pid" 2> /dev/null || fail "$name finished within 1 s: not a long input here"
    t0=$(now)
    kill -"$sig" "$pid"
    set +e
    wait "$pid"
    rc=$?
    set -e
    t1=$(now)
    took=$(since "$t0" "$t1")
    echo "$name: SIG$sig -> exit $rc after $took s"
    [ "$rc" -eq 130 ] || fail "$name SIG$sig: exit $rc, expected 130 ($(cat "$out/stderr"))"
    python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 2.0 else 1)" "$took" ||
      fail "$name SIG$sig: $took s to stop (more than 2 s)"
    check_answer "$(answer_of "$name" "$out" "$out/stdout")" "$name" interrupted
  done
  out="$T/$name-timeout"
  mkdir -p "$out"
  t0=$(now)
  set +e
  # shellcheck disable=SC2046
  "$BIN" $(args_of "$name" "$out") --timeout 1 > "$out/stdout" 2> "$out/stderr"
  rc=$?
  set -e
  took=$(since "$t0" "$(now)")
  echo "$name: --timeout 1 -> exit $rc after $took s"
  [ "$rc" -eq 0 ] || fail "$name --timeout 1: exit $rc ($(cat "$out/stderr"))"
  python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= 3.0 else 1)" "$took" ||
    fail "$name --timeout 1: $took s (more than 3 s)"
  check_answer "$(answer_of "$name" "$out" "$out/stdout")" "$name" stopped_by_time
done
# No partial file left behind by a stopped curves run, and figures only when it was drawing them.
for d in "$T"/curves-*; do
  if ls "$d" | grep -q '\.tmp'; then fail "a partial file in $d: $(ls "$d")"; fi
  if ls "$d" | grep -q '\.svg\|\.png' && ! grep -q '"stopped_while": "drawing the figures' "$d/curves.json"; then
    fail "figures written by a curves run stopped before drawing them: $(ls "$d")"
  fi
done

# A signal pending from the start: every command answers it as interrupted (exit 130).
python3 - "$BIN" "$T" <<'PY'
import json, signal, subprocess, sys
BIN, T = sys.argv[1:3]
runs = {
    "dk": ["dk", "--geometry", "zein2006", "--L", "14.98,17.106,18.792", "--json"],
    "cusps": ["cusps", "--geometry", "zein2006", "--L1", "14.98", "--json"],
    "path": ["path", "--geometry", "zein2006", "--L", "14.98,17.106,18.792", "--from-mode", "1", "--json"],
    "curves": ["curves", "--geometry", "zein2006", "--L1", "14.98", "--out", T + "/pending", "--format", "json,svg"],
    "design": ["design", "--geometry", "zein2006", "--json"],
}
bad = []
for name, argv in runs.items():
    old = signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGINT])
    p = subprocess.Popen([BIN] + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    signal.pthread_sigmask(signal.SIG_SETMASK, old)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    if p.returncode != 130:
        bad.append("%s: exit %d with a pending SIGINT (%s)" % (name, p.returncode, err.decode().strip()))
        continue
    d = json.load(open(T + "/pending/curves.json")) if name == "curves" else json.loads(out)
    if d.get("interrupted") is not True or d.get("certified") is not False:
        bad.append("%s: interrupted %r, certified %r" % (name, d.get("interrupted"), d.get("certified")))
    if name == "dk" and (d.get("count") is not None or d.get("poses")):
        bad.append("dk: a count after the stop")
    if name == "curves" and any(f.endswith(".svg") for f in __import__("os").listdir(T + "/pending")):
        bad.append("curves: a figure written by a stopped run")
for b in bad: print("stop_signals: FAIL:", b)
if bad: sys.exit(1)
print("pending SIGINT: dk, cusps, path, curves, design answer interrupted")
PY

# dk --timeout: a full answer, or stopped_by_time with no count.
"$BIN" dk --geometry zein2006 --L 14.98,17.106,18.792 --digits 1000 --timeout 0.001 --json > "$T/dk.json"
python3 - "$T/dk.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
if d.get("stopped_by_time"):
    assert d["count"] is None and d["certified"] is False and not d["poses"], d
    print("dk --timeout 0.001: stopped_by_time")
else:
    assert d["count"] == 6 and d["certified"] is True, d
    print("dk --timeout 0.001: answered in full")
PY
echo "stop_signals: all checks passed"
