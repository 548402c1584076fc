#!/usr/bin/env bash
# Installs the Debian 12 packages cuspidal needs (when root and something is missing),
# then configures and builds into build/. Sourced by demo.sh and test.sh.
set -euo pipefail
root_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
packages=(build-essential cmake pkg-config libgmp-dev libmpfr-dev libboost-dev
          libcgal-dev libflint-dev libflint-arb-dev catch2 libcairo2-dev python3
          nlohmann-json3-dev libcli11-dev
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)
# What only the tests use: a one-node Slurm and GNU parallel for the cluster recipes
# (tests/cluster), sympy to read the exported polynomials back (tests/cli/export_contract.sh).
# demo.sh (CUSPIDAL_TARGETS set) does without them.
if [ -z "${CUSPIDAL_TARGETS:-}" ]; then
  packages+=(slurmctld slurmd slurm-client munge parallel python3-sympy)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    echo "setup: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "setup: missing packages: ${missing[*]} (run as root or install them)" >&2
    exit 1
  fi
fi
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$root_dir" -B "$root_dir/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
# CUSPIDAL_TARGETS: only these targets (demo.sh builds just the binary); default: everything.
if [ -n "${CUSPIDAL_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$root_dir/build" -j "$jobs" --target $CUSPIDAL_TARGETS
else
  cmake --build "$root_dir/build" -j "$jobs"
fi
