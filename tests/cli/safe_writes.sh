#!/usr/bin/env bash
# Outputs are checked before any computation and written safely (apps/edges/files/files.hpp):
# a symlinked output keeps its link and its target gets the new content; a folder, a missing
# folder, a socket or a name too long is refused with exit 2 naming the flag, at once; a
# character device is written in place and stays a device; batch --resume refuses a device;
# two resumes started 0.1 s apart never lose a line.
# Usage: safe_writes.sh BIN SRC_DIR [TRIALS]
set -euo pipefail
BIN=$1
TRIALS=${3:-50}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

refused() {  # refused FLAG CMD...: exit 2 within 5 s, the message names FLAG
  local flag=$1; shift
  local start end rc
  start=$(date +%s%N)
  set +e
  timeout 60 "$BIN" "$@" > /dev/null 2> "$T/err.txt"; rc=$?
  set -e
  end=$(date +%s%N)
  [ "$rc" -eq 2 ] || fail "$* exited $rc: $(head -c 300 "$T/err.txt")"
  grep -q -- "$flag" "$T/err.txt" || fail "$*: the message does not name $flag: $(head -c 300 "$T/err.txt")"
  [ $(( (end - start) / 1000000 )) -lt 5000 ] || fail "$* took $(( (end - start) / 1000000 )) ms"
}

printf '%s\n' '{"id": "a", "geometry": "zein2006", "L1": ["14.98", "15.5"]}' \
              '{"id": "b", "a2": "1", "a3x": "0", "a3y": "1", "d1": "1", "d2": "1.2", "d3": "1.1", "L1": "0.9"}' > "$T/in.jsonl"
"$BIN" batch --input "$T/in.jsonl" --output "$T/ref.jsonl" --quiet
[ "$(wc -l < "$T/ref.jsonl")" -eq 3 ] || fail "reference run"
strip() { sed -E 's/,"time_ms":[0-9.]+//' "$1" | sort; }

# ---- symlinks are followed: the link stays, the target is written
mkdir "$T/real"
for cmd in merge batch generate sweep; do
  echo "old" > "$T/real/$cmd.out"
  ln -s "real/$cmd.out" "$T/$cmd.link"
done
"$BIN" merge --output "$T/merge.link" --quiet "$T/ref.jsonl"
"$BIN" batch --input "$T/in.jsonl" --output "$T/batch.link" --quiet
"$BIN" generate --count 3 --seed 1 --output "$T/generate.link"
ln -s "real/plot.svg" "$T/plot.link.svg"
"$BIN" sweep --geometry zein2006 --from 14 --to 15 --slices 3 --no-certify --plot "$T/plot.link.svg" --no-progress > /dev/null
for f in merge.link batch.link generate.link plot.link.svg; do
  [ -L "$T/$f" ] || fail "$f is no longer a symlink"
done
[ "$(strip "$T/real/merge.out")" = "$(strip "$T/ref.jsonl")" ] || fail "merge did not write the link's target"
[ "$(strip "$T/real/batch.out")" = "$(strip "$T/ref.jsonl")" ] || fail "batch did not write the link's target"
[ "$(wc -l < "$T/real/generate.out")" -eq 3 ] || fail "generate did not write the link's target"
grep -q "<svg" "$T/real/plot.svg" || fail "sweep --plot did not write the link's target"
# a resume through the link keeps it too (the rewrite renames over the target, not the link)
echo '{"torn": ' >> "$T/real/batch.out"
"$BIN" batch --input "$T/in.jsonl" --output "$T/batch.link" --resume --quiet
[ -L "$T/batch.link" ] || fail "resume replaced the symlink"
[ "$(strip "$T/real/batch.out")" = "$(strip "$T/ref.jsonl")" ] || fail "resume through the link"
# a dangling link: its target is created
ln -s "real/new.jsonl" "$T/dangling.jsonl"
"$BIN" merge --output "$T/dangling.jsonl" --quiet "$T/ref.jsonl"
[ -L "$T/dangling.jsonl" ] && [ -s "$T/real/new.jsonl" ] || fail "dangling link"
echo "OK: symlinked outputs keep their links"

# ---- a regular file keeps its permissions when it is replaced
echo old > "$T/mode.jsonl"
chmod 600 "$T/mode.jsonl"
"$BIN" merge --output "$T/mode.jsonl" --quiet "$T/ref.jsonl"
[ "$(stat -c %a "$T/mode.jsonl")" = 600 ] || fail "merge changed the output's mode to $(stat -c %a "$T/mode.jsonl")"
echo "OK: replaced files keep their mode"

