// The tracker end to end on rendered sequences: the loss-of-tracking state machine (tracking ->
// predicted -> lost -> new origin), and the `full` configuration's accuracy with and without lines,
// against the renderer's exact ground truth.
#include <gtest/gtest.h>

#include <cstdio>

#include "mmvo/eval/evaluate.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

std::vector<FrameResult> TrackAll(SyntheticSequence& seq, const TrackerOptions& options) {
  Tracker tracker(options, seq.camera());
  std::vector<FrameResult> out;
  RgbdFrame frame;
  while (seq.Next(&frame).status == ReadStatus::kOk) out.push_back(tracker.Track(frame));
  return out;
}

EvaluationResult Evaluate(const SyntheticSequence& seq, const std::vector<FrameResult>& results) {
  Trajectory est;
  for (const auto& r : results) {
    if (r.HasPose()) est.push_back({r.timestamp_s, r.T_origin_cam});
  }
  return EvaluateTrajectory(seq.GroundTruth(), SingleOrigin(est), EvalOptions{});
}

// Frames 30-37 (0.27 s) and 60-79 (0.67 s) are black without depth; tracker.loss.max_predicted_s
// is 0.5 s, so the first gap is bridged by prediction and the second is a loss of tracking.
TEST(TrackerLossOfTracking, TrackingPredictedLostThenNewOrigin) {
  SyntheticOptions o;
  o.frames = 110;
  o.black_frames = {"30-37", "60-79"};
  o.black_frames_zero_depth = true;
  SyntheticSequence seq(o);
  TrackerOptions options = LoadPipelineConfig("full").tracker;
  ASSERT_DOUBLE_EQ(options.loss.max_predicted_s, 0.5);
  const std::vector<FrameResult> r = TrackAll(seq, options);
  ASSERT_EQ(r.size(), 110u);

  EXPECT_TRUE(r[0].new_origin);
  EXPECT_EQ(r[0].origin_id, 0);
  for (int i = 1; i < 30; ++i) EXPECT_EQ(r[i].state, TrackingState::kTracking) << i;
  for (int i = 30; i <= 37; ++i) {
    EXPECT_EQ(r[i].state, TrackingState::kPredicted) << i;
    EXPECT_EQ(r[i].origin_id, 0) << i;  // predicted frames keep a pose in their origin
    EXPECT_FALSE(r[i].loss_event) << i;
  }
  for (int i = 38; i < 60; ++i) {
    EXPECT_EQ(r[i].state, TrackingState::kTracking) << i;
    EXPECT_EQ(r[i].origin_id, 0) << i;
  }
  // The second gap: predicted until 0.5 s have passed since the last visual pose (frame 59), then lost.
  int loss_frame = -1;
  for (int i = 60; i < 80; ++i) {
    if (r[i].loss_event) {
      EXPECT_EQ(loss_frame, -1) << "second loss event at " << i;
      loss_frame = i;
    }
    const double since_visual = r[i].timestamp_s - r[59].timestamp_s;
    if (since_visual <= 0.5 + 1e-6) {  // the tracker predicts up to and including 0.5 s
      EXPECT_EQ(r[i].state, TrackingState::kPredicted) << i;
    } else {
      EXPECT_EQ(r[i].state, TrackingState::kLost) << i;
      EXPECT_FALSE(r[i].HasPose()) << i << ": a lost frame must not get a (flying) pose";
    }
  }
  EXPECT_EQ(loss_frame, 75);  // frame 75: 16 frames = 0.533 s after frame 59 (frame 74: exactly 0.5 s)
  // Re-anchored at the first frame with content, with a new id, at the identity.
  EXPECT_TRUE(r[80].new_origin);
  EXPECT_EQ(r[80].origin_id, 1);
  EXPECT_TRUE(r[80].T_origin_cam.isApprox(Isometry3::Identity()));
  for (int i = 81; i < 110; ++i) {
    EXPECT_EQ(r[i].state, TrackingState::kTracking) << i;
    EXPECT_EQ(r[i].origin_id, 1) << i;
  }
}

struct FullCase {
  const char* name;
  bool lines;
  double max_rpe_m, max_rot_deg;
};

class TrackerFull : public ::testing::TestWithParam<FullCase> {};

