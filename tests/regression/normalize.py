"""Prints a command's output with what may differ between runs removed: timings (keys named
*_ms, timings_ms, ms, seconds, elapsed) and the scratch directory's path. JSON documents and
JSON lines are normalised as data (sorted keys; JSON lines sorted); any other text is kept as it
is."""
import json
import re
import sys

TIMING = re.compile(r"(^|_)(ms|seconds|elapsed|timings)($|_)")


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if not TIMING.search(k)}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def normal(text, scratch):
    text = text.replace(scratch, "SCRATCH")
    try:
        return json.dumps(strip(json.loads(text)), sort_keys=True, indent=1) + "\n"
    except ValueError:
        pass
    lines, all_json = [], True
    for line in text.splitlines():
        try:
            lines.append(json.dumps(strip(json.loads(line)), sort_keys=True))
        except ValueError:
            lines.append(line)
            all_json = False
    if all_json:  # JSON lines (a batch's output): written in the order the workers finish
        lines.sort()
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(normal(sys.stdin.read(), sys.argv[1]))
