// End-to-end on rendered sequences: the `orb` configuration through RunReplay, evaluated against
// the exact ground truth; loss of tracking over a black-out; the replay's outputs and its handling of
// corrupt frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/dataset.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/camera_selection.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

std::string ReadAll(const std::string& path) { return test::ReadFile(path); }

struct ReplayRun {
  ReplaySummary summary;
  std::string trajectory;
  std::string json;
  std::string gt;
  std::string frames;  // the per-frame report
  std::string links;   // the origin links ("" unless asked for)
};

// `imu`: whether the tracker uses the sequence's IMU (tracker.imu.enabled); `adjust` changes the
// configuration's tracker options; `links`: also write the origin links.
ReplayRun Replay(SequenceReader& reader, const PinholeCamera& camera, const std::string& config, const std::string& tag,
                 bool imu = true, const std::function<void(TrackerOptions*)>& adjust = {}, bool links = false) {
  const std::string dir = test::MakeTempDir(tag);
  ReplayRun run;
  run.trajectory = dir + "/traj.txt";
  run.json = dir + "/stats.json";
  run.gt = dir + "/gt.txt";
  WriteTumTrajectory(run.gt, reader.GroundTruth());
  TrackerOptions tracker_options = LoadPipelineConfig(config).tracker;
  tracker_options.imu.enabled = imu;
  if (adjust) adjust(&tracker_options);
  Tracker tracker(tracker_options, camera);
  ReplayOptions options;
  options.trajectory_path = run.trajectory;
  run.frames = dir + "/frames.csv";
  options.frames_path = run.frames;
  if (links) {
    run.links = dir + "/links.txt";
    options.links_path = run.links;
  }
  options.json_path = run.json;
  options.progress = false;
  options.config_name = config;
  run.summary = RunReplay(reader, tracker, options);
  return run;
}

