// The MMVO tracker: composes the stages (extraction, matching, scoring, motion estimation, the
// local map, keyframe selection) for one RGB-D stream. It holds no stage logic itself: each stage
// is a function or a small class of src/tracking/ (docs/ARCHITECTURE.md lists them in order).
//
//   mmvo::TrackerOptions options;                       // or LoadPipelineConfig("full").tracker
//   mmvo::Tracker tracker(options, mmvo::LoadCamera("config/cameras/tum_fr1.yaml"));  // io/camera_file.h
//   for (each RgbdFrame frame) {
//     const mmvo::FrameResult r = tracker.Track(frame);
//     if (r.HasPose()) use(r.origin_id, r.T_origin_cam);
//   }
//
// Thread-safety: a Tracker is not re-entrant; feed frames from one thread in timestamp order.
// Given the same options and frames, the output is deterministic. Track(frame) is
// Track(Prepare(frame)); Prepare touches only the extraction state and Track(PreparedFrame) only
// the tracking state, so a pipelined caller may run Prepare(frame k+1) on one thread while
// Track(prepared frame k) runs on another — as long as each of the two is called in frame order —
// and gets exactly the sequential result.
#pragma once

#include <memory>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/tracking/frame_processor.h"
#include "mmvo/tracking/tracker_options.h"

namespace mmvo {

class BudgetController;  // the internal parts: tracking/budget_controller.h, frame_extraction.h, tracker_state.h
class FrameExtraction;
struct TrackerState;

class Tracker final : public FrameProcessor {
 public:
  Tracker(const TrackerOptions& options, const PinholeCamera& camera);  // validates options
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // IMU samples (IMU clock, t_imu = t_cam + tracker.imu.time_offset_s, increasing), given before
  // the frame they lead up to: Track(frame at t) uses the samples up to t, and needs one at or after
  // t (or within tracker.imu.max_gap_s of it). Bad samples (NaN, out of order, beyond range) are
  // rejected, counted and logged. Without tracker.imu.enabled they are ignored. Call from the
  // thread that calls Track(PreparedFrame).
  void AddImu(const ImuSample& sample) override;
  double ImuTimeOffsetS() const override;
  // What the IMU has done so far (samples, bias, gravity); `used` false without samples.
  ImuStatus Imu() const override;
  const TrackerOptions& options() const;
  // Tracks one frame (BGR colour + 16-bit depth of the camera's size; depth may be empty, then the
  // frame is tracked against the keyframe but cannot become one). Throws InvalidInput for frames of
  // the wrong type or size.
  FrameResult Track(const RgbdFrame& frame);
  // The two halves of Track(frame), see the thread-safety note above. Prepare validates the frame
  // (same InvalidInput cases) and extracts its features.
  PreparedFrame Prepare(const RgbdFrame& frame) override;
  FrameResult Track(PreparedFrame prepared);
  FrameResult Process(PreparedFrame prepared) override { return Track(std::move(prepared)); }
  // After Track() returned a frame that became a keyframe: its insertion into the local map (and a
  // bundle adjustment inline), which Track leaves until its pose is out. Adds the times to r's
  // "map", "ba" and "total" ("pose" stays the time to the pose). Not calling it changes no pose:
  // the next Track() inserts first (and its time then counts in that frame's).
  void FinishFrame(FrameResult* r) override;
  // Forgets keyframe, origin and motion history (the origin counter keeps counting).
  void Reset();
  // Runs the extraction stages once on a synthetic texture of the camera's size so that their
  // buffers exist before the first real frame (measured: the first frame's extraction otherwise
  // takes 3-4x a normal one, which a real-time feed pays in dropped frames). Changes no result.
  void WarmUp() override;
  // Tells the tracker whether its frames come from a live or pipelined feed, where nothing may
  // delay a frame: with tracker.map.ba.thread `auto`, bundle adjustment then runs on its own
  // thread (its result taken at a frame boundary), otherwise inline (deterministic). Call before
  // the first frame.
  void SetConcurrentMapping(bool concurrent) override;
  // With a time budget (tracker.budget_ms): measured costs on a live clock (clock auto), and the
  // latency as load. No effect without a budget.
  void SetRealtime(bool realtime) override;
  void ObserveLatency(double latency_ms) override;
  // End of a run: waits for a running bundle adjustment and takes its result, so that
  // KeyframePoses() has the last refinement. Tracking may continue afterwards.
  void FinishMapping() override;
  // Every keyframe of the run, in order, with its latest pose.
  std::vector<KeyframePose> KeyframePoses() const override;

 private:
  std::unique_ptr<BudgetController> budget_;     // null without tracker.budget_ms; shared by both halves
  std::unique_ptr<FrameExtraction> extraction_;  // what Prepare touches
  std::unique_ptr<TrackerState> state_;          // what Track(PreparedFrame) touches
};

}  // namespace mmvo
