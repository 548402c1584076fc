#!/usr/bin/env bash
# The regression set (tests/regression/commands.txt): every output of cusps, dk, curves, path,
# design, sweep and batch on it, timings aside, is the one stored in tests/regression/expected
# (the whole normalised output, or its SHA-256 when it is over 64 KB). A refactoring must leave
# them all identical. `regression_outputs.sh BIN SRC --update` stores the current outputs.
set -euo pipefail
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$(cd "$2" && pwd)"
update="${3:-}"
reg="$src/tests/regression"
failed=0
while IFS='|' read -r name args; do
  name="$(echo "$name" | xargs)"
  [[ -z "$name" || "$name" == \#* ]] && continue
  args="${args//\{DATA\}/$src/data}"
  scratch="$(mktemp -d)"
  actual="$scratch.out"
  # shellcheck disable=SC2086
  (cd "$scratch" && "$bin" $args > stdout.txt 2> /dev/null) || echo "exit status $?" >> "$scratch/stdout.txt"
  {
    echo "== stdout"
    python3 "$reg/normalize.py" "$scratch" < "$scratch/stdout.txt"
    (cd "$scratch" && find . -type f ! -name stdout.txt | LC_ALL=C sort) | while read -r f; do
      echo "== file $f"
      python3 "$reg/normalize.py" "$scratch" < "$scratch/$f"
    done
  } > "$actual"
  size=$(wc -c < "$actual")
  if [[ "$update" == "--update" ]]; then
    rm -f "$reg/expected/$name.txt" "$reg/expected/$name.sha256"
    if (( size > 65536 )); then sha256sum < "$actual" | cut -d' ' -f1 > "$reg/expected/$name.sha256"
    else cp "$actual" "$reg/expected/$name.txt"; fi
  elif [[ -f "$reg/expected/$name.txt" ]]; then
    if ! diff -u "$reg/expected/$name.txt" "$actual" > "$scratch.diff"; then
      echo "FAIL $name: the output changed"; head -40 "$scratch.diff"; failed=1
    fi
  elif [[ -f "$reg/expected/$name.sha256" ]]; then
    if [[ "$(sha256sum < "$actual" | cut -d' ' -f1)" != "$(cat "$reg/expected/$name.sha256")" ]]; then
      echo "FAIL $name: the output changed (SHA-256; run with --update in a scratch clone and diff)"; failed=1
    fi
  else
    echo "FAIL $name: no expected output stored"; failed=1
  fi
  rm -rf "$scratch" "$scratch.out" "$scratch.diff"
done < "$reg/commands.txt"
exit $failed
