// The frame processor contract: what every run loop (file replay in any mode, live input, the ROS
// node) drives per frame, and what it gets back. MMVO's Tracker (tracking/tracker.h) is one
// processor; OpenCV's RGB-D odometry (baseline/) is another, so that both run through the same
// loops.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"
#include "mmvo/features/types.h"
#include "mmvo/imu/imu_status.h"

namespace mmvo {

enum class TrackingState { kTracking, kPredicted, kLost };
const char* ToString(TrackingState state);

// A link between two coordinate origins (tracker.reloc): a keyframe of origin `from_origin` (B)
// relocalised in the older origin `to_origin` (A). T_to_from = T_A_B maps B's coordinates into A's,
// both as the trajectory writes them (gravity-aligned when the output is): A's pose of a B frame is
// T_A_B * T_B_cam. Covariance of xi = (rho [m], phi [rad]) with the true T_A_B = T_A_B * exp(xi):
// the relocalisation's (its inliers' reprojection); B's own drift since its start is not in it.
struct OriginLink {
  int from_origin = -1;
  int to_origin = -1;
  int frame_index = -1;  // the keyframe of B
  double timestamp_s = 0.0;
  int keyframe_index = -1;  // A's keyframe it was verified against (frame index)
  int inliers = 0;
  Isometry3 T_to_from = Isometry3::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// Everything the tracker says about one frame.
struct FrameResult {
  int frame_index = -1;
  double timestamp_s = 0.0;
  TrackingState state = TrackingState::kLost;
  int origin_id = -1;       // -1 when the frame has no pose (lost, no origin yet)
  bool new_origin = false;  // this frame anchors a new origin (first frame or after a loss)
  bool loss_event = false;  // tracking was declared lost at this frame
  // Relocalisation (tracker.reloc): the frame was located against the keyframe database (it could
  // not be tracked), with how many similar keyframes, and whether one verified and gave its pose
  // (then `reloc_keyframe_index` is that keyframe's frame index, and the frame the new keyframe).
  bool reloc_attempted = false;
  bool relocalised = false;
  int reloc_candidates = 0;
  int reloc_keyframe_index = -1;
  std::optional<OriginLink> link;  // this keyframe linked its origin to an older one
  // Map reuse (tracker.map.reuse): the older keyframe (frame index) that the keyframe insertion at
  // this frame brought back into the local map as an anchor, -1 when none.
  int map_anchor_keyframe = -1;
  int reloc_database_keyframes = 0;  // the keyframe database after this frame: keyframes kept
  double reloc_database_mb = 0.0;    // ... and their memory [MiB]
  bool is_keyframe = false;          // this frame became the matching source
  int new_keyframe_index = -1;       // frame that became the keyframe at this step (this or an earlier one)
  int keyframe_index = -1;           // frame index of the keyframe it was tracked against
  Isometry3 T_origin_cam = Isometry3::Identity();
  Isometry3 T_keyframe_cam = Isometry3::Identity();
  // Covariance of the visual motion estimate behind the pose (CME's, of the frame -> keyframe motion;
  // the keyframe's own uncertainty is not in it): xi = (rho [m], phi [rad]) with the true pose
  // T_cam_origin = exp(xi) * estimate, a perturbation in the camera frame. Zero when the pose has
  // no such estimate (predicted or origin frames, configurations without CME).
  Eigen::Matrix<double, 6, 6> covariance_cam = Eigen::Matrix<double, 6, 6>::Zero();
  int num_features = 0;                             // point features extracted on this frame
  std::map<std::string, int> features_by_detector;  // points / lines per detector name
  int num_matches = 0;                              // keyframe -> frame point matches
  int num_lines = 0;                                // line segments extracted on this frame
  int num_line_matches = 0;                         // keyframe -> frame line matches
  int num_line_correspondences = 0;                 // line matches with a 3D keyframe segment, handed to CME
  int num_size_fallbacks = 0;                       // GFTT features whose FEF² size is a fallback (not for mapping)
  int num_correspondences = 0;                      // matches with keyframe depth, handed to PnP
  int num_inliers = 0;                              // PnP inliers
  double inlier_rmse_px = 0.0;
  // Local map (tracker.map.enabled): landmarks predicted visible in this frame, landmark inliers of
  // the map refinement that gave the pose (0: the frame -> keyframe pose was kept), and whether a
  // bundle adjustment result was taken into the map at the start of this frame (its solve time,
  // on whichever thread it ran), and whether a background solve was still running when the frame
  // was done (the frame did not wait for it).
  int num_map_in_view = 0;
  int num_map_matches = 0;
  bool ba_applied = false;
  double ba_solve_ms = 0.0;
  double ba_cpu_ms = 0.0;  // the solve's CPU time on its thread
  bool ba_in_flight = false;
  // IMU (tracker.imu): the motion prior, or the predicted pose, came from the preintegrated IMU;
  // `imu_full`: its translation too (gravity and velocity known), else rotation only.
  bool imu_prior = false;
  bool imu_full = false;
  std::map<std::string, double> stage_ms;  // per-stage wall time, "total" included
  // Time budget (tracker.budget_ms, budget.h): the point and line detectors that ran on this frame
  // (every configured one without a budget), the fraction of their max_features, the budget the
  // frame was planned for [ms] (0: off), and what each detector's features gave: PnP inliers per
  // point detector, line correspondences per line detector.
  std::vector<std::string> stages_run;
  double feature_scale = 1.0;
  double budget_ms = 0.0;
  std::map<std::string, int> useful_by_detector;