# ---- devices are written in place, never replaced
"$BIN" merge --output /dev/null --quiet "$T/ref.jsonl"
"$BIN" generate --count 2 --seed 1 --output /dev/null
"$BIN" batch --input "$T/in.jsonl" --output /dev/null --quiet
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
"$BIN" merge --output /dev/stdout --quiet "$T/ref.jsonl" > "$T/stdout.jsonl"
[ "$(wc -l < "$T/stdout.jsonl")" -eq 3 ] || fail "merge to /dev/stdout"
refused --resume batch --input "$T/in.jsonl" --output /dev/null --resume --quiet
mkfifo "$T/fifo"
refused --resume batch --input "$T/in.jsonl" --output "$T/fifo" --resume --quiet
echo "OK: devices written in place"

# ---- refused up front, before any computation
mkdir "$T/dir"
refused --output merge --output "$T/dir" "$T/ref.jsonl"
refused --output batch --input "$T/in.jsonl" --output "$T/dir"
refused --output generate --count 1 --seed 1 --output "$T/dir"
refused --output batch --input "$T/in.jsonl" --output "$T/nodir/x.jsonl"
refused --plot sweep --geometry zein2006 --from 1 --to 40 --slices 2000 --plot "$T/nodir/x.svg" --no-progress
refused --plot sweep --geometry zein2006 --plot "$T/dir"
refused --plot design --geometry zein2006 --plot "$T/nodir/x.svg"
refused --grid sweep --geometry zein2006 --from 14 --to 15 --slices 3 --at 14 --grid "$T/nodir/g.svg" --no-progress
refused --csv-files sweep --geometry zein2006 --from 14 --to 15 --slices 3 --csv-files "$T/nodir/s" --no-progress
refused --out curves --geometry zein2006 --L1 14.98 --out "$T/ref.jsonl"
mkdir -p "$T/c/joint.svg"
refused --out curves --geometry zein2006 --L1 14.98 --out "$T/c" --format svg
refused --name curves --geometry zein2006 --L1 14.98 --out "$T/c2" --name "$(printf 'x%.0s' $(seq 1 10000))"
refused --output merge --output "$T/$(printf 'y%.0s' $(seq 1 300)).jsonl" "$T/ref.jsonl"
python3 -c "import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind(sys.argv[1])" "$T/sock"
refused --output merge --output "$T/sock" "$T/ref.jsonl"
chmod 500 "$T/dir"
if [ "$(id -u)" -ne 0 ]; then refused --output merge --output "$T/dir/x.jsonl" "$T/ref.jsonl"; fi
chmod 700 "$T/dir"
ls "$T"/*.tmp-* "$T"/real/*.tmp-* 2> /dev/null && fail "temporary files left behind"
echo "OK: bad output paths refused at once"

# ---- two resumes 0.1 s apart: one runs, the other is refused or finds the work done; the
# output ends with every slice exactly once. Each trial needs a rewrite (duplicate lines to drop,
# made slow enough by 16,384 of them that the second run opens the output before the first one
# renames its rewritten file over it) and --retry-errors on a bad record (whose error line
# comes back, so that the second run rewrites too): the case that used to lose lines.
echo '{"id": "bad", "a2": "x"}' > "$T/race.jsonl"
"$BIN" generate --count 12 --seed 9 --L1 "4,9" >> "$T/race.jsonl"
"$BIN" batch --input "$T/race.jsonl" --output "$T/race_ref.jsonl" --quiet
expected=$(strip "$T/race_ref.jsonl")
grep -m 1 -v '"error"' "$T/race_ref.jsonl" > "$T/dup1.jsonl"
for _ in $(seq 1 14); do cat "$T/dup1.jsonl" "$T/dup1.jsonl" > "$T/dup2.jsonl"; mv "$T/dup2.jsonl" "$T/dup1.jsonl"; done
for trial in $(seq 1 "$TRIALS"); do
  { head -n 14 "$T/race_ref.jsonl"; cat "$T/dup1.jsonl"; } > "$T/race_out.jsonl"
  set +e
  "$BIN" batch --input "$T/race.jsonl" --output "$T/race_out.jsonl" --resume --retry-errors --threads 1 --quiet 2> "$T/r1.err" &
  p1=$!
  sleep 0.1
  "$BIN" batch --input "$T/race.jsonl" --output "$T/race_out.jsonl" --resume --retry-errors --threads 1 --quiet 2> "$T/r2.err" &
  p2=$!
  wait $p1; rc1=$?
  wait $p2; rc2=$?
  set -e
  for rc in $rc1 $rc2; do
    [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] || fail "trial $trial: a resume exited $rc: $(cat "$T/r1.err" "$T/r2.err")"
  done
  [ "$rc1" -eq 0 ] || [ "$rc2" -eq 0 ] || fail "trial $trial: both resumes refused"
  [ "$(strip "$T/race_out.jsonl")" = "$expected" ] ||
    fail "trial $trial: the output lost or doubled lines ($(wc -l < "$T/race_out.jsonl") lines, expected $(wc -l < "$T/race_ref.jsonl"))"
done
echo "OK: $TRIALS two-resume races lost nothing"
