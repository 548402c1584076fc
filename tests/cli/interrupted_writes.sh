#!/usr/bin/env bash
# Writes leave no temporary file behind (issue 24, item 5; apps/files, apps/cli/interrupt.hpp):
# generate --output F interrupted by SIGINT, SIGTERM or SIGHUP once it is writing F.tmp-PID ends
# by that signal (status 130, 143, 129) with neither F nor F.tmp-PID left; one started with
# SIGINT ignored (nohup, a background job of a script) goes on.
# Usage: interrupted_writes.sh BIN SRC_DIR
set -euo pipefail
BIN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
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

echo "interrupted_writes: all checks passed"
