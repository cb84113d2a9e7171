// Regression on the real TUM clips in ../shared/data (label `dataset`): the default configuration
// (what mmvo_replay runs: full_map), `full` (the thesis system) and the `orb` baseline must track every associated
// frame, and their error must stay within 15 % of what they measure today (RPE over 1 s and ATE, evo convention, as in
// docs/BENCHMARKS.md). A bound moves only in the commit that re-measures it.
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/camera_selection.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

struct Case {
  const char* config;
  const char* folder;
  double max_rpe_rmse_m;  // Δ = 1 s, m/s
  double max_ate_rmse_m;
};

void RunCase(const Case& c) {
  const std::string data = test::SharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data not found";
  const std::string dir = data + "/" + c.folder;
  const PipelineConfig config = LoadPipelineConfig(c.config);
  const PinholeCamera camera = LoadCamera(ResolveCameraFile(dir, "", nullptr));
  auto reader = OpenSequence(dir, config.dataset, camera.depth_scale());
  Tracker tracker(config.tracker, camera);
  ReplayOptions options;
  options.trajectory_path = test::MakeTempDir("real-replay") + "/traj.txt";
  options.progress = false;
  const ReplaySummary s = RunReplay(*reader, tracker, options);
  EXPECT_EQ(s.frames, reader->NumFrames());
  EXPECT_EQ(s.tracked_frames, s.frames) << "every associated frame must get a visual pose";
  EXPECT_EQ(s.lost_events, 0);

  EvalOptions eval;
  const EvaluationResult r = EvaluateFiles({dir + "/groundtruth.txt", options.trajectory_path, dir}, eval);
  EXPECT_LT(r.rpe.trans_m.rmse, c.max_rpe_rmse_m);
  EXPECT_LT(r.ate_m.rmse, c.max_ate_rmse_m);
  ASSERT_TRUE(r.completeness.has_value());
  std::printf("%s on %s: RPE(1 s) rmse %.5f m/s, ATE rmse %.5f m, completeness %.3f, %.1f ms/frame\n", c.config,
              c.folder, r.rpe.trans_m.rmse, r.ate_m.rmse, r.completeness->ratio, s.timings.Summary("total").mean_ms);
}

// Measured with this commit's build (bounds 1.15 x, rounded up): the default (full_map) 0.01371 /
// 0.00721 m/s / m (xyz RPE / ATE), 0.01453 / 0.00954 (rpy); full 0.01330 / 0.00994 (xyz), 0.02439 /
// 0.02129 (rpy), both with the rolling-shutter compensation (before it: full_map 0.01701 / 0.01030
// and 0.02942 / 0.01820, full 0.01664 / 0.01538 and 0.03317 / 0.03034); orb 0.02057 / 0.02109 (xyz),
// 0.06708 / 0.08620 (rpy).
TEST(RealDataReplay, DefaultTracksFr1Xyz) { RunCase({kDefaultConfigName, "tum_fr1_xyz_head", 0.0158, 0.0083}); }
TEST(RealDataReplay, DefaultTracksFr1Rpy) { RunCase({kDefaultConfigName, "tum_fr1_rpy_head", 0.0168, 0.0110}); }
TEST(RealDataReplay, FullTracksFr1Xyz) { RunCase({"full", "tum_fr1_xyz_head", 0.0153, 0.0115}); }
TEST(RealDataReplay, FullTracksFr1Rpy) { RunCase({"full", "tum_fr1_rpy_head", 0.0281, 0.0245}); }
TEST(RealDataReplay, OrbTracksFr1Xyz) { RunCase({"orb", "tum_fr1_xyz_head", 0.0237, 0.0242}); }
TEST(RealDataReplay, OrbTracksFr1Rpy) { RunCase({"orb", "tum_fr1_rpy_head", 0.0772, 0.0992}); }

}  // namespace
}  // namespace mmvo
