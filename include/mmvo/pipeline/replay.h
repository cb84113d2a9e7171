// Replays a recorded sequence through a FrameProcessor (MMVO's Tracker, or a peer) and writes the outputs: the TUM
// trajectory (every frame with a pose, flushed as it goes, `# origin <id>` before each origin's first pose), a
// per-frame CSV report and a JSON summary with per-stage timings.
//
// Three modes (ReplayOptions::mode), one loop, the same outputs (live input: pipeline/live.h):
//   sequential  read, Prepare and Track one frame after the other on the calling thread;
//   pipelined   a reader thread reads and Prepares (extracts) frame k+1 while the calling thread
//               Tracks frame k; a bounded queue (2 prepared frames) in between. The poses are
//               bit-for-bit those of the sequential mode (see the Tracker's thread-safety note),
//               unless a local map's bundle adjustment runs on its own thread (tracker.map.ba.thread
//               `auto` or `background`: the modes other than sequential tell the tracker so);
//   realtime    a live camera: frames arrive at wall start + (t_k - t_0) / realtime_speed. A camera
//               thread decodes ahead (realtime_read_ahead frames, before its clock starts: decoding
//               is the camera's job, not latency) and at arrival puts the frame into a one-frame
//               mailbox; a frame still there when the next one arrives is dropped (counted,
//               reported as `dropped`), so nothing queues up. Extraction of the newest frame runs
//               on its own thread, overlapping Track of the previous one.
// Latency of a frame = when its pose is available - when it arrived; in realtime mode arrival is
// the scheduled arrival (or, for a late arrival, when the decoder had the frame ready), in the other
// modes the moment the frame had been read (decoded).
// An error on any thread (InvalidInput, IoError, a FrameError with stop_on_corrupt) reaches the
// caller as the same exception, at its place in frame order, after the threads are joined; the
// outputs written so far stay written.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "mmvo/core/file_paths.h"
#include "mmvo/core/timing.h"
#include "mmvo/io/sequence.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

enum class ReplayMode { kSequential, kPipelined, kRealtime };
const char* ToString(ReplayMode mode);                // "sequential", "pipelined", "realtime"
ReplayMode ParseReplayMode(const std::string& name);  // throws ConfigError naming replay.mode

constexpr double kMinRealtimeSpeed = 0.01;  // ReplayOptions::realtime_speed's range
constexpr double kMaxRealtimeSpeed = 100.0;

struct ReplayOptions {
  std::string trajectory_path;  // TUM trajectory output (required)
  std::string frames_path;      // per-frame CSV report ("" = none)
  std::string json_path;        // summary JSON ("" = none)
  // Keyframe poses at the end of the run (TUM format, `# origin N` before each origin's first),
  // refined by the local map's bundle adjustment where the configuration has one ("" = none).
  std::string keyframes_path;
  // Links between coordinate origins (tracker.reloc), a line each as they are found ("" = none).
  std::string links_path;
  int max_frames = 0;                // stop after this many frames (0 = all)
  bool progress = true;              // progress line on stderr
  bool stop_on_corrupt = false;      // a corrupt frame stops the run (otherwise it is skipped)
  std::string config_name;           // recorded in the JSON
  std::string tool = "mmvo_replay";  // names the run in the trajectory header and the progress line
  ReplayMode mode = ReplayMode::kSequential;
  double realtime_speed = 1.0;  // realtime: playback speed in [0.01, 100] (0.5 = half the recorded rate)
  // realtime: frames the simulated camera decodes ahead, all of them before its clock starts (>= 1;
  // ~1.5 MB per 640x480 frame, so the default holds up to ~380 MB). A live camera delivers decoded
  // frames: the default keeps PNG decoding (~10 ms of CPU a frame here) out of clips of up to 256
  // frames, such as the TUM heads; a small value measures with the decoder competing for the cores.
  int realtime_read_ahead = 256;
  // realtime: the simulated camera's decoder thread runs at this niceness (0-19; Linux), so that
  // replaying from PNG files takes only the CPU the pipeline leaves — a live camera delivers decoded
  // frames. Measured on a 1,500-frame rendered sequence (2 cores): at 0 the decoder's ~5 ms a frame
  // lengthened extraction from 8.2 to 11.3 ms. A decoder that falls behind makes frames arrive
  // late, which the summary counts (late_arrivals).
  int realtime_decoder_nice = 19;
  // When set (from another thread or a signal handler), the replay stops at the next frame
  // boundary: every output is completed with what was tracked so far and the summary says
  // `interrupted` (null = run to the end).
  const std::atomic<bool>* stop = nullptr;
  // Files the run reads besides the reader's own (SequenceReader::InputFiles): the configuration,
  // the camera file. No output may be one of them, nor one of the reader's, nor another output.
  std::vector<RolePath> inputs;