TEST(ReplaySynthetic, OrbTracksHandheldSequence) {
  SyntheticOptions o;
  o.frames = 150;
  SyntheticSequence seq(o);
  const ReplayRun run = Replay(seq, seq.camera(), "orb", "replay-handheld");
  EXPECT_EQ(run.summary.frames, 150);
  EXPECT_EQ(run.summary.tracked_frames, 150);
  EXPECT_EQ(run.summary.lost_events, 0);
  const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
  std::printf("orb on synthetic hand-held: RPE(1 s) rmse %.4f m/s, rot %.3f deg, ATE rmse %.4f m\n", r.rpe.trans_m.rmse,
              r.rpe.rot_deg.rmse, r.ate_m.rmse);
  // Bounds 1.15 x what this build measures: RPE 0.0182 m/s, 0.315 deg; ATE 0.0143 m.
  EXPECT_LT(r.rpe.trans_m.rmse, 0.0210);
  EXPECT_LT(r.rpe.rot_deg.rmse, 0.37);
  EXPECT_LT(r.ate_m.rmse, 0.0165);

  // Outputs: origin marker, every frame, the JSON keys users rely on.
  const std::string traj = ReadAll(run.trajectory);
  EXPECT_NE(traj.find("# origin 0\n"), std::string::npos);
  EXPECT_EQ(ReadTumTrajectory(run.trajectory).size(), 150u);
  const std::string json = ReadAll(run.json);
  for (const char* key : {"\"frames\":150", "\"tracked_frames\":150", "\"lost_events\":0",
                          "\"stages\":", "\"total\":{\"mean_ms\":", "\"extraction\":", "\"p95_ms\":", "\"max_ms\":"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
}

// The benchmark's robustness sequence (`synthetic_robust` in scripts/benchmark.sh): the hand-held
// path 1.5x faster, 30 ms exposure blur, a x2 exposure jump for 4 frames every 50, black frames
// 120-122 and 240. Each configuration must keep one origin and a pose on every frame, within 1.15 x
// the RPE and ATE it measures with this build.
SyntheticOptions RobustnessSequence() {
  SyntheticOptions o;
  o.frames = 300;
  o.seed = 2;
  o.trajectory.speed_scale = 1.5;
  o.motion_blur.enabled = true;
  o.motion_blur.exposure_s = 0.03;
  o.motion_blur.samples = 5;
  o.exposure_jumps.period_frames = 50;
  o.exposure_jumps.duration_frames = 4;
  o.exposure_jumps.gain = 2.0;
  o.black_frames = {"120-122", "240"};
  return o;
}

struct RobustCase {
  const char* config;
  double max_rpe_m, max_ate_m;
};

void RunRobustnessSequence(const RobustCase& c) {
  // Rendered once for both configurations (5 sub-frame renders a frame: most of this test's time).
  test::RenderedScene scene = test::RenderOnce(RobustnessSequence());
  const ReplayRun run = Replay(scene.sequence, scene.camera, c.config, "replay-robust");
  EXPECT_EQ(run.summary.frames, 300);
  EXPECT_EQ(run.summary.lost_events, 0);
  EXPECT_EQ(run.summary.origins, 1);
  EXPECT_EQ(run.summary.tracked_frames + run.summary.predicted_frames, 300);
  const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
  std::printf("%s on the robustness sequence: RPE(1 s) rmse %.5f m/s, ATE rmse %.5f m\n", c.config, r.rpe.trans_m.rmse,
              r.ate_m.rmse);
  EXPECT_LT(r.rpe.trans_m.rmse, c.max_rpe_m);
  EXPECT_LT(r.ate_m.rmse, c.max_ate_m);
}

// The default (full_map): measured 0.00812 m/s, 0.00710 m; full (the thesis system): 0.00617 m/s,
// 0.00828 m. Bounds 1.15 x.
TEST(ReplaySynthetic, DefaultOnTheRobustnessSequence) { RunRobustnessSequence({kDefaultConfigName, 0.0094, 0.0082}); }
TEST(ReplaySynthetic, FullOnTheRobustnessSequence) { RunRobustnessSequence({"full", 0.0071, 0.0096}); }

TEST(ReplaySynthetic, BlackOutWithoutImuIsLostThenRelocalisesInItsOrigin) {
  SyntheticOptions o;
  o.frames = 110;
  o.black_frames = {"40-64"};  // 25 frames = 0.83 s > tracker.loss.max_predicted_s (0.5 s)
  o.black_frames_zero_depth = true;
  SyntheticSequence seq(o);
  const ReplayRun run = Replay(seq, seq.camera(), "orb", "replay-blackout", /*imu=*/false);
  EXPECT_EQ(run.summary.lost_events, 1);
  EXPECT_EQ(run.summary.origins, 1) << "relocalised in origin 0 (tracker.reloc)";
  EXPECT_EQ(run.summary.relocalisations, 1);
  EXPECT_GE(run.summary.reloc_attempts, run.summary.lost_frames);  // every lost frame tried
  EXPECT_GT(run.summary.predicted_frames, 0);
  EXPECT_GT(run.summary.lost_frames, 0);
  const std::string traj = ReadAll(run.trajectory);
  EXPECT_EQ(traj.find("# origin 1\n"), std::string::npos);
  EXPECT_NE(traj.find("# lost "), std::string::npos);
  const std::string frames = ReadAll(run.frames);
  EXPECT_NE(frames.find(",succeeded,"), std::string::npos) << "the frames report's reloc column";
  const std::string stats = ReadAll(run.json);
  EXPECT_NE(stats.find("\"reloc\":{\"attempts\":"), std::string::npos) << stats;
  // The frames after the black-out are tracked in the same origin.
  const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
  ASSERT_EQ(r.origins.size(), 1u);
  EXPECT_GE(r.origins[0].poses, 110 - 25);
  EXPECT_LT(r.origins[0].ate_m.rmse, 0.06);
}

// The same black-out with reloc.max_wait_s shorter than it: origin 1 starts after it, at the place
// origin 0 saw before it, and its first keyframe links it to origin 0 (the links file, the summary).
TEST(ReplaySynthetic, ANewOriginAfterABlackOutIsLinkedToTheOldOne) {
  SyntheticOptions o;
  o.frames = 110;
  o.black_frames = {"40-64"};
  o.black_frames_zero_depth = true;
  SyntheticSequence seq(o);
  const auto short_wait = [](TrackerOptions* t) { t->reloc.max_wait_s = 0.1; };
  const ReplayRun run = Replay(seq, seq.camera(), "orb", "replay-link", /*imu=*/false, short_wait, /*links=*/true);
  EXPECT_EQ(run.summary.origins, 2);
  ASSERT_EQ(run.summary.links.size(), 1u);
  const OriginLink& l = run.summary.links[0];
  EXPECT_EQ(l.from_origin, 1);
  EXPECT_EQ(l.to_origin, 0);
  EXPECT_EQ(l.frame_index, 65) << "origin 1's first frame";
  // Ground truth: origin 1's identity is frame 65's camera, origin 0's frame 0's.
  const Isometry3 truth = seq.GroundTruth()[0].T_world_cam.inverse() * seq.GroundTruth()[65].T_world_cam;
  EXPECT_LT((truth.translation() - l.T_to_from.translation()).norm(), 0.03);
  std::istringstream in(ReadAll(run.links));
  std::string line;
  int comments = 0, rows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      ++comments;
      continue;
    }
    std::istringstream f(line);
    double v;
    int n = 0;
    while (f >> v) ++n;
    EXPECT_EQ(n, 1 + 2 + 7 + 21) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 1);
  EXPECT_EQ(comments, 3);
  const std::string stats = ReadAll(run.json);
  EXPECT_NE(stats.find("\"links\":[{\"from_origin\":1,\"to_origin\":0,\"frame\":65,"), std::string::npos) << stats;
}

