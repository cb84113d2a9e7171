#!/bin/bash
# Writes a TUM RGB-D folder that plays SEQUENCE_DIR forward, backward, forward, ... PASSES times:
# one continuous camera path over the same ground, for measuring how a tracker does when it comes
# back over what it mapped (docs/benchmarks/relocalisation.md, map reuse). The lists name the
# original images by absolute path (nothing is copied); timestamps are re-based so that they
# increase, with the backward passes' mirrored about their turning point; the ground truth is
# mapped the same way (samples within the colour frames' time span). Accelerometer and IMU files
# are left out: a backward pass has no physical IMU.
#
#   scripts/bounce_sequence.sh SEQUENCE_DIR OUT_DIR PASSES
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 SEQUENCE_DIR OUT_DIR PASSES" >&2
  exit 2
fi
in=$(cd "$1" && pwd) || { echo "$0: $1: not a folder" >&2; exit 1; }
out=$2
passes=$3
[[ "$passes" =~ ^[1-9][0-9]*$ ]] || { echo "$0: PASSES must be a positive integer, got '$passes'" >&2; exit 1; }
for f in rgb.txt depth.txt groundtruth.txt; do
  [ -r "$in/$f" ] || { echo "$0: $in/$f: missing or unreadable" >&2; exit 1; }
done
if [ -e "$out" ] && [ -n "$(ls -A "$out" 2>/dev/null)" ]; then
  echo "$0: $out: exists and is not empty (nothing written)" >&2
  exit 1
fi
mkdir -p "$out"
[ -r "$in/camera.yaml" ] && cp "$in/camera.yaml" "$out/"
# The colour frames' first and last timestamps and the frame period.
read -r t0 t1 period < <(awk '!/^#/ && NF >= 2 { t[n++] = $1 } END {
  if (n < 2) { print "x"; exit } printf "%.6f %.6f %.6f\n", t[0], t[n-1], (t[n-1] - t[0]) / (n - 1) }' "$in/rgb.txt")
[ "$t0" != "x" ] || { echo "$0: $in/rgb.txt: fewer than two frames" >&2; exit 1; }
# One list: each pass's entries within [t0 - margin, t1 + margin], time-mapped, in increasing time.
# Pass p starts at t0 + p * (t1 - t0 + period); forward passes shift, backward ones mirror.
remap() {  # file, margin [s], whether the second column is a path (1) or pose numbers (0)
  awk -v t0="$t0" -v t1="$t1" -v period="$period" -v passes="$passes" -v margin="$2" -v dir="$in" -v ispath="$3" '
    BEGIN { n = 0 }
    /^#/ { if (NR <= 3) print; next }
    NF < 2 { next }
    { t[n] = $1; $1 = ""; rest[n] = substr($0, 2); n++ }
    END {
      span = t1 - t0 + period
      for (p = 0; p < passes; ++p) {
        for (k = 0; k < n; ++k) {
          i = (p % 2 == 0) ? k : n - 1 - k
          if (t[i] < t0 - margin || t[i] > t1 + margin) continue
          nt = (p % 2 == 0) ? t0 + p * span + (t[i] - t0) : t0 + p * span + (t1 - t[i])
          r = rest[i]
          if (ispath == 1 && substr(r, 1, 1) != "/") r = dir "/" r
          printf "%.6f %s\n", nt, r
        }
      }
    }' "$1"
}
remap "$in/rgb.txt" 1 1 > "$out/rgb.txt"
remap "$in/depth.txt" 0.05 1 > "$out/depth.txt"
remap "$in/groundtruth.txt" 0 0 > "$out/groundtruth.txt"
echo "$out: $(grep -vc '^#' "$out/rgb.txt") colour frames in $passes passes of $in"
