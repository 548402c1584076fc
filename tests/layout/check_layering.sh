#!/usr/bin/env bash
# The module layering as a test: every #include "dir/..." of a module must point to a module it
# may depend on (the arrows of docs/architecture.md), and no source file sits at the top of apps/.
set -euo pipefail
root="${1:?usage: check_layering.sh SOURCE_DIR}"
cd "$root"
declare -A allowed=(
  [algebra]="algebra"
  [kinematics]="algebra kinematics"
  [roots]="algebra kinematics roots"
  [elimination]="algebra kinematics roots elimination"
  [apps/files]="algebra apps/files"
  [apps/io]="algebra kinematics apps/files apps/io"
  [apps/plot]="algebra apps/files apps/plot"
  [apps/engine]="algebra kinematics roots elimination apps/io apps/files apps/engine"
  [apps/curves]="algebra kinematics roots elimination apps/io apps/files apps/plot apps/engine apps/curves"
  [apps/sweep]="algebra kinematics roots elimination apps/io apps/files apps/plot apps/engine apps/curves apps/sweep"
  [apps/path]="algebra kinematics roots elimination apps/io apps/files apps/plot apps/engine apps/curves apps/path"
  [apps/batch]="algebra kinematics roots elimination apps/io apps/files apps/engine apps/batch"
  [apps/cli]="algebra kinematics roots elimination apps/io apps/files apps/plot apps/engine apps/curves apps/sweep apps/path apps/batch apps/cli"
  [apps/python]="apps/cli"
)
status=0
for module in "${!allowed[@]}"; do
  [ -d "$module" ] || { echo "missing module folder $module"; status=1; continue; }
  while IFS= read -r -d '' f; do
    while IFS= read -r inc; do
      if [[ $inc == apps/* ]]; then target=$(echo "$inc" | cut -d/ -f1-2); else target=${inc%%/*}; fi
      ok=0
      for a in ${allowed[$module]}; do [ "$target" = "$a" ] && ok=1; done
      if [ $ok -eq 0 ]; then echo "$f includes \"$inc\": $module may not depend on $target"; status=1; fi
    done < <(grep -oE '^#include "[a-z_]+/[^"]+"' "$f" | sed -E 's/#include "(.*)"/\1/')
  done < <(find "$module" -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0)
done
# The command-line library (CLI11) and the terminal belong to apps/cli alone.
cli_users=$(grep -rlE '^#include <CLI/' --include='*.cpp' --include='*.hpp' algebra kinematics roots elimination apps | grep -v '^apps/cli/' || true)
if [ -n "$cli_users" ]; then echo "command-line headers outside apps/cli: $cli_users"; status=1; fi
# Cairo belongs to apps/plot alone (the one figure back end).
cairo_users=$(grep -rlE '^#include <cairo' --include='*.cpp' --include='*.hpp' algebra kinematics roots elimination apps tests bench | grep -v '^apps/plot/' || true)
if [ -n "$cairo_users" ]; then echo "Cairo used outside apps/plot: $cairo_users"; status=1; fi
loose=$(find apps -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' \))
if [ -n "$loose" ]; then echo "source files at the top of apps/: $loose"; status=1; fi
[ $status -eq 0 ] && echo "layering: every include points down"
exit $status
