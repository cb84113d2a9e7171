// Per-stage timing of the tracker on a recorded sequence (mmvo_bench): frames after a warm-up,
// per-stage mean / p50 / p95 / max, feature counts per detector and, optionally, the process's
// memory (resident set) sampled every N frames, to show that memory stays bounded.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "mmvo/core/timing.h"
#include "mmvo/io/sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {

struct BenchmarkOptions {
  int frames = 200;       // frames measured (after the warm-up); fewer if the sequence ends
  int warmup_frames = 5;  // frames tracked but not measured (caches, first keyframe)
  int rss_every = 0;      // memory sample every this many tracked frames (0 = no sampling)
  // Growth over a long run: the tracker's time per frame without inline bundle adjustment over the
  // first and the last this many measured frames (BenchmarkResult::first / last).
  int growth_window = 1000;
  bool progress = true;  // progress line on stderr
  // When set (e.g. by a signal handler), the run stops at the next frame boundary and returns what
  // it measured so far, with BenchmarkResult::interrupted.
  const std::atomic<bool>* stop = nullptr;
};

// Memory of this process, from /proc/self/status (Linux), in MiB.
struct MemoryUsage {
  double rss_mb = 0.0;  // VmRSS: resident now
  double hwm_mb = 0.0;  // VmHWM: peak resident so far
};

// One sample taken after `frame` frames were tracked (warm-up included).
struct MemorySample {
  int frame = 0;
  double elapsed_s = 0.0;  // wall time since the run started [s]
  MemoryUsage usage;
};

struct BenchmarkResult {
  std::string sequence;
  std::string config;
  int frames = 0;                                // measured frames
  double wall_s = 0.0;                           // whole run including warm-up and reading [s]
  StageTimings timings;                          // per stage [ms]
  std::map<std::string, StageTimings> features;  // per detector: counts per frame (stored as "ms")
  std::vector<MemorySample> memory;              // with rss_every > 0: frame 1, every N, the last
  // Per measured frame: the tracker's time without the inline bundle adjustment (total - ba) [ms].
  std::vector<double> tracker_ms;
  int growth_window = 1000;  // BenchmarkOptions::growth_window
  bool interrupted = false;  // BenchmarkOptions::stop ended the run early
};

// Parses the VmRSS / VmHWM lines of a /proc/<pid>/status text (kB) into MiB. Throws IoError
// naming `source` when either line is missing or malformed.
MemoryUsage ParseProcStatus(const std::string& text, const std::string& source);
// The current process's memory (reads /proc/self/status; IoError when it cannot be read).
MemoryUsage CurrentMemoryUsage();

// The tracker's time without inline BA (BenchmarkResult::tracker_ms) over the whole run and its
// first and last `window` frames (window = min(growth_window, frames)).
struct GrowthWindows {
  int window = 0;
  TimingSummary all, first, last;
};
GrowthWindows TrackerGrowth(const BenchmarkResult& result);

// Tracks the sequence and collects timings. Corrupt frames are skipped (and not measured).
BenchmarkResult RunBenchmark(SequenceReader& reader, Tracker& tracker, const BenchmarkOptions& options);

// `stages` as in the replay summary, `features` {"<detector>": {"mean", "p50", "max"}} and, when
// sampled, `memory` {"peak_rss_mb", "samples": [{"frame", "elapsed_s", "rss_mb", "hwm_mb"}]}.
std::string BenchmarkJson(const BenchmarkResult& result);
// A table: one row per stage (mean, p50, p95, max), the feature counts and the memory samples.
std::string BenchmarkText(const BenchmarkResult& result);

}  // namespace mmvo
