#!/usr/bin/env bash
# The C++ sources as .clang-format says: ./scripts/check_format.sh [--fix] [ROOT]
# Runs clang-format 14 (Debian 12's clang-format) over include/, src/, apps/, ros/ and tests/; lists
# every file it would change and exits 1 when there is one. --fix formats them in place instead.
# Another clang-format major version formats differently: the check refuses to run with one.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fix=0
while [ $# -gt 0 ]; do
  case "$1" in
    --fix) fix=1; shift ;;
    -h|--help) sed -n '2,5p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) root="$(cd "$1" && pwd)"; shift ;;
  esac
done
tool=""
for candidate in clang-format-14 clang-format; do
  if command -v "$candidate" > /dev/null 2>&1 && "$candidate" --version | grep -q "version 14\."; then
    tool="$candidate"; break
  fi
done
[ -n "$tool" ] || { echo "check_format: clang-format 14 not found (Debian 12: apt-get install clang-format)" >&2; exit 2; }
cd "$root"
mapfile -t files < <(find include src apps ros tests -type f \( -name '*.h' -o -name '*.cc' \) 2> /dev/null | LC_ALL=C sort)
if [ "$fix" -eq 1 ]; then
  "$tool" -i "${files[@]}"
  echo "check_format: formatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$tool" --dry-run -Werror "$f" > /dev/null 2>&1; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} file(s) not formatted as .clang-format says (./scripts/check_format.sh --fix):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted as .clang-format says"
