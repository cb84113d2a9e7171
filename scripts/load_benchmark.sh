#!/usr/bin/env bash
# Real-time replay under a bounded competing load, with and without the time budget:
#   ./scripts/load_benchmark.sh [--config NAME] [--runs N] [--budget MS] [--out DIR] [--markdown FILE] SEQUENCE_DIR...
# For each sequence: `mmvo_replay --realtime` quiet and with one busy-loop process pinned to core 0
# for the run's duration (`taskset`, the other cores free), each with the budget off
# (tracker.budget_ms=0) and on (tracker.budget_ms=MS, default -1: the frame period); N runs of each
# (default 2), interleaved. Prints (and with --markdown writes, as the load section of
# docs/BENCHMARKS.md, which ./scripts/benchmark.sh includes) dropped frames, latency, time per
# frame, the detectors' share of frames, ATE and RPE(1 s) against the ground truth. Uses the Release
# build in build/ (./scripts/test.sh makes it). Measure on an otherwise idle machine.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

config=full_map
runs=2
budget=-1
out="$MMVO_BUILD/load_benchmark"
markdown=""
sequences=()
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="${2:?--config needs a name}"; shift 2 ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --budget) budget="${2:?--budget needs a time in ms or -1}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --markdown) markdown="${2:?--markdown needs a file}"; shift 2 ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "load_benchmark.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) sequences+=("$1"); shift ;;
  esac
done
case "$runs" in ''|*[!0-9]*|0) echo "load_benchmark.sh: --runs must be a positive integer, got '$runs'" >&2; exit 2 ;; esac
[[ "$budget" =~ ^(-1|[0-9]+(\.[0-9]+)?)$ ]] && [ "$budget" != 0 ] ||
  { echo "load_benchmark.sh: --budget must be -1 (the frame period) or a time > 0 [ms], got '$budget'" >&2; exit 2; }
