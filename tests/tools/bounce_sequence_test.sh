#!/usr/bin/env bash
# ctest tools/bounce_sequence: scripts/bounce_sequence.sh on a small made-up TUM folder — frame
# order forward / backward / forward, increasing timestamps with the backward pass mirrored, the
# images named by absolute path, the ground truth mapped alike — and its refusals (a non-empty
# output folder, a bad pass count, a missing list).
set -euo pipefail
root="${1:?usage: bounce_sequence_test.sh SOURCE_DIR}"
script="$root/scripts/bounce_sequence.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
in="$tmp/seq"
mkdir -p "$in"
printf '# color images\n# file: x\n# timestamp filename\n' > "$in/rgb.txt"
printf '# depth maps\n# file: x\n# timestamp filename\n' > "$in/depth.txt"
printf '# ground truth\n# file: x\n# timestamp tx ty tz qx qy qz qw\n' > "$in/groundtruth.txt"
for k in 0 1 2 3; do
  printf '10.%d00000 rgb/%d.png\n' "$k" "$k" >> "$in/rgb.txt"
  printf '10.%d10000 depth/%d.png\n' "$k" "$k" >> "$in/depth.txt"
  printf '10.%d00000 %d 0 0 0 0 0 1\n' "$k" "$k" >> "$in/groundtruth.txt"
done
fail() { echo "FAIL: $*"; exit 1; }
"$script" "$in" "$tmp/out" 3 > /dev/null
mapfile -t rgb < <(grep -v '^#' "$tmp/out/rgb.txt")
[ "${#rgb[@]}" -eq 12 ] || fail "expected 12 frames, got ${#rgb[@]}"
order=$(for l in "${rgb[@]}"; do basename "${l#* }" .png; done | tr -d '\n')
[ "$order" = "012332100123" ] || fail "frame order $order, expected 012332100123"
[[ "${rgb[0]#* }" == "$in/rgb/0.png" ]] || fail "not an absolute path: ${rgb[0]}"
prev=0
for l in "${rgb[@]}"; do
  t=${l%% *}
  awk -v a="$prev" -v b="$t" 'BEGIN { exit !(b > a) }' || fail "timestamps do not increase at $l"
  prev=$t
done
# Pass 1 starts one period (0.1 s) after pass 0 ends and mirrors it: frame 3 at 10.4, frame 0 at 10.7.
[ "${rgb[4]%% *}" = "10.400000" ] && [ "${rgb[7]%% *}" = "10.700000" ] || fail "pass 1 times: ${rgb[4]} / ${rgb[7]}"
gt=$(grep -v '^#' "$tmp/out/groundtruth.txt" | awk '$1 == "10.700000" { print $2 }')
[ "$gt" = "0" ] || fail "the ground truth at 10.7 s is not frame 0's pose: '$gt'"
depth=$(grep -v '^#' "$tmp/out/depth.txt" | wc -l)
[ "$depth" -eq 12 ] || fail "expected 12 depth entries, got $depth"
# Refusals, each naming what is wrong, and nothing written.
if err=$("$script" "$in" "$tmp/out" 3 2>&1); then fail "a non-empty output folder was overwritten"; fi
grep -q "not empty" <<< "$err" || fail "no reason given: $err"
if err=$("$script" "$in" "$tmp/out2" 0 2>&1); then fail "0 passes accepted"; fi
grep -q "PASSES" <<< "$err" || fail "no reason given: $err"
rm "$in/depth.txt"
if err=$("$script" "$in" "$tmp/out3" 2 2>&1); then fail "a missing depth.txt accepted"; fi
grep -q "depth.txt" <<< "$err" || fail "the missing file is not named: $err"
[ ! -e "$tmp/out3" ] || fail "an output folder was created for a failed run"
echo "bounce_sequence_test: 12 frames in 3 passes, mirrored times, ground truth mapped; refusals named"
