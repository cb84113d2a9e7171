// Live input: frames and IMU samples pushed by a driver (a ROS node's callbacks, a camera SDK),
// through the same loop as a file replay (RunReplay's counting, IMU hand-over and results).
//
//   driver threads  PushFrame / PushImu (any thread; frames in increasing stamp order)
//   extraction      takes the newest waiting frame and Prepares it while the previous one is tracked
//   Run's thread    Processes the frames in order and hands each result to the callback
//
// Policy `latest` is the real-time arrangement: a one-frame mailbox, so a frame that arrives while
// the previous one is still waiting there is dropped (counted, reported to the callback) and
// nothing queues up. Policy `queue` processes every frame: PushFrame waits while `queue_frames`
// frames are waiting (for recordings played into a live interface where every frame matters).
//
// IMU: before a frame at t is processed, the samples up to the first one at or after t + the
// processor's IMU time offset are handed over (as ImuFeed does for files); when that sample has not
// arrived yet, the frame waits for it at most `imu_wait_ms` (IMU messages can trail the image).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "mmvo/core/frame.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

struct LiveOptions {
  std::string policy = "latest";  // latest | queue
  int queue_frames = 2;           // queue: frames waiting before PushFrame blocks (>= 1)
  double imu_wait_ms = 50.0;      // how long a frame waits for the IMU sample that closes it [ms], >= 0
  // Keep every frame's stage times and latency for Run's summary (a bounded test or recording);
  // off, the summary only counts, so that a feed running for days keeps flat memory.
  bool keep_timings = false;

  void Validate() const;  // throws ConfigError naming the option (live.<key>)
};

// What the callback learns besides the result: the frame's place and its latency.
struct LiveFrameInfo {
  int position = 0;  // pushes accepted before it
  double timestamp_s = 0.0;
  double latency_ms = 0.0;  // PushFrame to the callback, the pose just out (processed frames)
  bool dropped = false;     // `latest` policy: replaced in the mailbox by a newer frame; no result
};

class LiveTracking {
 public:
  // `result` is null for a dropped frame. Called on Run's thread, in position order; a processed
  // frame's as soon as its pose is out, before a keyframe's map insertion (FrameProcessor::FinishFrame),
  // whose time its stage times therefore lack.
  using Callback = std::function<void(const FrameResult* result, const LiveFrameInfo& info)>;

  LiveTracking(FrameProcessor& processor, const LiveOptions& options);  // validates; warms the processor up
  ~LiveTracking();                                                      // Close()s and joins the extraction thread
  LiveTracking(const LiveTracking&) = delete;
  LiveTracking& operator=(const LiveTracking&) = delete;

  // Takes the frame as it is: its images are not copied, so they must not be written afterwards
  // (hand over fresh buffers per frame, as a driver's messages are).
  // False (the frame is not taken, and counted) when its stamp is not after the previous accepted
  // frame's or the feed is closed; `why` (optional) says which.
  bool PushFrame(RgbdFrame frame, std::string* why = nullptr);
  void PushImu(const ImuSample& sample);
  // End of input: Run returns once the frames already pushed are done.
  void Close();
  // Processes frames until Close() (or *stop); blocks. Call once. An error of the processor
  // (InvalidInput for a frame of the wrong size) reaches the caller here, after the frames before it.
  ReplaySummary Run(const Callback& callback, const std::atomic<bool>* stop = nullptr);

  int RejectedFrames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mmvo
