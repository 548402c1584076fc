#!/usr/bin/env bash
# The module layering as a test: every #include "dir/..." of a module must point to a module it
# may depend on (the arrows of docs/architecture.md); apps/ holds three kinds of module
# (apps/edges, apps/analyses, apps/frontends) and nothing else: no source file and no module
# outside a kind, and a kind may only use the kinds below it (frontends -> analyses -> edges).
set -euo pipefail
root="${1:?usage: check_layering.sh SOURCE_DIR}"
cd "$root"
declare -A allowed=(
  [algebra]="algebra"
  [kinematics]="algebra kinematics"
  [roots]="algebra kinematics roots"
  [elimination]="algebra kinematics roots elimination"
  [apps/edges/files]="algebra apps/edges/files"
  [apps/edges/io]="algebra kinematics apps/edges/files apps/edges/io"
  [apps/edges/plot]="algebra apps/edges/files apps/edges/plot"
  [apps/analyses/engine]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/analyses/engine"
  [apps/analyses/curves]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/edges/plot apps/analyses/engine apps/analyses/curves"
  [apps/analyses/sweep]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/edges/plot apps/analyses/engine apps/analyses/curves apps/analyses/sweep"
  [apps/analyses/path]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/edges/plot apps/analyses/engine apps/analyses/curves apps/analyses/path"
  [apps/analyses/mode_change]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/analyses/engine apps/analyses/curves apps/analyses/path apps/analyses/mode_change"
  [apps/analyses/batch]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/analyses/engine apps/analyses/sweep apps/analyses/batch"
  [apps/analyses/family]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/edges/plot apps/analyses/engine apps/analyses/curves apps/analyses/sweep apps/analyses/batch apps/analyses/family"
  [apps/frontends/cli]="algebra kinematics roots elimination apps/edges/io apps/edges/files apps/edges/plot apps/analyses/engine apps/analyses/curves apps/analyses/sweep apps/analyses/path apps/analyses/batch apps/analyses/mode_change apps/analyses/family apps/frontends/cli"
  [apps/frontends/python]="apps/frontends/cli"
)
status=0
for module in "${!allowed[@]}"; do
  [ -d "$module" ] || { echo "missing module folder $module"; status=1; continue; }
  while IFS= read -r -d '' f; do
    while IFS= read -r inc; do
      if [[ $inc == apps/* ]]; then target=$(echo "$inc" | cut -d/ -f1-3); else target=${inc%%/*}; fi
      ok=0
      for a in ${allowed[$module]}; do [ "$target" = "$a" ] && ok=1; done
      if [ $ok -eq 0 ]; then echo "$f includes \"$inc\": $module may not depend on $target"; status=1; fi
    done < <(grep -oE '^#include "[a-z_]+/[^"]+"' "$f" | sed -E 's/#include "(.*)"/\1/')
  done < <(find "$module" -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0)
done
# The command-line library (CLI11) and the terminal belong to apps/frontends/cli alone.
cli_users=$(grep -rlE '^#include <CLI/' --include='*.cpp' --include='*.hpp' algebra kinematics roots elimination apps | grep -v '^apps/frontends/cli/' || true)
if [ -n "$cli_users" ]; then echo "command-line headers outside apps/frontends/cli: $cli_users"; status=1; fi
# Cairo belongs to apps/edges/plot alone (the one figure back end).
cairo_users=$(grep -rlE '^#include <cairo' --include='*.cpp' --include='*.hpp' algebra kinematics roots elimination apps tests bench | grep -v '^apps/edges/plot/' || true)
if [ -n "$cairo_users" ]; then echo "Cairo used outside apps/edges/plot: $cairo_users"; status=1; fi
loose=$(find apps apps/edges apps/analyses apps/frontends -maxdepth 1 -type f \( -name '*.cpp' -o -name '*.hpp' \))
if [ -n "$loose" ]; then echo "source files outside a module of apps/: $loose"; status=1; fi
# Every folder of apps/ is a kind, every folder of a kind is a module listed above.
for d in apps/*/; do
  case "${d%/}" in apps/edges|apps/analyses|apps/frontends) ;; *) echo "apps/ holds ${d%/}, which is not a kind (edges, analyses, frontends)"; status=1 ;; esac
done
for d in apps/*/*/; do
  m=${d%/}
  [ -n "${allowed[$m]+x}" ] || { echo "module $m is not in the layering's list"; status=1; }
done
# A kind uses only itself and the kinds below it: an edge never includes an analysis or a front
# end, an analysis never a front end.
rank() { case "$1" in apps/edges/*) echo 1 ;; apps/analyses/*) echo 2 ;; apps/frontends/*) echo 3 ;; *) echo 0 ;; esac; }
for module in "${!allowed[@]}"; do
  for a in ${allowed[$module]}; do
    if [ "$(rank "$a")" -gt "$(rank "$module")" ]; then echo "$module may not depend on $a (a kind above it)"; status=1; fi
  done
done
[ $status -eq 0 ] && echo "layering: every include points down"
exit $status