  bool HasPose() const { return origin_id >= 0; }
};

// A keyframe's pose as the tracker knows it at the end: refined by the local map's bundle
// adjustment while it was in the window (tracker.map), else as it was tracked.
struct KeyframePose {
  int frame_index = -1;
  double timestamp_s = 0.0;
  int origin_id = -1;
  Isometry3 T_origin_kf = Isometry3::Identity();
};

// A frame after feature extraction (Tracker::Prepare).
struct PreparedFrame {
  RgbdFrame frame;
  FrameFeatures features;
  std::map<std::string, double> stage_ms;  // extraction stages
  std::vector<std::string> stages_run;     // detectors that ran (FrameResult::stages_run)
  double feature_scale = 1.0;
  double budget_ms = 0.0;
};

// What a replay runs per frame ("frame -> FrameResult"): Prepare does the work that needs no
// earlier frame (validation, extraction; the pipelined and real-time modes run it on another thread,
// ahead), Process the rest, in frame order on one thread. MMVO's Tracker is one; OpenCV's RGB-D
// odometry (baseline/) is another, so that both run through the same replay loop and modes
// (RunReplay) and the same live loop (LiveTracking).
class FrameProcessor {
 public:
  virtual ~FrameProcessor() = default;
  virtual PreparedFrame Prepare(const RgbdFrame& frame) = 0;
  virtual FrameResult Process(PreparedFrame prepared) = 0;
  // After Process() returned and its pose was taken: the work the frame leaves for before the next
  // one (the tracker's keyframe insertion), its times added to *r. Optional: Process() does it first.
  virtual void FinishFrame(FrameResult* r) {}
  // IMU samples, in time order, before the frame they lead up to (pipeline/imu_feed.h); ignored by default.
  virtual void AddImu(const ImuSample& sample) {}
  // IMU clock minus camera clock [s].
  virtual double ImuTimeOffsetS() const { return 0.0; }
  virtual ImuStatus Imu() const { return {}; }
  // Before a live feed's first frame: first-use allocations done (changes no result).
  virtual void WarmUp() {}
  // Whether frames come from a pipelined or live feed, where background work may not delay them.
  virtual void SetConcurrentMapping(bool concurrent) {}
  // Whether frames arrive on a live clock (--realtime, live input): a time budget then measures
  // its costs (budget.h, clock auto). Call before the first frame.
  virtual void SetRealtime(bool realtime) {}
  // After each processed frame on a live clock: its arrival-to-pose latency [ms].
  virtual void ObserveLatency(double latency_ms) {}
  // End of a run: background work finished, so that KeyframePoses() is final.
  virtual void FinishMapping() {}
  // Keyframe poses at the end (empty for a processor without keyframes).
  virtual std::vector<KeyframePose> KeyframePoses() const { return {}; }
};

}  // namespace mmvo
