#!/usr/bin/env python3
"""docs_match.py SRC_DIR FILE...: docs/batch.md shows each scripts/cluster FILE verbatim, in the
fenced block right after the line `<!-- scripts/cluster/FILE -->`, so that the recipes the docs
show are the files the cluster tests run."""
import pathlib
import sys

src = pathlib.Path(sys.argv[1])
doc = (src / "docs" / "batch.md").read_text(encoding="utf-8").splitlines(keepends=True)
bad = 0
for name in sys.argv[2:]:
    marker = f"<!-- scripts/cluster/{name} -->\n"
    want = (src / "scripts" / "cluster" / name).read_text(encoding="utf-8")
    if marker not in doc:
        print(f"docs/batch.md: no {marker.strip()}", file=sys.stderr); bad += 1; continue
    i = doc.index(marker) + 1
    if not doc[i].startswith("```"):
        print(f"docs/batch.md:{i + 1}: no fenced block after {marker.strip()}", file=sys.stderr); bad += 1; continue
    j = next(k for k in range(i + 1, len(doc)) if doc[k].startswith("```"))
    if "".join(doc[i + 1:j]) != want:
        print(f"docs/batch.md:{i + 2}-{j}: differs from scripts/cluster/{name}", file=sys.stderr); bad += 1
sys.exit(1 if bad else 0)
