#!/usr/bin/env bash
# Sanitizers and fuzzing: ./scripts/check.sh [--fuzz-seconds N] [--fuzz-runs R] [--fuzz-jobs J] [--fuzz-only A,B]
#                                            [--quick | --ci | --fuzz-only-run] [--soak FRAMES [--soak-sequence DIR]
#                                            [--soak-set KEY=VALUE]...] [--skip-tsan]
#   build-asan/  clang, AddressSanitizer + UndefinedBehaviorSanitizer, and the libFuzzer targets:
#                the whole ctest suite runs under ASan/UBSan (--quick: without the `dataset`,
#                `long` and `benchmark` labels), then every fuzz target for N seconds (default 60),
#                J targets at a time (default: the number of cores).
#   build-tsan/  clang, ThreadSanitizer: the tests labelled `threads` (pipelined and real-time replay,
#                the background bundle adjustment, signals during a threaded replay).
#   --ci         the light variant CI runs after the test suite: only the parsers' tests and the fuzz
#                targets are built and run under ASan/UBSan (no TSan), then the fuzzing.
#   --fuzz-runs R  a target that has not reached R executions after N seconds goes on (same corpus)
#                until it has, for at most 2 N seconds more (the slow YAML targets in the long run).
#   --fuzz-only A,B  fuzz only the named targets (e.g. pipeline_config,config_override).
#   --fuzz-only-run  skip the sanitizer test suites: build the fuzz binaries and fuzz.
#   --soak FRAMES  also tracks FRAMES synthetic frames with mmvo_bench under ASan (leaks, RSS); with
#                --soak-sequence DIR, FRAMES frames of a recorded sequence played again and again
#                (mmvo_bench --loops: no rendering, which under ASan costs more than tracking).
#   --soak-set KEY=VALUE  a configuration override for the soak (mmvo_bench --set), e.g.
#                tracker.map.ba.enabled=false: under ASan the window bundle adjustment makes the
#                default configuration ~1 frame a second, too slow for 20,000 frames.
# Prints `fuzz NAME: E execs, C crashes` per target and exits non-zero on any finding. Findings are
# kept in build-asan/fuzz-findings/<target>/; copy one into tests/fuzz/regressions/<target>/ with its
# fix so that the normal suite replays it.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"

fuzz_seconds=60
fuzz_jobs="$(nproc)"
fuzz_runs=0
fuzz_only=""
suites=1
quick=0
ci=0
soak_frames=0
soak_sequence=""
soak_set=()
tsan=1
while [ $# -gt 0 ]; do
  case "$1" in
    --fuzz-seconds) fuzz_seconds="${2:?--fuzz-seconds needs a number}"; shift 2 ;;
    --fuzz-jobs) fuzz_jobs="${2:?--fuzz-jobs needs a number}"; shift 2 ;;
    --fuzz-runs) fuzz_runs="${2:?--fuzz-runs needs a number}"; shift 2 ;;
    --fuzz-only) fuzz_only="${2:?--fuzz-only needs target names}"; shift 2 ;;
    --fuzz-only-run) suites=0; tsan=0; shift ;;
    --quick) quick=1; shift ;;
    --ci) ci=1; tsan=0; shift ;;
    --soak) soak_frames="${2:?--soak needs a frame count}"; shift 2 ;;
    --soak-sequence) soak_sequence="${2:?--soak-sequence needs a folder}"; shift 2 ;;
    --soak-set) soak_set+=(--set "${2:?--soak-set needs KEY=VALUE}"); shift 2 ;;
    --skip-tsan) tsan=0; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) mmvo_log "check.sh: unknown option '$1' (see --help)"; exit 2 ;;
  esac
done
[[ "$fuzz_seconds" =~ ^[0-9]+$ ]] || { mmvo_log "check.sh: --fuzz-seconds must be a whole number of seconds"; exit 2; }
[[ "$fuzz_jobs" =~ ^[1-9][0-9]*$ ]] || { mmvo_log "check.sh: --fuzz-jobs must be a positive whole number"; exit 2; }
[[ "$fuzz_runs" =~ ^[0-9]+$ ]] || { mmvo_log "check.sh: --fuzz-runs must be a whole number of executions"; exit 2; }
[[ "$soak_frames" =~ ^[0-9]+$ ]] || { mmvo_log "check.sh: --soak must be a whole number of frames"; exit 2; }
if [ -n "$soak_sequence" ]; then
  [ -d "$soak_sequence" ] || { mmvo_log "check.sh: --soak-sequence: no folder '$soak_sequence'"; exit 2; }
  [ "$soak_frames" -gt 0 ] || { mmvo_log "check.sh: --soak-sequence needs --soak FRAMES"; exit 2; }
