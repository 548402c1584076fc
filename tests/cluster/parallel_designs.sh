#!/usr/bin/env bash
# Design records (docs/batch.md, "Design records") through the GNU parallel recipe of
# scripts/cluster/, unchanged: `generate --design` records and hand-made ones (a congruent design
# whose classification is not certified, a range of L1), with slice records mixed in, as 3 shards
# on 2 jobs of 1 worker; each line of the merged all.jsonl must equal the command run alone on its
# record (`design --json`, or `sweep --method critical-values` for a range; timings apart), and
# each slice line the `cusps --json` of its slice. Skips (status 77) when GNU parallel is missing.
# Usage: parallel_designs.sh BIN SRC_DIR
set -euo pipefail
BIN=$(readlink -f "$1")
SRC=$(cd "$2" && pwd)
HERE=$SRC/tests/cluster
# shellcheck source=tests/cluster/common.sh
source "$HERE/common.sh"
python3 "$HERE/docs_match.py" "$SRC" cusps-parallel.sh || { echo "FAIL: docs/batch.md and scripts/cluster/ differ" >&2; exit 1; }
command -v parallel > /dev/null || skip "GNU parallel missing (Debian 12: parallel)"
parallel --version 2> /dev/null | grep -q "GNU parallel" || skip "parallel is not GNU parallel (moreutils?)"

T=$(mktemp -d /tmp/cuspidal-parallel-designs.XXXXXX)
export CUSPIDAL_CLUSTER_TEST=$T     # marks every process of the recipe for the clean-up
export PARALLEL_HOME=$T/parallel-home TMPDIR=$T/tmp
mkdir -p "$PARALLEL_HOME" "$TMPDIR" "$T/run"
START=$(date +%s)
DEADLINE=$(( START + 280 ))
cleanup() {
  local rc=$?
  trap - EXIT INT TERM HUP
  kill_marked || rc=1
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

cd "$T/run"
export PATH="$(dirname "$BIN"):$PATH"   # the recipe calls `cuspidal`
"$BIN" generate --count 1 --seed 2027 --design --output gen.jsonl
python3 - <<'PY'
import json
recs = [json.loads(l) for l in open("gen.jsonl")]
small = {"a2": "20", "a3x": "12.8", "a3y": "9", "d1": "5", "d2": "3", "d3": "4"}
recs += [
    dict(small, id="small", L1="all"),
    dict(small, id="slices", L1=["12", "18"]),
    {"id": "congruent", "a2": "5", "a3x": "16/5", "a3y": "12/5", "d1": "5", "d2": "3", "d3": "4", "L1": "all"},
    dict(small, id="range", a3y="10.2", L1="all", **{"from": "10", "to": "25"}),
]
with open("designs.jsonl", "w") as f:
    for r in recs:
        f.write(json.dumps(r) + "\n")
PY

# ---- the documented line (docs/batch.md, "GNU parallel"), with the test's sizes
SHARDS=3 JOBS=2 THREADS=1 INPUT=designs.jsonl timeout $(( DEADLINE - $(date +%s) )) \
  bash "$SRC/scripts/cluster/cusps-parallel.sh" > run.log 2>&1 || { cat run.log >&2; fail "the recipe failed"; }
echo "recipe done ($(elapsed) s)"

# ---- every line against the command run alone on its record
timeout $(( DEADLINE - $(date +%s) )) python3 - "$BIN" <<'PY' || fail "a line differs from its command run alone"
import json, subprocess, sys
bin = sys.argv[1]
recs = [json.loads(l) for l in open("designs.jsonl")]
lines = [json.loads(l) for l in open("all.jsonl")]
def run(args):
    return json.loads(subprocess.run([bin] + args + ["--json", "--no-progress"], check=True,
                                     capture_output=True, text=True).stdout)
def strip(d):
    d = dict(d); d.pop("timings_ms", None); d.pop("threads", None); return d  # run details
seen, bad = set(), 0
for l in lines:
    r = recs[l["line"] - 1]
    seen.add((l["line"], l["L1"]))
    geometry = ",".join(r[k] for k in ("a2", "a3x", "a3y", "d1", "d2", "d3"))
    if l["L1"] == "all":
        if "from" in r:
            alone = run(["sweep", "--geometry", geometry, "--method", "critical-values", "--from", r["from"], "--to", r["to"]])
        else:
            alone = run(["design", "--geometry", geometry])
        same = strip(alone) == strip(l["design"]) and l["max_count"] == alone["max_count"] \
            and l["certified"] == alone["certified"]
        if r["id"] == "congruent":
            same = same and not l["certified"] and "uncertified_reason" in l
    else:
        alone = run(["cusps", "--geometry", geometry, "--L1", l["L1"], "--digits", "15"])
        same = alone["count"] == l["count"] and alone["certified"] == l["certified"] and alone["cusps"] == l["cusps"]
    print(("ok  " if same else "FAIL ") + f"line {l['line']} ({r['id']}) L1 {l['L1']}")
    bad += not same
want = {(n, "all") for n, r in enumerate(recs, 1) if r["L1"] == "all"} | \
       {(n, x) for n, r in enumerate(recs, 1) if r["L1"] != "all" for x in r["L1"]}
if seen != want or len(lines) != len(want):
    print(f"FAIL: the merged file holds {sorted(seen)}, expected {sorted(want)}"); bad += 1
sys.exit(1 if bad else 0)
PY
echo "parallel_designs: all checks passed ($(elapsed) s)"
