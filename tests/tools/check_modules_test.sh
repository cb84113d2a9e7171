#!/usr/bin/env bash
# ctest tools/check_modules: the module graph of the tree has no cycle, and the check does fail,
# naming the cycle and a file behind each edge, on a small tree that has one.
set -euo pipefail
root="${1:?usage: check_modules_test.sh SOURCE_DIR}"
script="$root/scripts/check_modules.sh"

"$script" "$root"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/include/mmvo/low" "$tmp/include/mmvo/high" "$tmp/src/high" "$tmp/src/low" "$tmp/apps"
printf '#pragma once\n' > "$tmp/include/mmvo/low/a.h"
printf '#include "mmvo/low/a.h"\n' > "$tmp/include/mmvo/high/b.h"
printf '#include "mmvo/high/b.h"\n#include "mmvo/mmvo.h"\n' > "$tmp/apps/tool.cc"
out="$("$script" "$tmp")" || { echo "FAIL: an acyclic tree was reported as cyclic"; exit 1; }
grep -q "layer 0: low" <<< "$out" || { echo "FAIL: expected 'layer 0: low' in: $out"; exit 1; }

# The deliberate cycle: low's source includes high's internal header, high includes low.
printf '#include "high/internal.h"\n' > "$tmp/src/low/a.cc"
printf '#pragma once\n' > "$tmp/src/high/internal.h"
if err="$("$script" "$tmp" 2>&1)"; then
  echo "FAIL: the cycle low -> high -> low was not found"; exit 1
fi
grep -q "module cycle: high -> low -> high\|module cycle: low -> high -> low" <<< "$err" ||
  { echo "FAIL: the message does not name the cycle: $err"; exit 1; }
grep -q "src/low/a.cc" <<< "$err" || { echo "FAIL: the message does not name the file behind low -> high: $err"; exit 1; }
echo "check_modules_test: the tree is acyclic; a deliberate cycle is reported: $(head -1 <<< "$err")"