fi
if [ ${#soak_set[@]} -gt 0 ] && [ "$soak_frames" -eq 0 ]; then
  mmvo_log "check.sh: --soak-set needs --soak FRAMES"; exit 2
fi

# clang 14 is Debian 12's default clang; libclang-rt-14-dev holds its sanitizer and libFuzzer runtimes.
mmvo_install_deps clang libclang-rt-14-dev

asan_dir="$MMVO_ROOT/build-asan"
tsan_dir="$MMVO_ROOT/build-tsan"
failed=0
start=$(date +%s)

configure() {  # configure DIR SANITIZER [extra cmake args]
  local dir="$1" sanitizer="$2"; shift 2
  local generator=()
  if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    # -O2 with line tables only: sanitizer reports keep file:line, without the cost of full debug
    # information in compile time and disk.
    CC=clang CXX=clang++ cmake -S "$MMVO_ROOT" -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
      -DMMVO_SANITIZE="$sanitizer" "$@" >/dev/null
  fi
}

# Sanitizer reports end the test (abort) so that ctest counts them; LeakSanitizer runs with ASan.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$MMVO_ROOT/tests/tsan.supp"

# --- ASan + UBSan: the test suite -----------------------------------------------------------------
mmvo_log "ASan + UBSan build in $asan_dir"
configure "$asan_dir" address -DMMVO_BUILD_FUZZERS=ON
if [ "$suites" -eq 0 ]; then
  mapfile -t ci_targets < <(cmake --build "$asan_dir" --target help | sed -n 's/^\(fuzz_[a-z_]*\): .*/\1/p')
  if [ "$soak_frames" -gt 0 ]; then ci_targets+=(mmvo_bench); fi
  cmake --build "$asan_dir" --parallel "$(nproc)" --target "${ci_targets[@]}"
elif [ "$ci" -eq 1 ]; then
  # The parsers' tests (io, config, fuzz corpora) and the fuzz binaries only.
  mapfile -t ci_targets < <(cmake --build "$asan_dir" --target help | sed -n 's/^\(test_\(io\|config\|fuzz\)_[a-z_]*\|fuzz_[a-z_]*\): .*/\1/p')
  cmake --build "$asan_dir" --parallel "$(nproc)" --target "${ci_targets[@]}"
else
  cmake --build "$asan_dir" --parallel "$(nproc)"
fi
# Not `package`: it installs libmmvo and builds a consumer project without sanitizer flags (an
# install check; the code it runs is the other tests').
exclude="package"
if [ "$quick" -eq 1 ] || [ "$ci" -eq 1 ]; then exclude="package|dataset|long|benchmark"; fi
ctest_args=(--test-dir "$asan_dir" --output-on-failure --parallel "$(nproc)" --timeout 1800 -LE "$exclude")
if [ "$ci" -eq 1 ]; then ctest_args+=(-R "^(io|config|fuzz)/"); fi
# The ROS script tests play a bag to a running node: sanitizer builds play it 20 times slower
# (MMVO_TEST_SLOWDOWN), since the ASan-built node took 0.8 s a frame (23 x Release) and a node that
# drops frames tracks other frames than the replay it is compared with.
export MMVO_TEST_SLOWDOWN=20
if [ "$suites" -eq 1 ]; then
  mmvo_log "ctest under ASan + UBSan (labels excluded: $exclude)"
  if ! ctest "${ctest_args[@]}"; then
    mmvo_log "ASan/UBSan: test failures (see above)"; failed=1
  fi
fi

# --- TSan: the threaded tests ------------------------------------------------------------------------
if [ "$tsan" -eq 1 ]; then
  mmvo_log "TSan build in $tsan_dir"
  configure "$tsan_dir" thread
  # Only what the `threads` tests run: their binaries, and the programs the script tests start
  # (mmvo_replay for the signal tests; mmvo_synth, mmvo_node and its test peers for the ROS tests).
  mapfile -t tsan_tests < <(ctest --test-dir "$asan_dir" -N -L threads | sed -n 's/^ *Test *#[0-9]*: *//p')
  mapfile -t known < <(cmake --build "$tsan_dir" --target help | sed -n 's/^\([A-Za-z0-9_]*\): .*/\1/p')
  targets=()
  for t in "${tsan_tests[@]}" mmvo_replay mmvo_synth mmvo_node mmvo_test_odometry_recorder mmvo_test_wire_publisher; do
    target="$t"
    case "$t" in */*) target="test_${t/\//_}" ;; esac
    if printf '%s\n' "${known[@]}" | grep -qx "$target"; then targets+=("$target"); fi
  done
  cmake --build "$tsan_dir" --parallel "$(nproc)" --target "${targets[@]}"
  mmvo_log "ctest under TSan: ${tsan_tests[*]}"
  # OpenCV's thread pool (TBB) is not instrumented: TSan would take its hand-offs for races. With
  # it off (tests/common/test_support.cc, mmvo_replay --opencv-threads), TSan checks MMVO's threads.
  if ! MMVO_TEST_OPENCV_THREADS=0 ctest --test-dir "$tsan_dir" --output-on-failure \
      --parallel "$(nproc)" --timeout 1800 -L threads; then
    mmvo_log "TSan: test failures (see above)"; failed=1
  fi
fi

# --- libFuzzer ---------------------------------------------------------------------------------------
# The targets write each input to a scratch file (the parsers read paths): a tmpfs keeps that off the
# disk. Fuzzing keeps 4 frames of allocation stack instead of 30: recording stacks was a fifth of the
# time; a finding's full stacks come from replaying it (tests/fuzz/regressions/, the normal suite).
fuzz_one() {  # fuzz_one NAME BINARY: runs one target, leaves "EXECS CRASHES" in its .result file
  local name="$1" bin="$2"
  local corpus="$asan_dir/fuzz-corpus/$name"       # grows run to run; seeded from the repository
  local findings="$asan_dir/fuzz-findings/$name"
  local log="$asan_dir/fuzz-findings/$name.log"
  mkdir -p "$corpus" "$findings"
  local dict=()
  if [ -f "$MMVO_ROOT/tests/fuzz/dict/$name.dict" ]; then dict=(-dict="$MMVO_ROOT/tests/fuzz/dict/$name.dict"); fi
  local before code execs crashes
  # Inputs up to 16 KiB; a rosbag's fixed records (a 4 KiB padded header, chunk and index records)
  # make its smallest useful inputs 30-40 KiB.
  local max_len=16384
  if [ "$name" = rosbag ]; then max_len=65536; fi
  before=$(find "$findings" -type f | wc -l)
  # -timeout: an input running 10 s is a hang; -rss_limit_mb: runaway memory is a finding too.
  set +e
  TMPDIR="$fuzz_tmp" ASAN_OPTIONS="$ASAN_OPTIONS:malloc_context_size=4" \
    "$bin" "$corpus" "$MMVO_ROOT/tests/fuzz/corpus/$name" "${dict[@]}" -max_total_time="$fuzz_seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=$max_len -print_final_stats=1 -artifact_prefix="$findings/" \
    >"$log" 2>&1
  code=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  execs="${execs:-0}"
  if [ "$code" -eq 0 ] && [ "$fuzz_runs" -gt "$execs" ]; then
    # Not yet R executions: go on with the same corpus until R, for at most 2 N seconds more.
    set +e
    TMPDIR="$fuzz_tmp" ASAN_OPTIONS="$ASAN_OPTIONS:malloc_context_size=4" \
      "$bin" "$corpus" "$MMVO_ROOT/tests/fuzz/corpus/$name" "${dict[@]}" -runs=$(( fuzz_runs - execs )) \
      -max_total_time=$(( 2 * fuzz_seconds )) -timeout=10 -rss_limit_mb=2048 -max_len=$max_len \
      -print_final_stats=1 -artifact_prefix="$findings/" >"$log.more" 2>&1
    code=$?
    set -e
    local more
    more=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log.more" | tail -n 1)
    execs=$(( execs + ${more:-0} ))
    cat "$log.more" >>"$log"; rm -f "$log.more"
  fi
  crashes=$(( $(find "$findings" -type f | wc -l) - before ))
  if [ "$code" -ne 0 ] && [ "$crashes" -eq 0 ]; then crashes=1; fi  # died without an artifact
  echo "${execs:-0} $crashes" >"$asan_dir/fuzz-findings/$name.result"
}

if [ "$fuzz_seconds" -gt 0 ]; then
  fuzz_tmp="$(mktemp -d /dev/shm/mmvo_fuzz.XXXXXX 2>/dev/null || mktemp -d "$asan_dir/fuzz-tmp.XXXXXX")"
  mapfile -t fuzz_bins < <(find "$asan_dir/fuzz" -maxdepth 1 -type f -name 'fuzz_*' | sort)
  if [ -n "$fuzz_only" ]; then
    wanted=()
    IFS=',' read -r -a names <<<"$fuzz_only"
    for n in "${names[@]}"; do
      [ -x "$asan_dir/fuzz/fuzz_$n" ] || { mmvo_log "check.sh: --fuzz-only: no fuzz target '$n' (see tests/fuzz/fuzz_targets.cc)"; exit 2; }
      wanted+=("$asan_dir/fuzz/fuzz_$n")
    done
    fuzz_bins=("${wanted[@]}")
  fi
  mmvo_log "fuzzing ${#fuzz_bins[@]} targets for $fuzz_seconds s each, $fuzz_jobs at a time"
  # One target per core: each is single-threaded, so the batches share the machine without slowing.
  for ((i = 0; i < ${#fuzz_bins[@]}; i += fuzz_jobs)); do
    batch=("${fuzz_bins[@]:i:fuzz_jobs}")
    for bin in "${batch[@]}"; do
      name="$(basename "$bin")"; name="${name#fuzz_}"
      rm -f "$asan_dir/fuzz-findings/$name.result"
      fuzz_one "$name" "$bin" &
    done
    wait
    for bin in "${batch[@]}"; do
      name="$(basename "$bin")"; name="${name#fuzz_}"
      read -r execs crashes <"$asan_dir/fuzz-findings/$name.result" 2>/dev/null || { execs=0; crashes=1; }
      echo "fuzz $name: $execs execs, $crashes crashes"
      if [ "$crashes" -gt 0 ]; then
        failed=1
        mmvo_log "fuzz $name: findings in $asan_dir/fuzz-findings/$name (log: $asan_dir/fuzz-findings/$name.log)"
        tail -n 30 "$asan_dir/fuzz-findings/$name.log" >&2
      fi
    done
  done
  rm -rf "$fuzz_tmp"
fi

# --- soak ------------------------------------------------------------------------------------------
if [ "$soak_frames" -gt 0 ]; then
  soak_input=(--synthetic "$soak_frames")
  if [ -n "$soak_sequence" ]; then
    n=$(awk '!/^[ \t]*#/ && NF > 0' "$soak_sequence/rgb.txt" 2>/dev/null | wc -l)
    [ "$n" -gt 0 ] || n=$(find "$soak_sequence" -maxdepth 2 -name '*.png' | wc -l)
    [ "$n" -gt 0 ] || { mmvo_log "check.sh: --soak-sequence: no frames found in $soak_sequence"; exit 2; }
    soak_input=("$soak_sequence" --loops $(( (soak_frames + n - 1) / n )) --frames "$soak_frames" --warmup 0)
  fi
  mmvo_log "soak: $soak_frames frames (${soak_input[*]} ${soak_set[*]}) under ASan (LeakSanitizer at exit)"
  set +e
  "$asan_dir/apps/mmvo_bench" "${soak_input[@]}" "${soak_set[@]}" --rss-every 500 --no-progress \
    --json "$asan_dir/soak.json" | tee "$asan_dir/soak.txt"
  code=${PIPESTATUS[0]}
  set -e
  if [ "$code" -ne 0 ]; then
    mmvo_log "soak: mmvo_bench failed under ASan (exit $code; a LeakSanitizer report ends it so)"; failed=1
  else
    # Flat RSS: the last sample within 10 % + 32 MiB of the first one at or after frame 1,000 (the
    # map's window is full by then; ASan's quarantine and shadow move RSS by tens of MiB).
    if ! awk '/^memory after/ { f = $3 + 0; line = $0; sub(/.*RSS +/, "", line); r = line + 0; if (f >= 1000 && ref == "") { ref = r; rf = f } last = r; lf = f }
              END { if (ref == "") { print "soak: shorter than 1,000 frames, RSS not judged"; exit 0 }
                    printf "soak: RSS %.1f MiB after %d frames, %.1f MiB after %d\n", ref, rf, last, lf
                    exit !(last <= 1.10 * ref + 32) }' "$asan_dir/soak.txt"; then
      mmvo_log "soak: RSS not flat (see the samples above)"; failed=1
    fi
  fi
fi

mmvo_log "check.sh: $(( $(date +%s) - start )) s, $([ "$failed" -eq 0 ] && echo clean || echo FINDINGS)"
exit "$failed"
