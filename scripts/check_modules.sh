#!/usr/bin/env bash
# The module graph from the #include lines, and a check that it has no cycle:
#   ./scripts/check_modules.sh [--graph] [ROOT]
# A file's module is its folder: include/mmvo/<m>/ and src/<m>/ are module <m>, apps/ is `apps`,
# ros/ is `ros`. `#include "mmvo/<m>/..."` and a library-internal `#include "<m>/..."` name module
# <m>; `mmvo_ros/...` names `ros`; the umbrella header mmvo/mmvo.h is left out (it includes every
# module on purpose). Prints the modules in layers (each only includes modules of lower layers) and
# exits 1 naming a cycle, with a file behind each of its edges, when there is one. --graph also
# prints every edge with the count of include lines behind it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
graph=0
while [ $# -gt 0 ]; do
  case "$1" in
    --graph) graph=1; shift ;;
    -h|--help) sed -n '2,9p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) root="$(cd "$1" && pwd)"; shift ;;
  esac
done
cd "$root"

# One line per include: "<from module> <to module> <file>".
edges() {
  local f
  while IFS= read -r f; do
    local from
    case "$f" in
      include/mmvo/*/*) from="${f#include/mmvo/}"; from="${from%%/*}" ;;
      src/*/*) from="${f#src/}"; from="${from%%/*}" ;;
      apps/*) from=apps ;;
      ros/*) from=ros ;;
      *) continue ;;
    esac
    sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f" | while IFS= read -r inc; do
      local to=""
      case "$inc" in
        mmvo/mmvo.h) ;;
        mmvo/*/*) to="${inc#mmvo/}"; to="${to%%/*}" ;;
        mmvo_ros/*) to=ros ;;
        */*) if [ -d "src/${inc%%/*}" ]; then to="${inc%%/*}"; fi ;;
      esac
      if [ -n "$to" ] && [ "$to" != "$from" ]; then echo "$from $to $f"; fi
    done
  done < <(find include src apps ros -type f \( -name '*.h' -o -name '*.cc' -o -name '*.cpp' \) 2> /dev/null | LC_ALL=C sort)
}

edges | LC_ALL=C sort | awk -v graph="$graph" '
  {
    key = $1 " " $2
    if (!(key in count)) { example[key] = $3; succ[$1] = succ[$1] " " $2 }
    count[key]++
    node[$1] = 1; node[$2] = 1
  }
  function visit(n,    i, k, list, m, j, cyc) {
    color[n] = 1; stack[++depth] = n
    k = split(succ[n], list, " ")
    for (i = 1; i <= k; ++i) {
      m = list[i]
      if (color[m] == 1) {
        cyc = m
        for (j = depth; j >= 1 && stack[j] != m; --j) cyc = stack[j] " -> " cyc
        cyc = m " -> " cyc
        printf "check_modules: module cycle: %s\n", cyc > "/dev/stderr"
        for (j = (j < 1 ? 1 : j); j < depth; ++j)
          printf "  %s -> %s: %s\n", stack[j], stack[j + 1], example[stack[j] " " stack[j + 1]] > "/dev/stderr"
        printf "  %s -> %s: %s\n", n, m, example[n " " m] > "/dev/stderr"
        found = 1
        return
      }
      if (color[m] == 0) { visit(m); if (found) return }
    }
    color[n] = 2; --depth
    # Layer: one above the highest module it includes.
    level[n] = 0
    for (i = 1; i <= k; ++i) if (level[list[i]] + 1 > level[n]) level[n] = level[list[i]] + 1
  }
  END {
    if (graph) { for (key in count) printf "edge %s (%d)\n", key, count[key] | "sort"; close("sort") }
    n = 0
    for (x in node) names[++n] = x
    # Deterministic order of the search.
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (names[j] < names[i]) { t = names[i]; names[i] = names[j]; names[j] = t }
    for (i = 1; i <= n && !found; ++i) if (color[names[i]] == 0) visit(names[i])
    if (found) exit 1
    top = 0
    for (i = 1; i <= n; ++i) if (level[names[i]] > top) top = level[names[i]]
    for (l = 0; l <= top; ++l) {
      line = ""
      for (i = 1; i <= n; ++i) if (level[names[i]] == l) line = line (line == "" ? "" : " ") names[i]
      printf "layer %d: %s\n", l, line
    }
    printf "check_modules: %d modules, no cycle\n", n
  }'
