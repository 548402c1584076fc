#!/usr/bin/env bash
# The command contract of `cuspidal family --at-L1` (issue 27, docs/families.md, "Columns"): d1, d2,
# d3 refused (exit 2 naming --at-L1, the field named as the reason), a bad X or a single member
# refused naming the flag; a column's JSON keys (the interval keys of `design` with the parameter's
# name), its text section, and the map written with the column marked.
# Usage: family_column.sh BIN SRC_DIR
set -u
bin="$1"
fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
base=11,3,9,5,3,4

check_bad() {  # flag, expected text, args...
  local flag="$1" text="$2"; shift 2
  err=$("$bin" family "$@" 2>&1 >/dev/null); code=$?
  if [ $code -ne 2 ] || ! printf '%s' "$err" | grep -q -- "$flag" || ! printf '%s' "$err" | grep -q -- "$text"; then
    echo "FAIL: family $*: exit $code, '$err' (expected 2 naming $flag and '$text')"; fail=1
  fi
}
for p in d1=4..6:3 d2=2.5..3.5:3 d3=3.5..4.5:3; do
  check_bad --at-L1 "field" --geometry "$base" --vary "$p" --at-L1 7 --no-progress
done
check_bad --at-L1 "> 0" --geometry "$base" --vary a3y=9..10:2 --at-L1 0 --no-progress
check_bad --at-L1 "" --geometry "$base" --vary a3y=9..10:2 --at-L1 seven --no-progress
check_bad --vary "N >= 2" --geometry "$base" --vary a3y=9..9:1 --at-L1 7 --no-progress

"$bin" family --geometry "$base" --vary a3y=9..9.5:2 --at-L1 7 --threads 2 --json --no-progress \
  --plot "$tmp/map.svg" >"$tmp/out.json" || { echo "FAIL: family --at-L1 exited $?"; exit 1; }
python3 - "$tmp/out.json" <<'PY' || fail=1
import json, sys
d = json.load(open(sys.argv[1]))
c = d["column"]
for k in ["variable", "L1", "from", "to", "certified", "intervals", "critical_values", "max_count", "cusp_polynomial",
          "critical_polynomials", "engine_calls", "timings_ms"]:
    assert k in c, k
assert c["variable"] == "a3y" and c["L1"] == "7" and c["from"] == "9" and c["to"] == "9.5", c
assert c["cusp_polynomial"]["proved"] is True
iv = c["intervals"]
assert iv and iv[0]["a3y_low"] == "9" and iv[-1]["a3y_high"] == "9.5", iv
for i in iv:
    for k in ["a3y_low", "a3y_high", "a3y_low_included", "a3y_high_included", "count", "certified",
              "count_holds_everywhere", "undecided_at", "samples"]:
        assert k in i, k
print("column ok:", [(i["a3y_low"], i["a3y_high"], i["count"]) for i in iv])
PY
grep -q "exact column, L1 = 7" "$tmp/map.svg" || { echo "FAIL: the map does not mark the column"; fail=1; }
"$bin" family --geometry "$base" --vary a3y=9..9.5:2 --at-L1 7 --threads 2 --no-progress >"$tmp/out.txt" || fail=1
grep -q "^Column at L1 = 7, a3y in \[9, 9.5\]" "$tmp/out.txt" || { echo "FAIL: no column section in the text"; fail=1; }
exit $fail
