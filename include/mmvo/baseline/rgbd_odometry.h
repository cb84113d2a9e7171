// The peer baseline (issue 5): OpenCV contrib's dense RGB-D odometry, frame to frame and chained,
// so that MMVO can be compared with a well-known external method under identical conditions (same
// sequence reader, camera, outputs and evaluation).
//
//   method rgbd: cv::rgbd::RgbdOdometry    (photometric, Steinbruecker, Sturm, Cremers 2011)
//   method icp:  cv::rgbd::RgbdICPOdometry (photometric + point-to-plane ICP energy)
//
//   mmvo::RgbdBaseline baseline(options, camera);
//   for (each RgbdFrame frame) {
//     const mmvo::BaselineResult r = baseline.Track(frame);   // r.T_origin_cam, r.state
//   }
//
// OpenCV's Rt of compute(src, dst) maps source-frame points into the destination frame
// (p_dst = Rt * p_src). With src = current and dst = reference that is T_ref_cur, and the chain is
// T_origin_cur = T_origin_ref * T_ref_cur. The reference is the previous frame with depth; after a
// single failed frame it stays the last tracked one.
// When compute fails, or the frame has no depth, the pose is the constant-velocity prediction and
// the frame is marked predicted: no frame is dropped. There is a single origin (0).
//
// OpenCV's odometry models an ideal pinhole (K only). By default the images are used as recorded,
// as in OpenCV's own evaluation sample; `undistort` remaps colour and depth to the pinhole first.
//
// Thread-safety: not re-entrant; feed frames from one thread in timestamp order. Deterministic
// (OpenCV's point subsampling uses a fixed seed).
#pragma once

#include <map>
#include <memory>
#include <string>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

// Defaults are OpenCV's own (depth.hpp), except the depth range, which is MMVO's DepthOptions range.
struct RgbdBaselineOptions {
  std::string method = "rgbd";         // rgbd (RgbdOdometry) | icp (RgbdICPOdometry)
  double min_depth_m = 0.3;            // closer depth is not used [m] (MMVO's DepthOptions)
  double max_depth_m = 6.0;            // farther depth is not used [m] (MMVO's DepthOptions)
  double max_depth_diff_m = 0.07;      // correspondences with a larger depth difference are dropped [m]
  double max_points_part = 0.07;       // share of the pixels sampled per pyramid level
  int pyramid_levels = 4;              // pyramid levels (OpenCV: 4)
  int iterations = 7;                  // Gauss-Newton iterations on every level but the coarsest
  int iterations_coarsest = 10;        // iterations on the coarsest level
  double min_gradient_magnitude = 10;  // pixels with a weaker intensity gradient are not used [gray/px]
  double max_translation_m = 0.15;     // a larger motion between two frames counts as a failure [m]
  double max_rotation_deg = 15.0;      // a larger rotation between two frames counts as a failure [deg]
  bool undistort = false;              // remap images to the ideal pinhole first (OpenCV's sample: no)

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key (baseline.<key>)
};

// "opencv_rgbd" / "opencv_icp": the configuration name in the replay summary.
std::string BaselineConfigName(const RgbdBaselineOptions& options);

struct BaselineResult {
  int frame_index = -1;
  double timestamp_s = 0.0;
  TrackingState state = TrackingState::kPredicted;  // kTracking or kPredicted (never lost)
  bool success = false;                             // OpenCV computed this frame's motion (or it is the origin)
  bool new_origin = false;                          // the first frame
  Isometry3 T_origin_cam = Isometry3::Identity();
  std::map<std::string, double> stage_ms;  // "prepare", "odometry", "total"
};

// A FrameProcessor: Prepare only hands the frame on (OpenCV's odometry needs the previous frame
// for everything it does), Process tracks it; RunReplay runs it in any mode.
class RgbdBaseline final : public FrameProcessor {
 public:
  RgbdBaseline(const RgbdBaselineOptions& options, const PinholeCamera& camera);  // validates
  ~RgbdBaseline();
  RgbdBaseline(const RgbdBaseline&) = delete;
  RgbdBaseline& operator=(const RgbdBaseline&) = delete;

  // Throws InvalidInput for a colour image that is not 8-bit BGR of the camera's size, or a depth
  // image that is not empty and not CV_16UC1 of that size.
  BaselineResult Track(const RgbdFrame& frame);
  PreparedFrame Prepare(const RgbdFrame& frame) override;
  FrameResult Process(PreparedFrame prepared) override;

  int failures() const { return failures_; }  // frames whose OpenCV compute failed
  const RgbdBaselineOptions& options() const { return options_; }

 private:
  struct State;
  RgbdBaselineOptions options_;
  std::unique_ptr<State> state_;
  int failures_ = 0;
};

// The FrameResult the replay outputs expect (origin 0, no keyframes).
FrameResult ToFrameResult(const BaselineResult& result);

// mmvo_replay's loop with the baseline in place of the tracker: same trajectory file, per-frame
// report, summary JSON and corrupt-frame handling (see pipeline/replay.h).

}  // namespace mmvo
