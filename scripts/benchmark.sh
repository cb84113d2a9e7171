#!/usr/bin/env bash
# Regenerates docs/BENCHMARKS.md and docs/benchmarks/*.png:
#   ./scripts/benchmark.sh [--runs N] [--configs "orb mf mfc cme full full_map thesis"] [--experiments FILE|none]
#                          [--quick] [--memory-frames N] [--report-dir DIR] [SEQUENCE_DIR ...]
# Default sequences: every folder under ../shared/data with an rgb.txt, plus rendered synthetic
# hand-held, planar, robustness (blur, exposure jumps, black frames) and rolling-shutter sequences
# (out/benchmark/).
# Every configuration and the OpenCV peer (mmvo_peer --method rgbd|icp) runs N times (default 2) on
# every sequence, with config/ snapshotted at the start; mmvo_eval scores each run; every variant of
# scripts/experiments.tsv (the comparisons the docs quote) runs once per sequence; full and full_map
# run with --realtime on the recorded sequences (full_map also with a busy core, scripts/load_benchmark.sh); long runs
# (every configuration on the first recorded sequence played forward and back, ~1,600 frames; full and full_map
# --realtime on a rendered 1,500-frame sequence); a 5,000-frame in-memory synthetic run of full_map
# samples the resident memory. --quick: 1 run (unless --runs), 60 frames each, no memory run, report
# in out/benchmark/quick/ (docs/ is left alone unless --report-dir docs).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

start_epoch="$(date +%s)"
command_line="./scripts/benchmark.sh"
for a in "$@"; do command_line+=" $(printf '%q' "$a")"; done

runs=""
configs="orb mf mfc cme full full_map thesis"
experiments_file="$MMVO_ROOT/scripts/experiments.tsv"
quick=0
memory_frames=5000
rss_every=250
report_dir=""
sequences=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --configs) configs="${2:?--configs needs a list}"; shift 2 ;;
    --experiments) experiments_file="${2:?--experiments needs a file or none}"; shift 2 ;;
    --quick) quick=1; shift ;;
    --memory-frames) memory_frames="${2:?--memory-frames needs a number}"; shift 2 ;;
    --report-dir) report_dir="${2:?--report-dir needs a folder}"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) mmvo_log "error: unknown option '$1' (see --help)"; exit 2 ;;
    *) sequences+=("$1"); shift ;;
  esac
done
[ -n "$runs" ] || { if [ "$quick" -eq 1 ]; then runs=1; else runs=2; fi; }
case "$runs" in ''|*[!0-9]*|0) mmvo_log "error: --runs must be a positive integer, got '$runs'"; exit 2 ;; esac
if [ "$experiments_file" = none ]; then experiments_file=""; elif [ ! -f "$experiments_file" ]; then
  mmvo_log "error: --experiments: no file '$experiments_file'"; exit 2; fi
case "$memory_frames" in ''|*[!0-9]*) mmvo_log "error: --memory-frames must be a number, got '$memory_frames'"; exit 2 ;; esac
max_frames_args=()
quick_frames=60
[ "$quick" -eq 0 ] || max_frames_args=(--max-frames "$quick_frames")
out="$MMVO_ROOT/out/benchmark"
if [ -z "$report_dir" ]; then
  if [ "$quick" -eq 1 ]; then report_dir="$out/quick"; else report_dir="$MMVO_ROOT/docs"; fi
fi

# --- build (only the tools the benchmark uses) ---------------------------------------------------
mmvo_install_deps "${MMVO_REPORT_PACKAGES[@]}"
if [ ! -f "$MMVO_BUILD/CMakeCache.txt" ]; then
  generator=()
  if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
  cmake -S "$MMVO_ROOT" -B "$MMVO_BUILD" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
mmvo_log "building the tools (Release) in $MMVO_BUILD"
cmake --build "$MMVO_BUILD" --parallel "$(nproc)" --target mmvo_replay mmvo_eval mmvo_synth mmvo_bench
bin="$MMVO_BUILD/apps"
mkdir -p "$out/sequences" "$out/runs" "$report_dir"
# The tools were built from the tree as it is now; a snapshot of config/ keeps every run on the same
# configurations even if config/*.yaml change while the benchmark runs.
rm -rf "$out/config"
cp -r "$MMVO_ROOT/config" "$out/config"
export MMVO_CONFIG_DIR="$out/config"

