#!/usr/bin/env bash
# The main job: ./scripts/run.sh [SEQUENCE_DIR] [--config NAME] [--set KEY=VALUE]... [more mmvo_replay options]
# Installs what is missing, builds Release into build/, runs mmvo_replay on the sequence (or, with
# none given, on a synthetic hand-held sequence it renders first), then evaluates against ground
# truth with mmvo_eval and writes trajectory, reports and plot into out/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

sequence=""
config="full_map"   # the tools' default, kDefaultConfigName in include/mmvo/pipeline/pipeline_config.h
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="${2:?--config needs a name}"; shift 2 ;;
    --config=*) config="${1#--config=}"; shift ;;
    --set|--camera|--max-frames|--log-level|--speed|--read-ahead) extra+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    -*) extra+=("$1"); shift ;;
    *) if [ -z "$sequence" ]; then sequence="$1"; else extra+=("$1"); fi; shift ;;
  esac
done

mmvo_install_deps
mmvo_build
bin="$MMVO_BUILD/apps"
out="$MMVO_ROOT/out"
mkdir -p "$out"

if [ -z "$sequence" ]; then
  sequence="$out/synthetic_handheld"
  if [ ! -f "$sequence/rgb.txt" ]; then
    mmvo_log "no sequence given: rendering the built-in synthetic hand-held sequence into $sequence"
    "$bin/mmvo_synth" --out "$sequence" --layout tum --trajectory handheld --frames 300
  fi
fi
if [ ! -d "$sequence" ]; then mmvo_log "error: sequence folder '$sequence' does not exist"; exit 2; fi

name="$(basename "$(cd "$sequence" && pwd)")_${config##*/}"
name="${name%.yaml}"
traj="$out/$name.txt"
mmvo_log "replaying $sequence with configuration '$config'"
"$bin/mmvo_replay" "$sequence" --config "$config" --out "$traj" --json "$out/$name.stats.json" \
  --frames-report "$out/$name.frames.csv" ${extra[@]+"${extra[@]}"}

gt=""
gt_args=()
if [ -f "$sequence/groundtruth.txt" ]; then gt="$sequence/groundtruth.txt"; fi
if [ -z "$gt" ] && [ -f "$sequence/gt.txt" ]; then gt="$sequence/gt.txt"; gt_args=(--gt-header-lines 2); fi
if [ -n "$gt" ]; then
  seq_args=()
  if [ -f "$sequence/rgb.txt" ]; then seq_args=(--sequence "$sequence"); fi
  mmvo_log "evaluating against $gt"
  "$bin/mmvo_eval" "$gt" "$traj" --delta 1s ${gt_args[@]+"${gt_args[@]}"} ${seq_args[@]+"${seq_args[@]}"} \
    --json "$out/$name.eval.json" --plot "$out/$name.png"
  mmvo_log "plot: $out/$name.png"
else
  mmvo_log "no ground truth in $sequence: trajectory written, nothing to evaluate"
fi
mmvo_log "outputs in $out/$name.*"
