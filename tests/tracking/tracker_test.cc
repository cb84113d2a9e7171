// The tracker end to end on rendered sequences: the loss-of-tracking state machine (tracking ->
// predicted -> lost -> new origin), and the `full` configuration's accuracy with and without lines,
// against the renderer's exact ground truth.
#include "mmvo/tracking/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "common/test_support.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

std::vector<FrameResult> TrackAll(SequenceReader& seq, const PinholeCamera& camera, const TrackerOptions& options) {
  Tracker tracker(options, camera);
  std::vector<FrameResult> out;
  RgbdFrame frame;
  while (seq.Next(&frame).status == ReadStatus::kOk) out.push_back(tracker.Track(frame));
  return out;
}

std::vector<FrameResult> TrackAll(SyntheticSequence& seq, const TrackerOptions& options) {
  return TrackAll(seq, seq.camera(), options);
}

// The rendered scene of `o`, rendered once for all tests of this binary that track it.
std::vector<FrameResult> TrackRendered(const SyntheticOptions& o, const TrackerOptions& options) {
  test::RenderedScene scene = test::RenderOnce(o);
  return TrackAll(scene.sequence, scene.camera, options);
}

EvaluationResult Evaluate(const SequenceReader& seq, const std::vector<FrameResult>& results) {
  Trajectory est;
  for (const auto& r : results) {
    if (r.HasPose()) est.push_back({r.timestamp_s, r.T_origin_cam});
  }
  return EvaluateTrajectory(seq.GroundTruth(), SingleOrigin(est), EvalOptions{});
}

// Frames 30-37 (0.27 s) and 60-79 (0.67 s) are black without depth; tracker.loss.max_predicted_s
// is 0.5 s, so the first gap is bridged by prediction and the second is a loss of tracking.
// Without relocalisation (tracker.reloc, relocalisation_test.cc) the loss starts a new origin.
TEST(TrackerLossOfTracking, TrackingPredictedLostThenNewOrigin) {
  SyntheticOptions o;
  o.frames = 110;
  o.black_frames = {"30-37", "60-79"};
  o.black_frames_zero_depth = true;
  SyntheticSequence seq(o);
  TrackerOptions options = LoadPipelineConfig("full").tracker;
  options.reloc.enabled = false;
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

// A loss where the frame that is lost can anchor at once: after frame 30 the camera sees another
// room (another seed's textures), nothing matches, and 0.5 s on the frame that declares the loss —
// which has depth enough — anchors the new origin. Its keyframe must sit at the new origin's
// identity, like its output pose, so that the frames after it move from there.
TEST(TrackerLossOfTracking, AnOriginAnchoredAtTheLossFrameStartsAtItsIdentity) {
  SyntheticOptions first, second;
  first.frames = 30;
  second.frames = 80;
  second.seed = 7;
  SyntheticSequence a(first), b(second);
  std::vector<RgbdFrame> frames;
  RgbdFrame frame;
  // Deep copies: a reader may reuse its images' buffers.
  const auto keep = [&](const RgbdFrame& f) {
    RgbdFrame c = f;
    c.color = f.color.clone();
    c.depth_raw = f.depth_raw.clone();
    frames.push_back(c);
  };
  while (a.Next(&frame).status == ReadStatus::kOk) keep(frame);
  while (b.Next(&frame).status == ReadStatus::kOk) keep(frame);
  ASSERT_EQ(frames.size(), 110u);
  TrackerOptions options = LoadPipelineConfig("orb").tracker;  // PnP alone: no line carries a frame across
  options.reloc.max_wait_s = 0.0;  // the loss frame, not relocalised (nothing of this room is known), anchors
  Tracker tracker(options, a.camera());
  std::vector<FrameResult> r;
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].index = static_cast<int>(i);
    frames[i].timestamp_s = frames[0].timestamp_s + i / 30.0;
    r.push_back(tracker.Track(frames[i]));
  }
  int anchor = -1;
  for (size_t i = 30; i < r.size() && anchor < 0; ++i) {
    if (r[i].new_origin) anchor = static_cast<int>(i);
  }
  ASSERT_GE(anchor, 0) << "no new origin after the change of room";
  EXPECT_TRUE(r[anchor].loss_event) << "anchored at the frame that lost tracking";
  EXPECT_TRUE(r[anchor].T_origin_cam.isApprox(Isometry3::Identity()));
  const Trajectory& truth = b.GroundTruth();  // frame i >= 30 is b's frame i - 30
  // The orb configuration drifts a few cm over the 2 s after the anchor (measured 0.043 m); a keyframe
  // left at the old origin's predicted pose put every later frame ~0.67 m off.
  int checked = 0;
  double worst_m = 0.0;
  for (int i = anchor + 1; i < static_cast<int>(r.size()); ++i) {
    if (r[i].state != TrackingState::kTracking || r[i].origin_id != r[anchor].origin_id) continue;
    const Isometry3 T_true = truth[anchor - 30].T_world_cam.inverse() * truth[i - 30].T_world_cam;
    worst_m = std::max(worst_m, (r[i].T_origin_cam.translation() - T_true.translation()).norm());
    ++checked;
  }
  std::printf("after the anchor: %d tracked frames, worst position error %.4f m\n", checked, worst_m);
  EXPECT_GE(checked, 50);
  EXPECT_LT(worst_m, 0.1);
}

