#!/usr/bin/env python3
"""same_lines.py MERGED REFERENCE [EXPECTED_LINES]: the two batch outputs (both written by
`cuspidal merge`, so sorted) hold the same lines in the same order, apart from the slice timing
`time_ms`; each line is complete JSON, keys are unique. Exit 1 with the first difference."""
import json
import sys


def load(path):
    rows = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if not line.endswith("\n"):
                sys.exit(f"{path}:{n}: torn last line")
            d = json.loads(line)
            d.pop("time_ms", None)
            rows.append(json.dumps(d, sort_keys=True))
    keys = [(json.loads(r).get("line"), json.loads(r).get("id"), json.loads(r).get("L1")) for r in rows]
    if len(set(keys)) != len(keys):
        sys.exit(f"{path}: a key occurs twice")
    return rows


a, b = load(sys.argv[1]), load(sys.argv[2])
if len(sys.argv) > 3 and len(b) != int(sys.argv[3]):
    sys.exit(f"{sys.argv[2]}: {len(b)} lines, expected {sys.argv[3]}")
if len(a) != len(b):
    sys.exit(f"{sys.argv[1]}: {len(a)} lines, {sys.argv[2]}: {len(b)}")
for n, (x, y) in enumerate(zip(a, b), 1):
    if x != y:
        sys.exit(f"line {n} differs:\n  {x[:300]}\n  {y[:300]}")
print(f"OK: {len(a)} lines equal to the unsharded run (time_ms ignored)")
