// The OpenCV rgbd peer baseline on rendered sequences: accuracy against the exact ground truth for
// both methods (a wrong chaining convention or an inverted Rt fails these bounds), predicted poses
// for frames without usable depth, the replay outputs, and option errors that name the key.
#include "mmvo/baseline/rgbd_odometry.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/test_support.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

struct TrackRun {
  Trajectory estimate;
  std::vector<BaselineResult> results;
  int failures = 0;
};

// Tracks every frame; `drop_depth` empties the depth of that frame (a colour-only frame).
TrackRun TrackAll(SyntheticSequence& seq, const std::string& method, int drop_depth = -1) {
  RgbdBaselineOptions options;
  options.method = method;
  RgbdBaseline baseline(options, seq.camera());
  TrackRun run;
  RgbdFrame frame;
  while (seq.Next(&frame).status == ReadStatus::kOk) {
    if (frame.index == drop_depth) frame.depth_raw = cv::Mat();
    run.results.push_back(baseline.Track(frame));
    run.estimate.push_back({frame.timestamp_s, run.results.back().T_origin_cam});
  }
  run.failures = baseline.failures();
  return run;
}

double PathLength(const Trajectory& t) {
  double length = 0.0;
  for (size_t i = 1; i < t.size(); ++i)
    length += (t[i].T_world_cam.translation() - t[i - 1].T_world_cam.translation()).norm();
  return length;
}

SyntheticOptions Handheld(int frames) {
  SyntheticOptions o;
  o.frames = frames;  // hand-held path at 30 Hz, ~0.45 m/s
  return o;
}

class BaselineMethod : public ::testing::TestWithParam<const char*> {};

