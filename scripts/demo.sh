#!/usr/bin/env bash
# The main job on the paper's manipulator: the certified cusps of zein2006 at L1 = 14.98, then
# the design's complete certified classification over every L1 > 0 (about 15 s on 2 cores).
set -euo pipefail
root_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Only the binary: the first answer does not wait for the tests and benchmarks to build.
CUSPIDAL_TARGETS=cuspidal bash "$root_dir/scripts/setup.sh"
"$root_dir/build/bin/cuspidal" cusps --geometry zein2006 --L1 14.98 --explain "$@"
echo
"$root_dir/build/bin/cuspidal" design --geometry zein2006 --threads 2 --no-progress