// The same kind of black-out, 1 s long (colour and depth), with the sequence's IMU and the default
// configuration: the IMU predicts every black frame, vision resumes against the old keyframe, one
// origin and one trajectory within the issue's 0.01 m ATE. Measured with this build: ATE rmse
// 0.0016 m, max 0.0051 m.
TEST(ReplaySynthetic, ImuBridgesABlackOutInOneOrigin) {
  SyntheticOptions o;
  o.frames = 180;
  o.black_frames = {"120-149"};  // 30 frames = 1 s, 4 s in: the IMU's gravity and biases have settled
  o.black_frames_zero_depth = true;
  SyntheticSequence seq(o);
  const ReplayRun run = Replay(seq, seq.camera(), kDefaultConfigName, "replay-blackout-imu");
  EXPECT_EQ(run.summary.lost_events, 0);
  EXPECT_EQ(run.summary.origins, 1);
  EXPECT_EQ(run.summary.lost_frames, 0);
  EXPECT_EQ(run.summary.predicted_frames, 30);
  EXPECT_EQ(run.summary.imu.predicted_frames, 30);
  EXPECT_TRUE(run.summary.imu.gravity_known);
  const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
  ASSERT_EQ(r.origins.size(), 1u);
  EXPECT_EQ(ReadTumTrajectory(run.trajectory).size(), 180u);  // a pose for every frame
  std::printf("full_map + IMU over a 1 s black-out: ATE rmse %.4f m, max %.4f m\n", r.ate_m.rmse, r.ate_m.max);
  EXPECT_LT(r.ate_m.rmse, 0.01);
  EXPECT_LT(r.ate_m.max, 0.02);
  const std::string json = ReadAll(run.json);
  for (const char* key : {"\"imu\":{\"used\":true", "\"predicted_frames\":30", "\"gravity_in_origin\":["}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
}

// Yaw bursts of 360 deg/s peak (72 deg in 0.4 s, and back) with the blur of a 10 ms exposure and
// D435i-like IMU noise: the IMU's rotation (CME prior, window BA terms) must cut the RPE to at most
// 0.7x the vision-only one. Measured with this build: 0.0069 against 0.0135 m/s (0.51x).
TEST(ReplaySynthetic, ImuMakesFastRotationsHarmless) {
  SyntheticOptions o;
  o.frames = 150;
  o.trajectory.rotation_bursts.period_s = 1.5;
  o.trajectory.rotation_bursts.first_s = 2.0;
  o.trajectory.rotation_bursts.duration_s = 0.4;
  o.trajectory.rotation_bursts.peak_deg_s = 360.0;
  o.motion_blur.enabled = true;
  o.motion_blur.exposure_s = 0.01;
  o.motion_blur.samples = 3;
  o.imu.gyro_noise_density = 2.4e-4;
  o.imu.accel_noise_density = 1.9e-3;
  o.imu.gyro_random_walk = 2.7e-5;
  o.imu.accel_random_walk = 4.3e-4;
  SyntheticSequence seq(o);
  double rpe[2] = {0.0, 0.0};
  for (const bool imu : {true, false}) {
    seq.Rewind();
    const ReplayRun run = Replay(seq, seq.camera(), kDefaultConfigName, imu ? "replay-fast-imu" : "replay-fast", imu);
    EXPECT_EQ(ReadTumTrajectory(run.trajectory).size(), 150u) << "imu " << imu;
    EXPECT_EQ(run.summary.origins, 1) << "imu " << imu;
    const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
    rpe[imu ? 0 : 1] = r.rpe.trans_m.rmse;
  }
  std::printf("fast rotations: RPE(1 s) rmse %.4f m/s with the IMU, %.4f without (%.2fx)\n", rpe[0], rpe[1],
              rpe[0] / rpe[1]);
  EXPECT_LT(rpe[0], 0.7 * rpe[1]);
}

TEST(ReplaySynthetic, IndoorMcdLayoutWithItsOwnCalibration) {
  const std::string dir = test::MakeTempDir("replay-indoormcd") + "/mcd_synthetic_s1r00";
  SyntheticOptions o;
  ApplyLayoutDefaults("indoormcd", &o);  // 15 Hz, depth in millimetres
  o.frames = 45;
  o.trajectory.type = "planar";
  SyntheticSequence seq(o);
  WriteIndoorMcd(seq, dir);
  const PipelineConfig config = LoadPipelineConfig("orb");
  auto probe = OpenSequence(dir, config.dataset, 1.0);
  const std::string camera_file = ResolveCameraFile(dir, "", probe.get());
  EXPECT_NE(camera_file.find("front/camera.yaml"), std::string::npos) << camera_file;
  const PinholeCamera camera = LoadCamera(camera_file);
  EXPECT_EQ(camera.depth_scale(), 1000.0);
  auto reader = OpenSequence(dir, config.dataset, camera.depth_scale());
  EXPECT_EQ(reader->NumFrames(), 45);
  const ReplayRun run = Replay(*reader, camera, "orb", "replay-indoormcd-out");
  EXPECT_EQ(run.summary.tracked_frames, 45);
  const EvaluationResult r = EvaluateFiles({run.gt, run.trajectory, ""}, EvalOptions{});
  EXPECT_LT(r.ate_m.rmse, 0.05);
}

class CorruptFrameTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::MakeTempDir("replay-corrupt") + "/seq";
    SyntheticOptions o;
    o.frames = 40;
    SyntheticSequence seq(o);
    WriteTumRgbd(seq, dir_);
    // Cut frame 20's colour PNG in half.
    std::vector<std::string> rgb;
    for (const auto& e : std::filesystem::directory_iterator(dir_ + "/rgb")) rgb.push_back(e.path().string());
    std::sort(rgb.begin(), rgb.end());
    const auto size = std::filesystem::file_size(rgb[20]);
    std::filesystem::resize_file(rgb[20], size / 2);
    corrupt_ = std::filesystem::path(rgb[20]).filename().string();
  }
  std::string dir_, corrupt_;
};