TEST_P(BaselineMethod, TracksHandheldSequenceAgainstGroundTruth) {
  const std::string method = GetParam();
  SyntheticSequence seq(Handheld(60));
  const TrackRun run = TrackAll(seq, method);
  ASSERT_EQ(run.estimate.size(), 60u);
  int tracked = 0;
  for (const BaselineResult& r : run.results) tracked += r.state == TrackingState::kTracking ? 1 : 0;
  EXPECT_EQ(run.failures, 0);
  EXPECT_EQ(tracked, 60);
  EXPECT_TRUE(run.results.front().new_origin);
  EXPECT_TRUE(run.results.front().T_origin_cam.isApprox(Isometry3::Identity()));
  for (const char* stage : {"prepare", "odometry", "total"})
    EXPECT_EQ(run.results[5].stage_ms.count(stage), 1u) << stage;

  // Frame 0 -> frame k, in frame 0's coordinates, against the ground truth directly: this is the
  // check on compute()'s Rt direction and the chaining order.
  const Trajectory& gt = seq.GroundTruth();
  for (int k : {20, 59}) {
    const Isometry3 T_0_k_gt = gt.front().T_world_cam.inverse() * gt[k].T_world_cam;
    const Isometry3& T_0_k = run.estimate[k].T_world_cam;
    const double trans_error_m = (T_0_k.translation() - T_0_k_gt.translation()).norm();
    const double rot_error_deg = RotationAngle(T_0_k_gt.inverse() * T_0_k) * 180 / M_PI;
    std::printf("%s: frame 0->%d gt motion %.3f m %.2f deg, error %.4f m %.3f deg\n", method.c_str(), k,
                T_0_k_gt.translation().norm(), RotationAngle(T_0_k_gt) * 180 / M_PI, trans_error_m, rot_error_deg);
    ASSERT_GT(T_0_k_gt.translation().norm(), 0.1);  // the test needs real motion
    EXPECT_LT(trans_error_m, 0.2 * T_0_k_gt.translation().norm()) << "frame " << k;
    EXPECT_LT(rot_error_deg, 1.0) << "frame " << k;
  }

  // Not identity: the estimate moves as far as the ground truth does.
  const double gt_length = PathLength(gt), est_length = PathLength(run.estimate);
  EXPECT_GT(gt_length, 0.5);
  EXPECT_NEAR(est_length, gt_length, 0.15 * gt_length);

  const EvaluationResult e = EvaluateTrajectory(gt, SingleOrigin(run.estimate), EvalOptions{});
  std::printf("%s on synthetic hand-held (60 frames): RPE(1 s) rmse %.4f m/s, rot %.3f deg, ATE rmse %.4f m\n",
              method.c_str(), e.rpe.trans_m.rmse, e.rpe.rot_deg.rmse, e.ate_m.rmse);
  EXPECT_LT(e.rpe.trans_m.rmse, 0.03);
  EXPECT_LT(e.rpe.rot_deg.rmse, 0.8);
  EXPECT_LT(e.ate_m.rmse, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Methods, BaselineMethod, ::testing::Values("rgbd", "icp"));

TEST(RgbdBaseline, FrameWithoutDepthIsPredictedAndTheChainContinues) {
  SyntheticSequence seq(Handheld(30));
  const TrackRun run = TrackAll(seq, "rgbd", /*drop_depth=*/15);
  ASSERT_EQ(run.results.size(), 30u);
  EXPECT_EQ(run.results[15].state, TrackingState::kPredicted);
  EXPECT_FALSE(run.results[15].success);
  EXPECT_EQ(run.results[16].state, TrackingState::kTracking);
  EXPECT_EQ(run.failures, 0);  // no compute was attempted for the colour-only frame
  // Constant velocity bridges frame 15; frame 16 is tracked against frame 14.
  const Trajectory& gt = seq.GroundTruth();
  for (int k : {15, 16, 29}) {
    const Isometry3 T_gt = gt.front().T_world_cam.inverse() * gt[k].T_world_cam;
    EXPECT_LT((run.estimate[k].T_world_cam.translation() - T_gt.translation()).norm(), 0.03) << "frame " << k;
  }
}

TEST(RgbdBaseline, FailedComputeIsCountedAndPredicted) {
  SyntheticOptions o = Handheld(30);
  o.black_frames = {"12"};
  o.black_frames_zero_depth = true;  // no valid depth: OpenCV cannot compute this frame
  SyntheticSequence seq(o);
  const TrackRun run = TrackAll(seq, "rgbd");
  ASSERT_EQ(run.results.size(), 30u);
  EXPECT_EQ(run.failures, 1);
  EXPECT_EQ(run.results[12].state, TrackingState::kPredicted);
  EXPECT_EQ(run.results[13].state, TrackingState::kTracking);  // against frame 11, the last tracked
  const Trajectory& gt = seq.GroundTruth();
  const Isometry3 T_gt = gt.front().T_world_cam.inverse() * gt[29].T_world_cam;
  EXPECT_LT((run.estimate[29].T_world_cam.translation() - T_gt.translation()).norm(), 0.04);
}

TEST(RgbdBaseline, ReplayWritesMmvoReplayOutputs) {
  SyntheticSequence seq(Handheld(20));
  const std::string dir = test::MakeTempDir("baseline-replay");
  RgbdBaselineOptions options;
  options.method = "icp";
  RgbdBaseline baseline(options, seq.camera());
  ReplayOptions replay;
  replay.trajectory_path = dir + "/traj.txt";
  replay.json_path = dir + "/stats.json";
  replay.progress = false;
  replay.config_name = BaselineConfigName(options);
  replay.tool = "mmvo_peer";
  const ReplaySummary s = RunReplay(seq, baseline, replay);
  EXPECT_EQ(s.frames, 20);
  EXPECT_EQ(s.tracked_frames + s.predicted_frames, 20);
  EXPECT_EQ(s.origins, 1);
  EXPECT_EQ(ReadEstimateTrajectory(replay.trajectory_path).poses.size(), 20u);
  const std::string json = test::ReadFile(replay.json_path);
  for (const char* key : {"\"sequence\":", "\"config\":\"opencv_icp\"", "\"frames\":20", "\"sequence_frames\":20",
                          "\"tracked_frames\":", "\"predicted_frames\":", "\"lost_frames\":0", "\"lost_events\":0",
                          "\"origins\":1", "\"keyframes\":0", "\"corrupt_frames\":0",
                          "\"wall_s\":", "\"stages\":", "\"total\":{\"mean_ms\":", "\"prepare\":", "\"odometry\":"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
}

// The peer runs through the replay loop like the tracker: the pipelined mode gives the sequential
// trajectory byte for byte.
TEST(RgbdBaseline, PipelinedReplayEqualsSequential) {
  const std::string dir = test::MakeTempDir("baseline-modes");
  std::string trajectories[2];
  for (int m = 0; m < 2; ++m) {
    SyntheticSequence seq(Handheld(15));
    RgbdBaseline baseline(RgbdBaselineOptions{}, seq.camera());
    ReplayOptions replay;
    replay.trajectory_path = dir + "/traj" + std::to_string(m) + ".txt";
    replay.progress = false;
    replay.tool = "mmvo_peer";
    replay.mode = m == 0 ? ReplayMode::kSequential : ReplayMode::kPipelined;
    EXPECT_EQ(RunReplay(seq, baseline, replay).frames, 15);
    trajectories[m] = test::ReadFile(replay.trajectory_path);
  }
  EXPECT_EQ(trajectories[0].rfind("# mmvo_peer ", 0), 0u) << trajectories[0].substr(0, 80);
  EXPECT_EQ(trajectories[0], trajectories[1]);
}

TEST(RgbdBaselineOptions, ErrorsNameTheKey) {
  RgbdBaselineOptions o;
  o.method = "foo";
  try {
    o.Validate();
    FAIL() << "method foo accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("baseline.method"), std::string::npos) << e.what();
  }
  o = RgbdBaselineOptions{};
  o.min_depth_m = 7.0;
  try {
    o.Validate();
    FAIL() << "min_depth_m > max_depth_m accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_depth_m"), std::string::npos) << e.what();
  }
  o = RgbdBaselineOptions{};
  try {
    ApplyYamlText("baseline:\n  iterations: 0\n", "peer.yaml", VisitOf(&o), "baseline");
    FAIL() << "iterations 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("peer.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("iterations"), std::string::npos) << e.what();
  }
  o = RgbdBaselineOptions{};
  o.method = "foo";
  EXPECT_THROW(RgbdBaseline(o, SyntheticCamera()), ConfigError);
}

TEST(RgbdBaseline, RejectsFramesOfTheWrongSize) {
  RgbdBaseline baseline(RgbdBaselineOptions{}, SyntheticCamera());
  RgbdFrame frame;
  frame.index = 3;
  frame.color = cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0));
  try {
    baseline.Track(frame);
    FAIL() << "a 320x240 frame was accepted for a 640x480 camera";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