// Bounds: measured 0.0021 / 0.0018 m/s and 0.038 / 0.033 deg (with / without lines) on this
// sequence; the bounds leave 3x margin.
TEST_P(TrackerFull, RecoversTheRenderedTrajectory) {
  const FullCase c = GetParam();
  SyntheticOptions o;
  o.frames = 150;
  SyntheticSequence seq(o);
  TrackerOptions options = LoadPipelineConfig("full").tracker;
  if (!c.lines) {
    options.features.line_detectors.clear();
    options.scoring.fef2.use_line_clusters = false;
  }
  const std::vector<FrameResult> r = TrackAll(seq, options);
  int line_corr = 0, tracked = 0;
  for (const auto& f : r) {
    line_corr += f.num_line_correspondences;
    tracked += f.state == TrackingState::kTracking ? 1 : 0;
  }
  EXPECT_EQ(tracked, 150);
  if (c.lines) {
    EXPECT_GT(line_corr, 150 * 10) << "CME should get line correspondences on most frames";
  } else {
    EXPECT_EQ(line_corr, 0);
  }
  const EvaluationResult e = Evaluate(seq, r);
  std::printf("full %s lines: RPE(1 s) %.4f m/s, %.3f deg; ATE %.4f m; %d line correspondences\n",
              c.lines ? "with" : "without", e.rpe.trans_m.rmse, e.rpe.rot_deg.rmse, e.ate_m.rmse, line_corr);
  EXPECT_LT(e.rpe.trans_m.rmse, c.max_rpe_m);
  EXPECT_LT(e.rpe.rot_deg.rmse, c.max_rot_deg);
}

INSTANTIATE_TEST_SUITE_P(Lines, TrackerFull,
                         ::testing::Values(FullCase{"with_lines", true, 0.0065, 0.12},
                                           FullCase{"without_lines", false, 0.0065, 0.12}),
                         [](const auto& info) { return std::string(info.param.name); });

// Hard conditions at twice the hand-held speed: motion blur (30 ms exposure), an exposure jump
// (gain 2.2 for 3 frames) and two black frames: `full` keeps a pose on every frame in one origin.
TEST(TrackerFullRobustness, BlurExposureJumpsAndBlackFramesWithoutLoss) {
  SyntheticOptions o;
  o.frames = 90;
  o.trajectory.speed_scale = 2.0;
  o.motion_blur.enabled = true;
  o.motion_blur.exposure_s = 0.03;
  o.motion_blur.samples = 5;
  o.exposure_jumps.frames = {"30-32"};
  o.exposure_jumps.gain = 2.2;
  o.black_frames = {"60-61"};
  SyntheticSequence seq(o);
  const std::vector<FrameResult> r = TrackAll(seq, LoadPipelineConfig("full").tracker);
  int with_pose = 0, losses = 0;
  for (const auto& f : r) {
    with_pose += f.HasPose() ? 1 : 0;
    losses += f.loss_event ? 1 : 0;
    EXPECT_EQ(f.origin_id, 0) << f.frame_index;
  }
  EXPECT_EQ(with_pose, 90);
  EXPECT_EQ(losses, 0);
  EXPECT_EQ(r[60].state, TrackingState::kPredicted);
  EXPECT_EQ(r[62].state, TrackingState::kTracking);
  const EvaluationResult e = Evaluate(seq, r);
  std::printf("full, blur + exposure jump + black frames: RPE(1 s) %.4f m/s, ATE %.4f m\n", e.rpe.trans_m.rmse,
              e.ate_m.rmse);
  EXPECT_LT(e.rpe.trans_m.rmse, 0.016);  // measured 0.0053
}

TEST(TrackerWarmUp, ChangesNoResult) {
  SyntheticOptions o;
  o.frames = 25;
  SyntheticSequence a(o), b(o);
  const TrackerOptions options = LoadPipelineConfig("full").tracker;
  const std::vector<FrameResult> cold = TrackAll(a, options);
  Tracker warm(options, b.camera());
  warm.WarmUp();
  RgbdFrame frame;
  for (const FrameResult& c : cold) {
    ASSERT_EQ(b.Next(&frame).status, ReadStatus::kOk);
    const FrameResult w = warm.Track(frame);
    EXPECT_EQ(w.num_features, c.num_features);
    EXPECT_EQ(w.num_inliers, c.num_inliers);
    EXPECT_TRUE(w.T_origin_cam.matrix() == c.T_origin_cam.matrix()) << "frame " << c.frame_index;
  }
}

}  // namespace
}  // namespace mmvo