[ ${#sequences[@]} -gt 0 ] || { echo "load_benchmark.sh: no SEQUENCE_DIR given (see --help)" >&2; exit 2; }
for s in "${sequences[@]}"; do [ -d "$s" ] || { echo "load_benchmark.sh: no folder '$s'" >&2; exit 2; }; done
command -v taskset >/dev/null || { echo "load_benchmark.sh: needs taskset (Debian: util-linux)" >&2; exit 1; }
apps="$MMVO_BUILD/apps"
for tool in mmvo_replay mmvo_eval; do
  [ -x "$apps/$tool" ] || { echo "load_benchmark.sh: $apps/$tool not built (run ./scripts/test.sh)" >&2; exit 1; }
done
mkdir -p "$out"

busy_pid=""
stop_load() { if [ -n "$busy_pid" ]; then kill "$busy_pid" 2>/dev/null || true; wait "$busy_pid" 2>/dev/null || true; busy_pid=""; fi; }
trap stop_load EXIT

rows=()
for ((k = 1; k <= runs; ++k)); do
  for seq in "${sequences[@]}"; do
    name="$(basename "$seq")"
    gt="$seq/groundtruth.txt" gt_args=()
    if [ ! -f "$gt" ] && [ -f "$seq/gt.txt" ]; then gt="$seq/gt.txt" gt_args=(--gt-header-lines 2); fi
    for load in quiet busy; do
      for b in 0 "$budget"; do
        base="$out/$name.$load.budget_${b}.r$k"
        mmvo_log "run $k: $name, $load, budget_ms $b"
        if [ "$load" = busy ]; then
          # One process spinning on core 0 for exactly the run (the tracker may use every core).
          taskset -c 0 bash -c 'while :; do :; done' &
          busy_pid=$!
        fi
        "$apps/mmvo_replay" "$seq" --config "$config" --realtime --set "tracker.budget_ms=$b" --out "$base.txt" \
          --json "$base.json" --frames-report "$base.frames.csv" --no-progress --log-level warn >"$base.log" 2>&1 ||
          { stop_load; echo "load_benchmark.sh: mmvo_replay failed: see $base.log" >&2; exit 1; }
        stop_load
        if [ -f "$gt" ]; then
          "$apps/mmvo_eval" "$gt" "$base.txt" "${gt_args[@]}" --sequence "$seq" --delta 1s --json "$base.eval.json" \
            --log-level warn >/dev/null 2>&1 || rm -f "$base.eval.json"
        fi
        rows+=("$name $load $b $base")
      done
    done
  done
done

loadavg="$(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$config" "$loadavg" "$runs" "$markdown" "${rows[@]}" <<'PY'
import json, os, statistics, sys
config, loadavg, runs, markdown, rows = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]
groups = {}
for row in rows:
    name, load, budget, base = row.split(" ", 3)
    s = json.load(open(base + ".json"))
    e = json.load(open(base + ".eval.json")) if os.path.exists(base + ".eval.json") else None
    groups.setdefault((name, load, budget), []).append((s, e))

def mean(xs):
    xs = [x for x in xs if x is not None]
    return statistics.mean(xs) if xs else None

def fmt(x, spec):
    return "-" if x is None else format(x, spec)

lines = ["| sequence | load | budget | frames | dropped | latency mean / p95 [ms] | ms/frame | feature scale | "
         "runs per detector (share of frames) | ATE [m] | RPE(1 s) [m/s] |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
for (name, load, budget), runs_ in groups.items():
    seen = [s["frames"] + s["dropped_frames"] for s, _ in runs_]
    dropped = [s["dropped_frames"] for s, _ in runs_]
    comp = [s.get("composition", {}) for s, _ in runs_]
    shares = {}
    for c, (s, _) in zip(comp, runs_):
        for d, n in c.get("runs", {}).items():
            shares.setdefault(d, []).append(n / max(1, s["frames"]))
    share_text = ", ".join(f"{d} {statistics.mean(v):.2f}" for d, v in sorted(shares.items()))
    scale = mean([c.get("feature_scale_mean") for c in comp]) if budget != "0" else None
    lat = mean([s["latency"]["mean_ms"] for s, _ in runs_])
    lat95 = mean([s["latency"]["p95_ms"] for s, _ in runs_])
    total = mean([s["stages"].get("total", {}).get("mean_ms") for s, _ in runs_])
    ate = mean([e["ate_rmse_m"] if e else None for _, e in runs_])
    rpe = mean([e["rpe_trans_rmse_m"] if e else None for _, e in runs_])
    btxt = "off" if budget == "0" else ("frame period" if budget == "-1" else budget + " ms")
    lines.append(f"| {name} | {load} | {btxt} | {statistics.mean(seen):.0f} | "
                 f"{sum(dropped)} of {sum(seen)} ({100.0 * sum(dropped) / max(1, sum(seen)):.1f} %) | "
                 f"{fmt(lat, '.1f')} / {fmt(lat95, '.1f')} | {fmt(total, '.1f')} | {fmt(scale, '.2f')} | "
                 f"{share_text} | {fmt(ate, '.4f')} | {fmt(rpe, '.4f')} |")
table = lines
out = ["## Real time under load: the time budget", "",
       f"Generated by `./scripts/load_benchmark.sh` (configuration `{config}`, {runs} run(s) of each case, "
       f"load average after the runs {loadavg}): `mmvo_replay --realtime` (frames arrive at their recorded "
       "timestamps; a frame still waiting when the next arrives is dropped), quiet and with one busy-loop "
       "process pinned to core 0 for the run's duration, with the time budget off (`tracker.budget_ms=0`) "
       "and on. Dropped frames are summed over the runs, the other columns are means over them; "
       "ms/frame is the tracker's own time per frame (extraction included), latency is arrival to pose; "
       "ATE and RPE(1 s) in the evo convention against the ground truth.", ""] + table
text = "\n".join(out)
sys.stdout.write(text + "\n")
if markdown:
    with open(markdown, "w") as f:
        f.write(text + "\n")
PY
