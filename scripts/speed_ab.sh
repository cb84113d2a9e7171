#!/usr/bin/env bash
# Per-stage time of two builds on the same sequences, interleaved run by run (the before / after
# table of a speed change):
#   ./scripts/speed_ab.sh --before DIR --after DIR [--configs "orb full full_map"] [--runs N]
#                         [--out DIR] [--markdown FILE] SEQUENCE_DIR...
# DIR is a build folder holding apps/mmvo_replay and apps/mmvo_eval (e.g. a clean clone of the
# older commit built with ./scripts/test.sh). Each configuration runs N times (default 2) per build
# and sequence in sequential mode, alternating builds; prints (and with --markdown writes) the mean
# per-stage times [ms per frame], `total` without the inline bundle adjustment, and the RPE(1 s) and
# ATE of each build (evo convention), so that a speed change shows it did not move accuracy.
# Measure on an otherwise idle machine; the load average is recorded.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

before="" after="" configs="orb full full_map" runs=2 out="$MMVO_BUILD/speed_ab" markdown=""
sequences=()
while [ $# -gt 0 ]; do
  case "$1" in
    --before) before="${2:?--before needs a build folder}"; shift 2 ;;
    --after) after="${2:?--after needs a build folder}"; shift 2 ;;
    --configs) configs="${2:?--configs needs a list}"; shift 2 ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --markdown) markdown="${2:?--markdown needs a file}"; shift 2 ;;
    -h|--help) sed -n '2,11p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "speed_ab.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) sequences+=("$1"); shift ;;
  esac
done
case "$runs" in ''|*[!0-9]*|0) echo "speed_ab.sh: --runs must be a positive integer, got '$runs'" >&2; exit 2 ;; esac
[ ${#sequences[@]} -gt 0 ] || { echo "speed_ab.sh: no SEQUENCE_DIR given (see --help)" >&2; exit 2; }
for b in "$before" "$after"; do
  [ -n "$b" ] || { echo "speed_ab.sh: --before and --after are required" >&2; exit 2; }
  for tool in mmvo_replay mmvo_eval; do
    [ -x "$b/apps/$tool" ] || { echo "speed_ab.sh: no $b/apps/$tool" >&2; exit 2; }
  done
done
mkdir -p "$out"
rows=()
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
for ((k = 1; k <= runs; ++k)); do
  for seq in "${sequences[@]}"; do
    name="$(basename "$seq")"
    for cfg in $configs; do
      for side in before after; do
        bin="$before/apps"; [ "$side" = after ] && bin="$after/apps"
        base="$out/$name.$cfg.$side.r$k"
        mmvo_log "run $k: $name $cfg ($side)"
        "$bin/mmvo_replay" "$seq" --config "$cfg" --out "$base.txt" --json "$base.json" --no-progress \
          --log-level warn >"$base.log" 2>&1 || { echo "speed_ab.sh: mmvo_replay failed: see $base.log" >&2; exit 1; }
        if [ -f "$seq/groundtruth.txt" ]; then
          "$bin/mmvo_eval" "$seq/groundtruth.txt" "$base.txt" --delta 1s --json "$base.eval.json" --log-level warn \
            >/dev/null 2>&1 || rm -f "$base.eval.json"
        fi
        rows+=("$name $cfg $side $base")
      done
    done
  done
done
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$runs" "$load_before" "$load_after" "$markdown" "$before" "$after" "${rows[@]}" <<'PY'
import csv, json, os, statistics, sys
runs, load_before, load_after, markdown, before, after, rows = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6], sys.argv[7:]
stages = ["extraction", "matching", "scoring", "motion", "map", "keyframe", "total"]
data = {}
for row in rows:
    name, cfg, side, base = row.split(" ", 3)
    s = json.load(open(base + ".json"))["stages"]
    e = json.load(open(base + ".eval.json")) if os.path.exists(base + ".eval.json") else None
    # p95 of the frame time without the inline bundle adjustment, from the per-frame report.
    csv_path = base + ".txt.frames.csv" if os.path.exists(base + ".txt.frames.csv") else base + ".frames.csv"
    if os.path.exists(csv_path):
        v = sorted(float(r["total_ms"]) - float(r.get("ba_ms") or 0.0) for r in csv.DictReader(open(csv_path)))
        s = dict(s, _p95_without_ba=v[min(len(v) - 1, int(round(0.95 * (len(v) - 1))))] if v else None)
    data.setdefault((name, cfg, side), []).append((s, e))
lines = ["| sequence | config | build | " + " | ".join(stages) + " | total without BA | p95 total | p95 without BA | RPE(1 s) [m/s] | ATE [m] |",
         "|---|---|---|" + "---|" * (len(stages) + 5)]
def m(v):
    return statistics.mean(v) if v else None
for (name, cfg, side), runs_ in data.items():
    cells = []
    for st in stages:
        cells.append(m([s[st]["mean_ms"] for s, _ in runs_ if st in s]))
    ba = m([s["ba"]["mean_ms"] * s["ba"]["count"] / s["total"]["count"] if "ba" in s else 0.0 for s, _ in runs_])
    p95 = m([s["total"]["p95_ms"] for s, _ in runs_])
    p95_without_ba = m([s["_p95_without_ba"] for s, _ in runs_ if s.get("_p95_without_ba") is not None])
    rpe = m([e["rpe_trans_rmse_m"] for _, e in runs_ if e])
    ate = m([e["ate_rmse_m"] for _, e in runs_ if e])
    f = lambda x, spec=".2f": "-" if x is None else format(x, spec)
    lines.append(f"| {name} | {cfg} | {side} | " + " | ".join(f(c) for c in cells) +
                 f" | {f(cells[-1] - ba if cells[-1] is not None else None)} | {f(p95)} | {f(p95_without_ba)} | {f(rpe, '.4f')} |"
                 f" {f(ate, '.4f')} |")
text = "\n".join(["## Speed: before and after", "",
                  f"Generated by `./scripts/speed_ab.sh` ({runs} run(s) per build, interleaved; before: `{before}`, "
                  f"after: `{after}`; load average {load_before} before, {load_after} after): sequential replay, mean "
                  "ms per frame per stage from the replay JSON; `total` includes the inline bundle adjustment of "
                  "`full_map`, `total without BA` takes it out (its share per frame) and `p95 without BA` is the 95th "
                  "percentile of the frames' time without it (per-frame report); accuracy in the evo convention.",
                  ""] + lines)
sys.stdout.write(text + "\n")
if markdown:
    with open(markdown, "w") as f:
        f.write(text + "\n")
PY
