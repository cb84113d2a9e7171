// A long rendered sequence: 1,500 frames (50 s) of the hand-held trajectory, about 2.7 times around
// the room, past its start twice. The same frames (rendered once) go to `full` and `full_map`;
// the local map must at least halve full's drift (ATE against the exact ground truth).
#include <gtest/gtest.h>

#include <cstdio>

#include "mmvo/eval/evaluate.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

TEST(MapLongSequence, FullMapAtLeastHalvesTheDriftOfFull) {
  SyntheticOptions o;
  o.frames = 1500;
  SyntheticSequence seq(o);
  Tracker full(LoadPipelineConfig("full").tracker, seq.camera());
  Tracker map(LoadPipelineConfig("full_map").tracker, seq.camera());
  Trajectory est_full, est_map;
  int lost = 0;
  RgbdFrame frame;
  while (seq.Next(&frame).status == ReadStatus::kOk) {
    const FrameResult a = full.Track(frame);
    const FrameResult b = map.Track(frame);
    if (a.HasPose()) est_full.push_back({a.timestamp_s, a.T_origin_cam});
    if (b.HasPose()) est_map.push_back({b.timestamp_s, b.T_origin_cam});
    lost += (a.loss_event ? 1 : 0) + (b.loss_event ? 1 : 0);
  }
  EXPECT_EQ(lost, 0);
  ASSERT_EQ(est_full.size(), 1500u);
  ASSERT_EQ(est_map.size(), 1500u);
  const EvaluationResult e_full = EvaluateTrajectory(seq.GroundTruth(), SingleOrigin(est_full), EvalOptions{});
  const EvaluationResult e_map = EvaluateTrajectory(seq.GroundTruth(), SingleOrigin(est_map), EvalOptions{});
  std::printf("1500 frames: full ATE %.4f m, RPE(1 s) %.4f m/s; full_map ATE %.4f m, RPE(1 s) %.4f m/s (%.2fx)\n",
              e_full.ate_m.rmse, e_full.rpe.trans_m.rmse, e_map.ate_m.rmse, e_map.rpe.trans_m.rmse,
              e_map.ate_m.rmse / e_full.ate_m.rmse);
  EXPECT_LE(e_map.ate_m.rmse, 0.5 * e_full.ate_m.rmse);
}

}  // namespace
}  // namespace mmvo