  void Validate() const;  // throws ConfigError naming the option
  // The outputs with their option names (--out, --frames-report, --json, --keyframes-out).
  std::vector<RolePath> Outputs() const;
};

struct ReplaySummary {
  std::string sequence;
  std::string config;
  std::string mode = "sequential";
  int frames = 0;                    // frames given to the tracker
  int sequence_frames = 0;           // frames the sequence lists
  int tracked_frames = 0;            // visual pose
  int predicted_frames = 0;          // motion-prior pose only
  int lost_frames = 0;               // no pose
  int lost_events = 0;               // loss-of-tracking events
  int origins = 0;                   // coordinate origins started
  int reloc_attempts = 0;            // frames located against the keyframe database (tracker.reloc)
  int relocalisations = 0;           // ... that it relocalised
  std::vector<OriginLink> links;     // links between origins, in the order found
  int reloc_database_keyframes = 0;  // the keyframe database at the end: keyframes kept
  double reloc_database_mb = 0.0;    // ... and their memory [MiB]
  int map_anchors = 0;               // older keyframes map reuse brought back (tracker.map.reuse)
  int keyframes = 0;
  int corrupt_frames = 0;    // skipped unreadable frames
  int dropped_frames = 0;    // realtime: frames replaced in the mailbox before extraction took them
  int late_arrivals = 0;     // realtime: frames the replay's decoder had ready only after their
                             // arrival time (the replay machine was behind, not the pipeline)
  bool interrupted = false;  // ReplayOptions::stop ended the run before the last frame
  double wall_s = 0.0;
  StageTimings timings;  // per stage, milliseconds per frame
  StageTimings latency;  // stage "latency": arrival to pose, milliseconds per tracked frame
  // Local map: the landmark inliers of each frame with a pose (not an origin's first), and the
  // solve time of each bundle adjustment taken into the map (stage "ba_solve", ms, any thread).
  std::vector<double> map_matches;
  StageTimings ba;
  double ba_cpu_ms = 0.0;  // CPU time of the applied solves, on whichever thread they ran
  bool HasMap() const { return !map_matches.empty() || !ba.Empty(); }
  ImuStatus imu;             // the tracker's IMU at the end of the run
  int imu_prior_frames = 0;  // frames whose motion prior (or predicted pose) came from the IMU
  // Depth: frames given to the tracker with a depth image, and those of them with any usable pixel
  // (DepthCheck); `depth_problem` says why none had one ("" when some had).
  int depth_frames = 0;
  int depth_valid_frames = 0;
  std::string depth_problem;
  // Feature composition: frames each point / line detector ran on (all of them without a time
  // budget); frames planned under a budget (tracker.budget_ms), the sums of their budgets [ms] and
  // feature scales.
  std::map<std::string, int> stage_runs;
  int budget_frames = 0;
  double budget_ms_sum = 0.0;
  double feature_scale_sum = 0.0;
};

// Runs the whole sequence (or max_frames) in options.mode. The outputs are checked first against the
// inputs and each other (CheckOutputPaths: ConfigError, nothing written), then every output file is
// opened before the first frame (IoError naming a path that cannot be written); a write failure
// during the run is an IoError naming the file. The summary and keyframes are written to a
// temporary beside their path and renamed at the end (TextFileOutput): a failed run leaves them as
// they were. A corrupt frame is logged and skipped,
// or — with stop_on_corrupt — ends the run with a FrameError after the outputs so far are written.
// frames + corrupt_frames + dropped_frames = frames visited.
ReplaySummary RunReplay(SequenceReader& reader, FrameProcessor& processor, const ReplayOptions& options);

// The summary as JSON: mode, interrupted, frames, tracked_frames, lost_events, ..., dropped_frames and
// `map` ({"matches_mean", "matches_min", "ba_runs", "ba_mean_ms", "ba_p95_ms", "ba_max_ms", "ba_cpu_s"}, only
// with a local map),
// `imu` ({"used", "samples", "rejected", "gaps", "prior_frames", "predicted_frames", "gyro_bias",
// "accel_bias", "gravity_in_origin" (null until known), "init_time_s"}), `composition` ({"runs":
// {"<detector>": frames}, "budget_frames", "budget_ms_mean", "feature_scale_mean"}), late_arrivals (0 outside
// realtime), `latency` ({"mean_ms", "p95_ms", "max_ms"}, every mode, arrival as defined above) and `stages`
// ({"<stage>": {"mean_ms", "p50_ms", "p95_ms", "max_ms"}}, with `total`).
std::string ReplaySummaryJson(const ReplaySummary& summary);

// A short human-readable summary.
std::string ReplaySummaryText(const ReplaySummary& summary);

}  // namespace mmvo