# The peer is a separate tool that may not exist yet; the report says so loudly instead of failing.
peer=""
peer_status="missing"
peer_note="apps/mmvo_peer.cc does not exist in this tree"
if [ -f "$MMVO_ROOT/apps/mmvo_peer.cc" ]; then
  if cmake --build "$MMVO_BUILD" --parallel "$(nproc)" --target mmvo_peer > "$out/peer_build.log" 2>&1; then
    peer="$bin/mmvo_peer"; peer_status="ok"; peer_note=""
  else
    peer_status="build_failed"; peer_note="mmvo_peer did not build: see out/benchmark/peer_build.log"
  fi
fi
[ -z "$peer_note" ] || mmvo_log "WARNING: OpenCV peer skipped: $peer_note"
peer_frames_args=()
if [ -n "$peer" ] && [ ${#max_frames_args[@]} -gt 0 ]; then
  if "$peer" --help 2>&1 | grep -q -- '--max-frames'; then peer_frames_args=("${max_frames_args[@]}"); else
    peer_note="mmvo_peer has no --max-frames: it ran on whole sequences in this quick run"; fi
fi

# --- sequences -------------------------------------------------------------------------------------
# Renders a synthetic sequence once; a stamp beside it (the exact settings) decides reuse.
render() {
  local name="$1"; shift
  local dir="$out/sequences/$name" stamp="$out/sequences/$name.render"
  local settings="$* $(cat "$out/sequences/$name.yaml" 2>/dev/null || true)"
  if [ -f "$dir/rgb.txt" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$settings" ]; then
    mmvo_log "reusing $dir"
  else
    mmvo_log "rendering $dir ($*)"
    rm -f "$stamp"
    "$bin/mmvo_synth" --out "$dir" --force --quiet "$@" > "$out/sequences/$name.log" 2>&1 ||
      { mmvo_log "error: mmvo_synth failed: see $out/sequences/$name.log"; exit 1; }
    printf '%s' "$settings" > "$stamp"
  fi
  # For the report: the flags with paths relative to the repository, then the YAML settings.
  { printf '%s' "${*//$MMVO_ROOT\//}"
    if [ -f "$out/sequences/$name.yaml" ]; then
      printf ', with %s' "$(grep -v '^synthetic:' "$out/sequences/$name.yaml" | sed 's/^ *//' | paste -sd ';' -)"
    fi
  } > "$out/sequences/$name.describe"
  sequences+=("$dir")
}
real_sequences=()
if [ ${#sequences[@]} -eq 0 ]; then
  for d in "$MMVO_ROOT"/../shared/data/*/; do
    [ -f "$d/rgb.txt" ] && sequences+=("$(cd "$d" && pwd)")
  done
  real_sequences=(${sequences[@]+"${sequences[@]}"})
  render synthetic_handheld --frames 300 --trajectory handheld --seed 1
  render synthetic_planar --frames 300 --trajectory planar --seed 1
  # Hard but survivable: the hand-held path 1.5× faster with 30 ms exposure blur on every frame, a ×2
  # auto-exposure jump for 4 frames every 50, three black frames in a row (0.1 s, within the
  # tracker's prediction budget) and one more.
  cat > "$out/sequences/synthetic_robust.yaml" <<'YAML'
synthetic:
  motion_blur: {enabled: true, exposure_s: 0.03, samples: 5}
  exposure_jumps: {period_frames: 50, duration_frames: 4, gain: 2.0}
  black_frames: ["120-122", "240"]
YAML
  render synthetic_robust --frames 300 --trajectory handheld --speed 1.5 --seed 2 --config "$out/sequences/synthetic_robust.yaml"
  # A rolling-shutter camera: the hand-held path twice as fast, rows read out over 30 ms (colour
  # and depth); the sequence's camera.yaml carries readout_ms, which tracker.rolling_shutter uses.
  cat > "$out/sequences/synthetic_rolling.yaml" <<'YAML'
synthetic:
  readout_ms: 30
YAML
  render synthetic_rolling --frames 300 --trajectory handheld --speed 2 --seed 3 --config "$out/sequences/synthetic_rolling.yaml"
else
  given=("${sequences[@]}")
  sequences=()
  for s in "${given[@]}"; do
    [ -d "$s" ] || { mmvo_log "error: sequence folder '$s' does not exist"; exit 2; }
    s="$(cd "$s" && pwd)"
    sequences+=("$s")
    # Sequences rendered by this script are synthetic; everything else counts as recorded.
    case "$s" in "$out/sequences/"*) ;; *) real_sequences+=("$s") ;; esac
  done
fi
# Per-stage timing and the real-time replay use one recorded sequence (fr1/xyz when present).
stage_seq=""
for s in ${real_sequences[@]+"${real_sequences[@]}"}; do
  case "$(basename "$s")" in *xyz*) stage_seq="$s"; break ;; esac
done
[ -n "$stage_seq" ] || stage_seq="${real_sequences[0]:-${sequences[0]}}"

# --- runs ------------------------------------------------------------------------------------------
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"  # after building and rendering: the runs' own load
manifest="$out/manifest.tsv"
printf 'kind\tsequence\tsequence_dir\tconfig\trun\ttrajectory\tstats\tframes_csv\teval\tstatus\tlog\tload1\n' > "$manifest"

gt_of() {  # prints the ground truth file and extra mmvo_eval flags of a sequence, or nothing
  if [ -f "$1/groundtruth.txt" ]; then printf '%s\n' "$1/groundtruth.txt"
  elif [ -f "$1/gt.txt" ]; then printf '%s\n%s\n%s\n' "$1/gt.txt" --gt-header-lines 2; fi
}

# evaluate SEQ TRAJ EVAL_JSON: prints ok / eval_failed / no_gt
evaluate() {
  local seq="$1" traj="$2" json="$3" gt_lines=()
  mapfile -t gt_lines < <(gt_of "$seq")
  [ ${#gt_lines[@]} -gt 0 ] || { echo no_gt; return; }
  local seq_args=()
  if [ -f "$seq/rgb.txt" ] && [ "$quick" -eq 1 ]; then
    # Completeness over the frames replayed: the first quick_frames entries of rgb.txt.
    local list="$out/runs/$(basename "$seq")/rgb.quick.txt"
    awk -v n="$quick_frames" '/^[ \t]*#/ || NF == 0 {next} {print; if (++k == n) exit}' "$seq/rgb.txt" > "$list"
    seq_args=(--rgb-list "$list")
  elif [ -f "$seq/rgb.txt" ]; then
    seq_args=(--sequence "$seq")
  fi
  if "$bin/mmvo_eval" "${gt_lines[0]}" "$traj" --delta 1s "${gt_lines[@]:1}" ${seq_args[@]+"${seq_args[@]}"} \
      --json "$json" > "${json%.json}.log" 2>&1; then echo ok; else echo eval_failed; fi
}

# record KIND SEQ CFG RUN STEM STATUS LOG
record() {
  local kind="$1" seq="$2" cfg="$3" run="$4" stem="$5" status="$6" log="$7"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$kind" "$(basename "$seq")" "$seq" "$cfg" "$run" \
    "$stem.txt" "$stem.stats.json" "$stem.frames.csv" "$stem.eval.json" "$status" "$log" \
    "$(cut -d' ' -f1 /proc/loadavg)" >> "$manifest"
}

peer_methods=()
[ -z "$peer" ] || peer_methods=(rgbd icp)
total_jobs=$(( runs * ${#sequences[@]} * ($(wc -w <<< "$configs") + ${#peer_methods[@]}) ))
job=0
for ((k = 1; k <= runs; ++k)); do
  for seq in "${sequences[@]}"; do
    name="$(basename "$seq")"
    mkdir -p "$out/runs/$name"
    for cfg in $configs; do
      job=$((job + 1))
      stem="$out/runs/$name/$cfg.r$k"
      mmvo_log "[$job/$total_jobs] $name $cfg run $k"
      "$bin/mmvo_replay" "$seq" --config "$cfg" --out "$stem.txt" --json "$stem.stats.json" \
        --frames-report "$stem.frames.csv" --no-progress --log-level warn ${max_frames_args[@]+"${max_frames_args[@]}"} \
        > "$stem.log" 2>&1 || { mmvo_log "error: mmvo_replay failed ($name, $cfg, run $k): see $stem.log"; exit 1; }
      record replay "$seq" "$cfg" "$k" "$stem" "$(evaluate "$seq" "$stem.txt" "$stem.eval.json")" "$stem.log"
    done
    for method in ${peer_methods[@]+"${peer_methods[@]}"}; do
      job=$((job + 1))
      stem="$out/runs/$name/peer_$method.r$k"
      mmvo_log "[$job/$total_jobs] $name peer $method run $k"
      if "$peer" "$seq" --method "$method" --out "$stem.txt" --json "$stem.stats.json" --no-progress \
          --log-level warn ${peer_frames_args[@]+"${peer_frames_args[@]}"} > "$stem.log" 2>&1; then
        status="$(evaluate "$seq" "$stem.txt" "$stem.eval.json")"
      else
        status=failed
        mmvo_log "WARNING: mmvo_peer --method $method failed on $name: see $stem.log"
      fi
      record peer "$seq" "peer_$method" "$k" "$stem" "$status" "$stem.log"
    done
  done
done

# Recorded peer trajectories shipped beside the clips (ORB-SLAM2 without loop closing, shared/data/peers/),
# scored exactly like MMVO's runs; they have no timing of this machine.
for seq in ${real_sequences[@]+"${real_sequences[@]}"}; do
  name="$(basename "$seq")"
  traj="$(dirname "$seq")/peers/orbslam2_noloop_$name.txt"
  [ -f "$traj" ] || continue
  stem="$out/runs/$name/peer_orbslam2.r1"
  cp "$traj" "$stem.txt"
  record peer "$seq" peer_orbslam2 1 "$stem" "$(evaluate "$seq" "$stem.txt" "$stem.eval.json")" "$stem.eval.log"
done

# The comparisons the docs quote: each variant of scripts/experiments.tsv once per sequence (the
# tracker is deterministic, so one run gives its accuracy).
experiment_rows=()
if [ -n "$experiments_file" ]; then
  while IFS=$'\t' read -r label base what assignments; do
    case "$label" in ''|'#'*) continue ;; esac
    [ -n "$assignments" ] || { mmvo_log "error: $experiments_file: variant '$label' has no assignments"; exit 2; }
    experiment_rows+=("$label"$'\t'"$base"$'\t'"$what"$'\t'"$assignments")
  done < "$experiments_file"
fi
job=0
for row in ${experiment_rows[@]+"${experiment_rows[@]}"}; do
  IFS=$'\t' read -r label base what assignments <<< "$row"
  set_args=()
  for a in $assignments; do set_args+=(--set "$a"); done
  job=$((job + 1))
  for seq in "${sequences[@]}"; do
    name="$(basename "$seq")"
    stem="$out/runs/$name/exp_$label"
    mmvo_log "[experiment $job/${#experiment_rows[@]}] $name $label ($base $assignments)"
    if "$bin/mmvo_replay" "$seq" --config "$base" "${set_args[@]}" --out "$stem.txt" --json "$stem.stats.json" \
        --frames-report "$stem.frames.csv" --no-progress --log-level warn ${max_frames_args[@]+"${max_frames_args[@]}"} \
        > "$stem.log" 2>&1; then
      status="$(evaluate "$seq" "$stem.txt" "$stem.eval.json")"
    else
      status=failed
      mmvo_log "WARNING: experiment $label failed on $name: see $stem.log"
    fi
    record experiment "$seq" "$label" 1 "$stem" "$status" "$stem.log"
  done
done

# Feature counts per detector (not in the replay's per-frame CSV): mmvo_bench over the same frames.
feature_frames=100000
[ "$quick" -eq 0 ] || feature_frames=60
for cfg in $configs; do
  stem="$out/runs/$(basename "$stage_seq")/$cfg.features"
  mmvo_log "feature counts: $(basename "$stage_seq") $cfg"
  "$bin/mmvo_bench" "$stage_seq" --config "$cfg" --frames "$feature_frames" --warmup 0 --json "$stem.json" \
    --no-progress > "$stem.log" 2>&1 || { mmvo_log "error: mmvo_bench failed ($cfg): see $stem.log"; exit 1; }
  record features "$stage_seq" "$cfg" 1 "$stem" ok "$stem.log"
done

# Real-time replay of full (the thesis system) and full_map (the default) on each recorded sequence
# (frames arrive at their timestamps).
realtime_configs="full full_map"
for seq in ${real_sequences[@]+"${real_sequences[@]}"}; do
  name="$(basename "$seq")"
  for cfg in $realtime_configs; do
    stem="$out/runs/$name/$cfg.realtime"
    mmvo_log "real-time replay: $name $cfg"
    if "$bin/mmvo_replay" "$seq" --config "$cfg" --realtime --out "$stem.txt" --json "$stem.stats.json" \
        --frames-report "$stem.frames.csv" --no-progress --log-level warn ${max_frames_args[@]+"${max_frames_args[@]}"} \
        > "$stem.log" 2>&1; then
      status="$(evaluate "$seq" "$stem.txt" "$stem.eval.json")"
    elif grep -q -- "unknown option '--realtime'" "$stem.log"; then
      status=unavailable
      mmvo_log "WARNING: mmvo_replay has no --realtime: real-time section marked unavailable"
    else
      status=failed
      mmvo_log "WARNING: real-time replay failed on $name ($cfg): see $stem.log"
    fi
    record realtime "$seq" "$cfg" 1 "$stem" "$status" "$stem.log"
  done
done

# Long runs (the map, its window and the bundle adjustment grow over the first hundreds of frames,
# which the clips are too short to show): every configuration on the first recorded sequence played
# forward and back (mmvo_bench --loops K --bounce, sequential, BA inline; the tracker's time without
# BA over the first and last 1,000 frames), and full / full_map with --realtime on a rendered
# hand-held sequence of long_frames frames (decoded ahead whole, as a live camera delivers frames).
long_frames=1500
long_loops=8
if [ "$quick" -eq 0 ] && [ ${#real_sequences[@]} -gt 0 ]; then
  long_seq="${real_sequences[0]}"
  long_name="$(basename "$long_seq")"
  mkdir -p "$out/runs/long"
  for cfg in $configs; do
    stem="$out/runs/long/${long_name}_bounced.$cfg"
    mmvo_log "long run: $long_name x$long_loops forward and back, $cfg"
    "$bin/mmvo_bench" "$long_seq" --config "$cfg" --loops "$long_loops" --bounce --warmup 0 --json "$stem.stats.json" \
      --no-progress > "$stem.log" 2>&1 || { mmvo_log "error: mmvo_bench long run failed ($cfg): see $stem.log"; exit 1; }
    record longrun "$long_seq" "$cfg" 1 "$stem" ok "$stem.log"
  done
fi
if [ "$quick" -eq 0 ]; then
  long_synth="$out/sequences/synthetic_handheld_long"
  if [ ! -f "$long_synth/rgb.txt" ] || [ "$(grep -vc '^#' "$long_synth/rgb.txt")" -ne "$long_frames" ]; then
    mmvo_log "rendering the $long_frames-frame hand-held sequence (takes minutes)"
    rm -rf "$long_synth"
    "$bin/mmvo_synth" --out "$long_synth" --frames "$long_frames" --trajectory handheld --seed 1 \
      > "$out/synthetic_handheld_long.log" 2>&1 || { mmvo_log "error: mmvo_synth failed: see $out/synthetic_handheld_long.log"; exit 1; }
  fi
  for cfg in full full_map; do
    stem="$out/runs/long/synthetic_handheld_long.$cfg.realtime"
    mmvo_log "long run: rendered $long_frames frames, $cfg --realtime"
    if "$bin/mmvo_replay" "$long_synth" --config "$cfg" --realtime --read-ahead "$long_frames" --out "$stem.txt" \
        --json "$stem.stats.json" --frames-report "$stem.frames.csv" --no-progress --log-level warn > "$stem.log" 2>&1; then
      status="$(evaluate "$long_synth" "$stem.txt" "$stem.eval.json")"
    else
      status=failed
      mmvo_log "WARNING: long real-time replay failed ($cfg): see $stem.log"
    fi
    record longrun_realtime "$long_synth" "$cfg" 1 "$stem" "$status" "$stem.log"
  done
fi

# Memory: resident set over a long in-memory synthetic run (no PNGs written) of the default
# configuration, whose local map is the part that grows with the run.
memory_config=full_map
if [ "$quick" -eq 0 ] && [ "$memory_frames" -gt 0 ]; then
  stem="$out/runs/memory_$memory_config"
  mmvo_log "memory: $memory_frames synthetic frames, config $memory_config (takes minutes)"
  "$bin/mmvo_bench" --synthetic "$memory_frames" --trajectory handheld --config "$memory_config" --rss-every "$rss_every" \
    --json "$stem.json" --no-progress > "$stem.log" 2>&1 ||
    { mmvo_log "error: mmvo_bench memory run failed: see $stem.log"; exit 1; }
  record memory synthetic "$memory_config" 1 "$stem" ok "$stem.log"
fi

# IMU: the stress scenes of config/synthetic/ with and without the IMU (scripts/imu_stress.sh).
imu_md="$out/imu_stress.md"
rm -f "$imu_md"
if [ "$quick" -eq 0 ]; then
  mmvo_log "IMU stress scenes (renders them once into $out/imu_stress; takes minutes)"
  "$MMVO_ROOT/scripts/imu_stress.sh" --out "$out/imu_stress" --markdown "$imu_md" > "$out/imu_stress.log" 2>&1 ||
    { mmvo_log "error: scripts/imu_stress.sh failed: see $out/imu_stress.log"; exit 1; }
fi

# Real time under load, the time budget off and on (scripts/load_benchmark.sh) on the recorded sequences.
load_md="$out/load.md"
rm -f "$load_md"
if [ "$quick" -eq 0 ] && [ ${#real_sequences[@]} -gt 0 ]; then
  mmvo_log "real time under load (one busy core), budget off and on"
  "$MMVO_ROOT/scripts/load_benchmark.sh" --out "$out/load" --markdown "$load_md" "${real_sequences[@]}" \
    > "$out/load.log" 2>&1 || { mmvo_log "error: scripts/load_benchmark.sh failed: see $out/load.log"; exit 1; }
fi

# --- report ----------------------------------------------------------------------------------------
meta="$out/meta.tsv"
{
  printf 'command\t%s\n' "$command_line"
  printf 'date\t%s\n' "$(date -u -d "@$start_epoch" '+%Y-%m-%d %H:%M UTC')"
  printf 'start_epoch\t%s\n' "$start_epoch"
  printf 'runs_end_epoch\t%s\n' "$(date +%s)"   # the report can be regenerated later from this folder
  printf 'commit\t%s\n' "$(git -C "$MMVO_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  printf 'dirty\t%s\n' "$(git -C "$MMVO_ROOT" status --porcelain 2>/dev/null | wc -l)"
  printf 'cpu\t%s\n' "$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
  printf 'cores\t%s\n' "$(nproc)"
  printf 'memory\t%s\n' "$(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)"
  printf 'os\t%s\n' "$(. /etc/os-release && echo "$PRETTY_NAME")"
  printf 'opencv\t%s\n' "$(pkg-config --modversion opencv4 2>/dev/null || echo unknown)"
  printf 'load_before\t%s\n' "$load_before"
  printf 'load_after\t%s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
  printf 'runs\t%s\n' "$runs"
  printf 'configs\t%s\n' "$configs"
  printf 'experiments_file\t%s\n' "${experiments_file#$MMVO_ROOT/}"
  for row in ${experiment_rows[@]+"${experiment_rows[@]}"}; do printf 'experiment\t%s\n' "$row"; done
  printf 'quick\t%s\n' "$quick"
  printf 'max_frames\t%s\n' "${max_frames_args[1]:-0}"
  printf 'stage_sequence\t%s\n' "$(basename "$stage_seq")"
  printf 'peer_status\t%s\n' "$peer_status"
  printf 'peer_note\t%s\n' "$peer_note"
  printf 'rss_every\t%s\n' "$rss_every"
  printf 'memory_frames\t%s\n' "$memory_frames"
  for s in "${sequences[@]}"; do
    n="$(basename "$s")"
    kind=synthetic
    for r in ${real_sequences[@]+"${real_sequences[@]}"}; do [ "$r" != "$s" ] || kind=recorded; done
    printf 'sequence_info\t%s\t%s\t%s\n' "$n" "$kind" "$(cat "$out/sequences/$n.describe" 2>/dev/null || true)"
  done
} > "$meta"
mmvo_log "writing the report into $report_dir"
/usr/bin/python3 "$MMVO_ROOT/scripts/benchmark_report.py" --manifest "$manifest" --meta "$meta" \
  --notes "$MMVO_ROOT/docs/benchmark_notes.md" --imu "$imu_md" --load "$load_md" --out "$report_dir/BENCHMARKS.md" --plots "$report_dir/benchmarks"
mmvo_log "done in $(( $(date +%s) - start_epoch )) s: $report_dir/BENCHMARKS.md"
