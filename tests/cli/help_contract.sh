#!/usr/bin/env bash
# --help on every sub-command (exit 0, every flag named with a description), cuspidal --help
# (every command) and cuspidal --version (the CMake project version).
# Usage: help_contract.sh BIN SRC_DIR
set -u
bin="$1"; src="$2"
fail=0
declare -A flags=(
  [cusps]="--geometry --L1 --digits --route --threads --json --explain --export"
  [dk]="--geometry --L --digits --json"
  [curves]="--geometry --L1 --out --space --format --size --inset --view --grid --name --no-regions --quiet"
  [sweep]="--geometry --from --to --method --digits --at-events --slices --step --plot --threads --at --grid --route --tolerance --certify-budget --box-max-boxes --json --csv --no-certify --no-progress"
  [batch]="--input --output --threads --timeout --shard --format --fsync --memory-limit --digits --route --resume --retry-timeouts --retry-errors --no-progress --quiet"
  [design]="--geometry --digits --threads --route --json --csv --export --limits --at-events --no-progress"
  [family]="--geometry --vary --output --resume --retry-timeouts --threads --limits --timeout --L1 --digits --route --plot --at-L1 --json --no-progress"
  [merge]="--output --quiet inputs"
  [generate]="--count --seed --output --L1 --format"
  [path]="--geometry --L --from-mode --to-mode --free-L1 --json --plot --animate --grid"
)
for cmd in "${!flags[@]}"; do
  for h in --help -h; do
    out=$("$bin" "$cmd" $h 2>&1); code=$?
    [ $code -eq 0 ] || { echo "FAIL: $cmd $h exited $code"; fail=1; }
    for f in ${flags[$cmd]}; do
      # the flag, then (after its type and default) a description
      printf '%s\n' "$out" | grep -Eq -- "^ +$f( [A-Z]+)?[^ ]*( REQUIRED)? +[a-zA-Z]" ||
        { echo "FAIL: $cmd $h does not describe $f"; fail=1; }
    done
  done
done
"$bin" cusps --help | grep -Eq -- "--digits TEXT=15 " || { echo "FAIL: cusps --help lacks the default of --digits"; fail=1; }
out=$("$bin" --help); code=$?
[ $code -eq 0 ] || { echo "FAIL: cuspidal --help exited $code"; fail=1; }
for cmd in "${!flags[@]}"; do
  printf '%s\n' "$out" | grep -q "^  $cmd " || { echo "FAIL: cuspidal --help does not list $cmd"; fail=1; }
done
version=$(sed -n 's/^project(cuspidal VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
out=$("$bin" --version); code=$?
[ $code -eq 0 ] && [ "$out" = "cuspidal $version" ] || { echo "FAIL: --version: exit $code, '$out' (expected $version)"; fail=1; }
for cmd in cusps design path; do
  out=$("$bin" $cmd --version); code=$?
  [ $code -eq 0 ] && [ "$out" = "cuspidal $version" ] || { echo "FAIL: $cmd --version: exit $code, '$out'"; fail=1; }
done
# A mistyped command: exit 2 and the nearest command suggested; a far one: no suggestion.
err=$("$bin" desing 2>&1 >/dev/null); code=$?
[ $code -eq 2 ] && printf '%s' "$err" | grep -q "did you mean 'design'" || { echo "FAIL: 'desing': exit $code, '$err'"; fail=1; }
err=$("$bin" xyzzyq 2>&1 >/dev/null)
printf '%s' "$err" | grep -q "did you mean" && { echo "FAIL: 'xyzzyq' got a suggestion: $err"; fail=1; }
# Unknown flags and flags given a value they do not take: exit 2, the flag named.
for args in "cusps --geometry zein2006 --L1 5 --frobnicate" "merge --outpt x a.jsonl" "cusps --geometry zein2006 --L1 5 --json=1"; do
  err=$("$bin" $args 2>&1 >/dev/null); code=$?
  flag=$(printf '%s' "$args" | grep -o -- '--[a-z]*[=]\?[0-9]*$' | sed 's/=.*//')
  [ $code -eq 2 ] && printf '%s' "$err" | grep -q -- "$flag" || { echo "FAIL: '$args': exit $code, '$err'"; fail=1; }
done
err=$("$bin" cusps --geometry zein2006 --L1 5 --frobnicate 2>&1); printf '%s' "$err" | grep -q "unknown flag" ||
  { echo "FAIL: unknown flag message: $err"; fail=1; }
[ $fail -eq 0 ] && echo "help_contract: all checks passed"
exit $fail