struct FullCase {
  const char* name;
  bool lines;
  double max_rpe_m, max_rot_deg;
};

class TrackerFull : public ::testing::TestWithParam<FullCase> {};

// Bounds 1.15 x what this build measures on this sequence: 0.00214 / 0.00184 m/s and 0.0378 /
// 0.0326 deg (with / without lines). That lines do not lower the rendered scene's RPE is measured,
// not wanted: on the real clips they do (tests/pipeline/real_data_replay_test.cc).
TEST_P(TrackerFull, RecoversTheRenderedTrajectory) {
  const FullCase c = GetParam();
  SyntheticOptions o;
  o.frames = 150;
  TrackerOptions options = LoadPipelineConfig("full").tracker;
  if (!c.lines) {
    options.features.line_detectors.clear();
    options.scoring.fef2.use_line_clusters = false;
  }
  const std::vector<FrameResult> r = TrackRendered(o, options);
  const test::RenderedScene seq = test::RenderOnce(o);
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
  const EvaluationResult e = Evaluate(seq.sequence, r);
  std::printf("full %s lines: RPE(1 s) %.5f m/s, %.4f deg; ATE %.5f m; %d line correspondences\n",
              c.lines ? "with" : "without", e.rpe.trans_m.rmse, e.rpe.rot_deg.rmse, e.ate_m.rmse, line_corr);
  EXPECT_LT(e.rpe.trans_m.rmse, c.max_rpe_m);
  EXPECT_LT(e.rpe.rot_deg.rmse, c.max_rot_deg);
}

