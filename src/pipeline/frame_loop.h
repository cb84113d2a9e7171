// Internal: the one loop every run goes through — file replay in its three modes (RunReplay), the
// OpenCV peer (the same, with another FrameProcessor) and live input (LiveTracking). It takes the
// positions of a FrameSource in order, hands the processor its IMU up to each frame, Processes
// it, measures latency, counts into the summary and reports every position to the caller's hooks.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "mmvo/pipeline/replay.h"
#include "pipeline/frame_pipeline.h"

namespace mmvo {

struct FrameLoopHooks {
  // Before a frame is processed (its camera stamp): the processor's IMU samples up to it.
  std::function<void(double t_s, FrameProcessor& processor)> imu;
  // A processed frame's result as soon as its pose is out, before the work it leaves for after it
  // (FrameProcessor::FinishFrame: a keyframe's map insertion), so that a live consumer gets the pose
  // first; its stage times then lack that work.
  std::function<void(const ReplayItem& item, const FrameResult& result)> on_pose;
  // After each position, in order: `result` for a processed frame (complete: FinishFrame's times
  // included), null for a corrupt or dropped one.
  std::function<void(const ReplayItem& item, const FrameResult* result, const ReplaySummary& so_far)> on_item;
  // Keep every frame's stage times and latency in the summary (a replay's report); a long-running
  // live feed counts only, so that its memory stays flat.
  bool keep_samples = true;
};

enum class LoopEnd {
  kEnd,          // the source ended
  kInterrupted,  // *stop was set (summary.interrupted)
  kCorruptStop,  // a corrupt frame with stop_on_corrupt; *error says which
};

// Counts one processed frame into the summary (states, events, stage times, map, IMU prior).
void CountFrame(const FrameResult& r, ReplaySummary* summary, bool keep_samples = true);

LoopEnd RunFrameLoop(FrameSource& source, FrameProcessor& processor, bool stop_on_corrupt,
                     const std::atomic<bool>* stop, const FrameLoopHooks& hooks, ReplaySummary* summary,
                     std::string* error);

}  // namespace mmvo
