#!/usr/bin/env bash
# Byte-identity of two builds, for changes that must not move a single pose (refactors):
#   ./scripts/identity_check.sh OLD_APPS_DIR [NEW_APPS_DIR] [--out DIR] [--quick]
# OLD_APPS_DIR holds the earlier build's mmvo_replay and mmvo_synth (e.g. a copy of build/apps taken
# before the change); NEW_APPS_DIR defaults to build/apps. Renders the test sequences with both
# builds' mmvo_synth (their files must be identical), then replays every configuration of config/
# sequentially with both mmvo_replay on every sequence (rendered, plus the TUM clips in ../shared/data
# when present) and compares the trajectories, the keyframe files and the per-frame reports without
# their timing columns (*_ms, which measure the machine). Prints one line per run and exits 1 on
# any difference (every run is still compared); the old build's runs are reused while its binaries stay the same. --quick: 100 frames a run.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

old="" new="$MMVO_BUILD/apps" out="$MMVO_BUILD/identity" max_frames=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --quick) max_frames=100; shift ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "identity_check.sh: unknown option '$1'" >&2; exit 2 ;;
    *) if [ -z "$old" ]; then old="$1"; else new="$1"; fi; shift ;;
  esac
done
[ -n "$old" ] || { echo "identity_check.sh: usage: identity_check.sh OLD_APPS_DIR [NEW_APPS_DIR]" >&2; exit 2; }
for d in "$old" "$new"; do
  for tool in mmvo_replay mmvo_synth; do
    [ -x "$d/$tool" ] || { echo "identity_check.sh: $d/$tool is not an executable" >&2; exit 2; }
  done
done
mkdir -p "$out/sequences" "$out/runs"

# name|mmvo_synth arguments (configuration files are relative to the repository)
scenes=(
  "handheld|--frames 300 --trajectory handheld --seed 1"
  "planar|--frames 300 --trajectory planar --seed 1"
  "blackout|--frames 600 --config config/synthetic/imu_blackout.yaml"
  "fast_rotation|--frames 450 --config config/synthetic/imu_fast_rotation.yaml"
  "blur|--frames 450 --config config/synthetic/imu_blur.yaml"
  "indoormcd|--frames 150 --layout indoormcd --seed 4"
)
rolling_yaml="$out/sequences/rolling.yaml"
printf 'synthetic:\n  readout_ms: 30\n' > "$rolling_yaml"
scenes+=("rolling|--frames 300 --trajectory handheld --speed 2 --seed 3 --config $rolling_yaml")

differ=0
sequences=()
cd "$MMVO_ROOT"
for entry in "${scenes[@]}"; do
  name="${entry%%|*}"
  read -r -a args <<< "${entry#*|}"
  for side in old new; do
    dir="$out/sequences/$side/$name"
    if [ ! -d "$dir" ]; then
      bin="$old"; [ "$side" = new ] && bin="$new"
      "$bin/mmvo_synth" --out "$dir" --force --quiet "${args[@]}" > /dev/null
    fi
  done
  if ! diff -r -q "$out/sequences/old/$name" "$out/sequences/new/$name" > /dev/null; then
    echo "DIFFER  synth $name: the rendered sequences are not identical"; differ=1
  fi
  sequences+=("$out/sequences/new/$name")
done
for clip in "$MMVO_ROOT"/../shared/data/*/; do
  [ -f "$clip/rgb.txt" ] && sequences+=("$(cd "$clip" && pwd)")
done

configs=()
for f in config/*.yaml; do configs+=("$(basename "$f" .yaml)"); done

# The per-frame report without its timing columns.
strip_times() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = ($i !~ /_ms$/) }
           { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}

# The old build's runs are kept between calls while its binaries and the frame count stay the same.
stamp="$(cat "$old/mmvo_replay" "$old/mmvo_synth" | md5sum | cut -d' ' -f1) ${max_frames:-all}"
if [ "$(cat "$out/runs/old.stamp" 2> /dev/null || true)" != "$stamp" ]; then
  rm -f "$out/runs/old."*
  echo "$stamp" > "$out/runs/old.stamp"
fi

runs=0
for seq in "${sequences[@]}"; do
  for config in "${configs[@]}"; do
    tag="$(basename "$seq")_$config"
    extra=(); [ -n "$max_frames" ] && extra=(--max-frames "$max_frames")
    for side in old new; do
      bin="$old"; [ "$side" = new ] && bin="$new"
      base="$out/runs/$side.$tag"
      if [ "$side" = old ] && [ -f "$base.csv.notime" ]; then continue; fi
      "$bin/mmvo_replay" "$seq" --config "$config" --out "$base.txt" --frames-report "$base.csv" \
        --keyframes-out "$base.kf.txt" --no-progress --log-level error "${extra[@]}" > /dev/null 2> "$base.log" ||
        echo "exit $?" >> "$base.log"
      strip_times "$base.csv" > "$base.csv.notime"
    done
    what=()
    for ext in txt kf.txt csv.notime log; do
      cmp -s "$out/runs/old.$tag.$ext" "$out/runs/new.$tag.$ext" || what+=("$ext")
    done
    runs=$((runs + 1))
    if [ ${#what[@]} -eq 0 ]; then
      echo "same    $tag ($(grep -vc '^#' "$out/runs/new.$tag.txt") poses)"
    else
      echo "DIFFER  $tag: ${what[*]}"; differ=1
    fi
  done
done
if [ "$differ" -ne 0 ]; then echo "identity_check: differences found (files in $out/runs)"; exit 1; fi
echo "identity_check: $runs runs on ${#sequences[@]} sequences identical (trajectories, keyframes, per-frame reports without times)"