TEST_F(CorruptFrameTest, SkipReportsAndGoesOn) {
  DatasetOptions ds;
  auto reader = OpenSequence(dir_, ds, 5000.0);
  const ReplayRun run = Replay(*reader, SyntheticCamera(), "orb", "replay-skip");
  EXPECT_EQ(run.summary.corrupt_frames, 1);
  EXPECT_EQ(run.summary.frames, 39);
  EXPECT_EQ(run.summary.tracked_frames, 39);
  const std::string traj = ReadAll(run.trajectory);
  EXPECT_NE(traj.find("# corrupt frame 20: "), std::string::npos);
  EXPECT_NE(traj.find(corrupt_), std::string::npos);
}

TEST_F(CorruptFrameTest, StopKeepsWhatWasWritten) {
  DatasetOptions ds;
  auto reader = OpenSequence(dir_, ds, 5000.0);
  const std::string out = test::MakeTempDir("replay-stop");
  Tracker tracker(LoadPipelineConfig("orb").tracker, SyntheticCamera());
  ReplayOptions options;
  options.trajectory_path = out + "/traj.txt";
  options.json_path = out + "/stats.json";
  options.progress = false;
  options.stop_on_corrupt = true;
  try {
    RunReplay(*reader, tracker, options);
    FAIL() << "expected FrameError";
  } catch (const FrameError& e) {
    EXPECT_NE(std::string(e.what()).find(corrupt_), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadTumTrajectory(options.trajectory_path).size(), 20u);
  EXPECT_NE(ReadAll(options.json_path).find("\"frames\":20"), std::string::npos);
}

}  // namespace
}  // namespace mmvo
