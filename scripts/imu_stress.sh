#!/usr/bin/env bash
# The IMU stress scenes with and without the IMU: ./scripts/imu_stress.sh [--config NAME] [--out DIR]
# Renders config/synthetic/imu_{blackout,fast_rotation,blur}.yaml (600 / 450 / 450 frames; once, kept
# in DIR), replays each with tracker.imu.enabled true and false, evaluates against the ground truth
# (mmvo_eval, evo convention, RPE over 1 s) and prints a Markdown table, plus the IMU's per-frame
# cost from the replay's stage times. Uses the Release build in build/ (./scripts/test.sh makes it).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

config=full_map
out="$MMVO_BUILD/imu_stress"
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,6p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "imu_stress.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
apps="$MMVO_BUILD/apps"
for tool in mmvo_synth mmvo_replay mmvo_eval; do
  [ -x "$apps/$tool" ] || { echo "imu_stress.sh: $apps/$tool not built (run ./scripts/test.sh)" >&2; exit 1; }
done
mkdir -p "$out"

declare -A frames=([blackout]=600 [fast_rotation]=450 [blur]=450)
rows=()
for scene in blackout fast_rotation blur; do
  dir="$out/$scene"
  if [ ! -f "$dir/groundtruth.txt" ]; then
    mmvo_log "rendering $scene (${frames[$scene]} frames)"
    "$apps/mmvo_synth" --out "$dir" --frames "${frames[$scene]}" --force --quiet \
      --config "$MMVO_ROOT/config/synthetic/imu_$scene.yaml"
  fi
  for imu in true false; do
    base="$out/$scene.imu_$imu"
    mmvo_log "$scene, imu $imu"
    "$apps/mmvo_replay" "$dir" --config "$config" --set "tracker.imu.enabled=$imu" --out "$base.txt" \
      --json "$base.json" --no-progress --log-level warn >/dev/null
    "$apps/mmvo_eval" "$dir/groundtruth.txt" "$base.txt" --sequence "$dir" --json "$base.eval.json" \
      --log-level warn >/dev/null
    rows+=("$scene $imu $base")
  done
done

/usr/bin/python3 - "${rows[@]}" <<'PY'
import json, sys
print("| scene | IMU | origins | loss events | predicted | completeness | ATE rmse [m] | RPE(1 s) rmse [m/s] | RPE rot [deg/s] | IMU ms/frame |")
print("|---|---|---|---|---|---|---|---|---|---|")
for row in sys.argv[1:]:
    scene, imu, base = row.split(" ", 2)
    s = json.load(open(base + ".json"))
    e = json.load(open(base + ".eval.json"))
    imu_ms = s.get("stages", {}).get("imu", {}).get("mean_ms")
    print(f"| {scene} | {'on' if imu == 'true' else 'off'} | {s['origins']} | {s['lost_events']} | "
          f"{s['predicted_frames']} | {e['completeness']:.4f} | {e['ate_rmse_m']:.4f} | "
          f"{e['rpe_trans_rmse_m']:.4f} | {e['rpe_rot_rmse_deg']:.3f} | "
          f"{'-' if imu_ms is None else f'{imu_ms:.3f}'} |")
PY
