#!/usr/bin/env bash
# Writes leave no temporary file behind (issue 24, item 5; apps/edges/files, apps/frontends/cli/interrupt.hpp):
# generate --output F interrupted by SIGINT, SIGTERM or SIGHUP once it is writing F.tmp-PID ends
# by that signal (status 130, 143, 129) with neither F nor F.tmp-PID left; one started with
# SIGINT ignored (nohup, a background job of a script) goes on. The next write to a target
# removes the TARGET.tmp-PID files of dead processes and leaves those of live ones: generate,
# merge, curves --out, sweep --plot, path --animate, batch --resume (OUTPUT.resume-PID).
# Usage: interrupted_writes.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
sleeper=
trap '[ -n "$sleeper" ] && kill "$sleeper" 2> /dev/null; rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# Job control: background jobs get the signals' default dispositions (a script's background
# jobs ignore SIGINT otherwise) and their own process group.
set -m

writing() {  # writing FILE: waits until FILE has bytes (at most 30 s)
  for _ in $(seq 1 600); do
    [ -s "$1" ] && return 0
    sleep 0.05
  done
  return 1
}

# ---- interrupted while writing: the temporary file goes, the status is the signal's
for sig in INT TERM HUP; do
  F="$T/gen-$sig.jsonl"
  "$BIN" generate --count 5000000 --seed 3 --L1 14 --output "$F" &
  pid=$!
  writing "$F.tmp-$pid" || fail "SIG$sig: generate never wrote $F.tmp-$pid"
  kill -"$sig" "$pid"
  set +e
  wait "$pid"
  rc=$?
  set -e
  expected=$((128 + $(kill -l "$sig")))
  [ "$rc" -eq "$expected" ] || fail "SIG$sig: generate exited $rc, expected $expected"
  left=$(ls "$T" | grep "^gen-$sig" || true)
  [ -z "$left" ] || fail "SIG$sig left $left"
  echo "OK: SIG$sig while writing: status $rc, nothing left"
done

# ---- SIGINT ignored from the start stays ignored (the write goes on; SIGTERM ends it, cleanly)
F="$T/ign.jsonl"
bash -c 'trap "" INT; exec "$0" generate --count 5000000 --seed 3 --L1 14 --output "$1"' "$BIN" "$F" &
pid=$!
writing "$F.tmp-$pid" || fail "ignored SIGINT: generate never wrote"
kill -INT "$pid"
sleep 0.5
kill -0 "$pid" 2> /dev/null || fail "a SIGINT the process was started with ignored ended it"
kill -TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
[ "$rc" -eq 143 ] || fail "ignored SIGINT, then SIGTERM: exit $rc"
[ -z "$(ls "$T" | grep '^ign' || true)" ] || fail "ignored SIGINT, then SIGTERM: $(ls "$T" | grep '^ign')"
echo "OK: an ignored SIGINT stays ignored"

# ---- stale temporary files: a dead process's go, a live process's stay
sh -c 'exit 0' &
dead=$!
wait "$dead"
kill -0 "$dead" 2> /dev/null && fail "PID $dead is alive again"
sleep 300 &
sleeper=$!
plant() {  # plant TARGET [TAG]: a dead and a live process's temporary files of TARGET
  local tag=${2:-.tmp-}
  echo stale > "$1$tag$dead"
  echo live > "$1$tag$sleeper"
}
check() {  # check TARGET WHAT [TAG]
  local tag=${3:-.tmp-}
  [ ! -e "$1$tag$dead" ] || fail "$2: the dead process's $1$tag$dead is still there"
  [ "$(cat "$1$tag$sleeper")" = live ] || fail "$2: the live process's $1$tag$sleeper is gone"
  echo "OK: $2 removes a dead process's temporary file, keeps a live one's"
}

plant "$T/g.jsonl"
"$BIN" generate --count 3 --seed 1 --output "$T/g.jsonl"
[ "$(wc -l < "$T/g.jsonl")" -eq 3 ] || fail "generate"
check "$T/g.jsonl" "generate --output"

printf '%s\n' '{"id": "a", "geometry": "zein2006", "L1": "14.98"}' '{"id": "b", "a2": "x"}' > "$T/in.jsonl"
"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --quiet
plant "$T/all.jsonl"
"$BIN" merge --output "$T/all.jsonl" --quiet "$T/out.jsonl"
[ "$(wc -l < "$T/all.jsonl")" -eq 2 ] || fail "merge"
check "$T/all.jsonl" "merge --output"

mkdir "$T/curves"
for f in joint.svg curves.csv; do plant "$T/curves/$f"; done
"$BIN" curves --geometry zein2006 --L1 14.98 --out "$T/curves" --format svg,csv --grid 50 --quiet
for f in joint.svg curves.csv; do check "$T/curves/$f" "curves --out ($f)"; done

plant "$T/plot.svg"
"$BIN" sweep --geometry zein2006 --from 14 --to 15 --slices 3 --no-certify --plot "$T/plot.svg" --no-progress > /dev/null
grep -q "<svg" "$T/plot.svg" || fail "sweep --plot"
check "$T/plot.svg" "sweep --plot"

plant "$T/anim.svg"
"$BIN" path --geometry zein2006 --L 14.98,17.106,18.792 --from-mode 2 --to-mode 3 --animate "$T/anim.svg" > /dev/null
grep -q "<svg" "$T/anim.svg" || fail "path --animate"
check "$T/anim.svg" "path --animate"

# batch --resume rewriting its output (a duplicate line to drop) into OUTPUT.resume-PID: the
# stale rewrites of dead runs go (those of live PIDs too: the output's lock says no run owns one).
head -n 1 "$T/out.jsonl" >> "$T/out.jsonl"
echo stale > "$T/out.jsonl.resume-$dead"
"$BIN" batch --input "$T/in.jsonl" --output "$T/out.jsonl" --resume --quiet
[ "$(wc -l < "$T/out.jsonl")" -eq 2 ] || fail "batch --resume"
[ ! -e "$T/out.jsonl.resume-$dead" ] || fail "batch --resume kept a dead run's rewrite"
echo "OK: batch --resume removes a dead run's rewrite"
[ -z "$(ls "$T" "$T/curves" | grep -E "\.(tmp|resume)-[0-9]+$" | grep -v -- "-$sleeper\$" || true)" ] ||
  fail "temporary files left: $(ls "$T" "$T/curves" | grep -E '\.(tmp|resume)-')"
echo "interrupted_writes: all checks passed"