INSTANTIATE_TEST_SUITE_P(Lines, TrackerFull,
                         ::testing::Values(FullCase{"with_lines", true, 0.00246, 0.0435},
                                           FullCase{"without_lines", false, 0.00212, 0.0375}),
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

// The thesis system's accuracy rests on CME and on the lines, and the default configuration (full
// plus the local map, whose refinement is CME's) keeps both: on the rendered hand-held sequence
// `full` must beat itself without CME clearly, the default must still gain from CME's frame ->
// keyframe estimate, use line correspondences on almost every frame and stay within 15 % of what it
// measures today. Measured (this build): full 0.00214 m/s, without CME 0.00347; the default
// 0.00218, without CME 0.00243.
TEST(TrackerDefaultConfiguration, CmeAndLinesCarryItsAccuracy) {
  SyntheticOptions o;
  o.frames = 150;
  const auto rpe_with_and_without_cme = [&](const TrackerOptions& options, int* frames_with_lines) {
    const std::vector<FrameResult> with = TrackRendered(o, options);
    TrackerOptions no_cme = options;
    no_cme.cme.enabled = false;
    const std::vector<FrameResult> without = TrackRendered(o, no_cme);
    *frames_with_lines = 0;
    for (const FrameResult& f : with) *frames_with_lines += f.num_line_correspondences >= 10 ? 1 : 0;
    const test::RenderedScene scene = test::RenderOnce(o);
    return std::make_pair(Evaluate(scene.sequence, with).rpe.trans_m.rmse,
                          Evaluate(scene.sequence, without).rpe.trans_m.rmse);
  };
  int full_lines = 0, default_lines = 0;
  const auto [full, full_no_cme] = rpe_with_and_without_cme(LoadPipelineConfig("full").tracker, &full_lines);
  const auto [dflt, dflt_no_cme] =
      rpe_with_and_without_cme(LoadPipelineConfig(kDefaultConfigName).tracker, &default_lines);
  std::printf(
      "full: RPE(1 s) %.5f m/s, without CME %.5f; default (%s): %.5f, without CME %.5f; %d of 150 frames "
      "with >= 10 line correspondences\n",
      full, full_no_cme, kDefaultConfigName, dflt, dflt_no_cme, default_lines);
  EXPECT_LT(full, 0.75 * full_no_cme) << "CME must carry the thesis system's accuracy";
  EXPECT_LT(dflt, 0.95 * dflt_no_cme) << "the default must still gain from CME's frame -> keyframe estimate";
  EXPECT_GE(full_lines, 140);
  EXPECT_GE(default_lines, 140) << "the default configuration must extract, match and use lines";
  EXPECT_LT(full, 0.0025);
  EXPECT_LT(dflt, 0.0026);
}

// The two-stage selector (SPEC §7) chooses its keyframe a posteriori: when the frame it picks is
// an earlier candidate, the tracker must switch to that frame — with the pose it had — and track
// the following frames against it.
TEST(TrackerTwoStage, PastCandidateBecomesTheKeyframe) {
  SyntheticOptions o;
  o.frames = 200;
  o.trajectory.speed_scale = 1.5;
  SyntheticSequence seq(o);
  // `full`: without a local map the chosen frame keeps exactly the pose it was given (with one,
  // bundle adjustment refines it).
  TrackerOptions options = LoadPipelineConfig("full").tracker;
  options.keyframe.selector = "two_stage";
  const std::vector<FrameResult> r = TrackAll(seq, options);
  int past_choices = 0;
  for (size_t i = 0; i + 1 < r.size(); ++i) {
    EXPECT_TRUE(r[i].HasPose()) << i;
    const int kf = r[i].new_keyframe_index;
    if (kf < 0 || kf == r[i].frame_index) continue;
    ++past_choices;
    ASSERT_LT(kf, r[i].frame_index);
    EXPECT_FALSE(r[i].is_keyframe) << "frame " << i << " did not become the keyframe, frame " << kf << " did";
    EXPECT_EQ(r[i].keyframe_index, r[i - 1].keyframe_index) << "frame " << i << " was tracked against the old keyframe";
    // The next frame is tracked against the chosen one, whose pose is the one it was given.
    const FrameResult& next = r[i + 1];
    EXPECT_EQ(next.keyframe_index, kf) << i + 1;
    const Isometry3 composed = r[kf].T_origin_cam * next.T_keyframe_cam;
    EXPECT_TRUE(composed.isApprox(next.T_origin_cam, 1e-9)) << "frame " << i + 1;
  }
  std::printf("two_stage: %d keyframe choices of an earlier candidate\n", past_choices);
  EXPECT_GE(past_choices, 1) << "the sequence must drive the past-candidate branch";
  const EvaluationResult e = Evaluate(seq, r);
  std::printf("two_stage: RPE(1 s) %.4f m/s, ATE %.4f m\n", e.rpe.trans_m.rmse, e.ate_m.rmse);
  EXPECT_LT(e.rpe.trans_m.rmse, 0.026);  // measured 0.0224: two_stage changes keyframes late (1.15 x)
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

// A keyframe's map insertion waits for FinishFrame: calling it after each frame or never (the next
// Track inserts first) gives the same poses; FinishFrame adds the insertion to the frame's map and
// total times and leaves its time to pose alone.
TEST(TrackerFinishFrame, InsertionAfterThePoseChangesNoPose) {
  SyntheticOptions o;
  o.frames = 40;
  SyntheticSequence a(o), b(o);
  const TrackerOptions options = LoadPipelineConfig("full_map").tracker;
  ASSERT_TRUE(options.map.enabled);
  const std::vector<FrameResult> never = TrackAll(a, options);
  Tracker tracker(options, b.camera());
  RgbdFrame frame;
  int keyframes = 0;
  for (const FrameResult& n : never) {
    ASSERT_EQ(b.Next(&frame).status, ReadStatus::kOk);
    FrameResult r = tracker.Track(frame);
    EXPECT_TRUE(r.T_origin_cam.matrix() == n.T_origin_cam.matrix()) << "frame " << n.frame_index;
    EXPECT_EQ(r.num_map_matches, n.num_map_matches) << "frame " << n.frame_index;
    const double pose_ms = r.stage_ms.at("pose"), total_ms = r.stage_ms.at("total");
    EXPECT_EQ(pose_ms, total_ms) << "Track alone: its total is the time to pose";
    const double map_ms = r.stage_ms.count("map") ? r.stage_ms.at("map") : 0.0;
    tracker.FinishFrame(&r);
    EXPECT_EQ(r.stage_ms.at("pose"), pose_ms);
    if (r.new_keyframe_index >= 0) {
      ++keyframes;
      EXPECT_GT(r.stage_ms.at("total"), pose_ms) << "frame " << r.frame_index << ": the insertion's time";
      EXPECT_GT(r.stage_ms.at("map"), map_ms) << "frame " << r.frame_index;
    } else {
      EXPECT_EQ(r.stage_ms.at("total"), total_ms) << "frame " << r.frame_index << ": nothing to insert";
    }
    tracker.FinishFrame(&r);  // a second call has nothing left to do
  }
  EXPECT_GE(keyframes, 2);
  // The last frame's keyframe went in through FinishFrame; the other tracker's waits in FinishMapping.
  tracker.FinishMapping();
  EXPECT_EQ(tracker.KeyframePoses().size(), static_cast<size_t>(keyframes));
}

}  // namespace
}  // namespace mmvo
