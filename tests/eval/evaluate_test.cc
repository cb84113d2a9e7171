#include "mmvo/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "common/test_support.h"
#include "eval/eval_test_util.h"
#include "mmvo/core/error.h"
#include "mmvo/eval/association.h"
#include "mmvo/eval/report.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

using test::RotX;
using test::RotZ;
using test::Se3;

constexpr double kTol = 1e-4;

// Ground truth at 100 Hz for 3 s from t = 0 along a curve that rotates and translates.
Trajectory CurveGt() {
  Trajectory gt;
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    gt.push_back({t, Se3(RotZ(20.0 * t) * RotX(10.0 * t), Vec3(0.5 * std::sin(t), 0.3 * std::cos(t), 0.1 * t))});
  }
  return gt;
}

// Estimate stamps on a 30 Hz clock, each pose the ground truth at its associated (nearest) stamp.
StampedPose GtAtFrame(const Trajectory& gt, int frame) {
  const int k = static_cast<int>(std::lround(frame * 10.0 / 3.0));
  return {frame / 30.0, gt[k].T_world_cam};
}

// Frames 0..19 in origin 0 (world as ground truth), frames 30..90 in origin 1, whose world is
// rotated, shifted and (scale != 1) scaled: what a tracker reports after a loss of tracking.
EstimateTrajectory TwoOrigins(const Trajectory& gt, double scale1 = 1.0) {
  Similarity3 W1;
  W1.R = RotZ(70.0);
  W1.t = Vec3(2.0, -1.0, 0.5);
  W1.scale = scale1;
  EstimateTrajectory est;
  for (int f = 0; f < 20; ++f) est.poses.push_back(GtAtFrame(gt, f));
  for (int f = 30; f <= 90; ++f) {
    StampedPose p = GtAtFrame(gt, f);
    p.T_world_cam = W1.Apply(p.T_world_cam);
    est.poses.push_back(p);
  }
  est.origins = {{0, 0, 20}, {1, 20, 81}};
  est.has_markers = true;
  return est;
}

EvalOptions Options(const std::string& delta, const std::string& convention = "evo",
                    const std::string& alignment = "se3") {
  EvalOptions o;
  o.rpe_delta = delta;
  o.rpe_convention = convention;
  o.alignment = alignment;
  return o;
}

TEST(Evaluate, OriginsAreAlignedSeparatelyAndPairsNeverCross) {
  const Trajectory gt = CurveGt();
  std::vector<double> frames;  // 100 frames; 91..99 lie after the end of ground truth
  for (int f = 0; f < 100; ++f) frames.push_back(f / 30.0);
  for (const std::string convention : {"evo", "tum-script"}) {
    const EvaluationResult r = EvaluateTrajectory(gt, TwoOrigins(gt), Options("10f", convention), &frames);
    EXPECT_EQ(r.estimated_poses, 81);
    EXPECT_EQ(r.associated_poses, 81);
    EXPECT_LT(r.ate_m.max, kTol);
    EXPECT_LT(r.rpe.trans_m.max, kTol);  // a pair across the origins would be off by metres
    EXPECT_LT(r.rpe.rot_deg.max, kTol);
    EXPECT_EQ(r.rpe.pairs.size(), 61u);  // (20 - 10) + (61 - 10)
    for (const RpePair& p : r.rpe.pairs) EXPECT_EQ(r.origin_index[p.i], r.origin_index[p.j]);
    ASSERT_EQ(r.origins.size(), 2u);
    EXPECT_EQ(r.origins[0].poses, 20);
    EXPECT_EQ(r.origins[0].rpe_pairs, 10);
    EXPECT_EQ(r.origins[1].origin_id, 1);
    EXPECT_EQ(r.origins[1].rpe_pairs, 51);
    ASSERT_TRUE(r.completeness.has_value());
    EXPECT_EQ(r.completeness->frames_with_gt, 91);
    EXPECT_EQ(r.completeness->counted_poses, 81);
    EXPECT_NEAR(r.completeness->ratio, 81.0 / 91.0, 1e-12);
    EXPECT_NEAR(r.origins[0].completeness_share, 20.0 / 91.0, 1e-12);
    EXPECT_NEAR(r.origins[1].completeness_share, 61.0 / 91.0, 1e-12);
  }
  // The same poses taken as one origin cannot be aligned.
  EstimateTrajectory merged = TwoOrigins(gt);
  merged.origins = {{0, 0, 81}};
  EXPECT_GT(EvaluateTrajectory(gt, merged, Options("10f")).ate_m.rmse, 0.3);
}

TEST(Evaluate, Sim3ScalePerOrigin) {
  const Trajectory gt = CurveGt();
  const EvaluationResult r = EvaluateTrajectory(gt, TwoOrigins(gt, 0.5), Options("1s", "evo", "sim3"));
  ASSERT_EQ(r.origins.size(), 2u);
  EXPECT_NEAR(r.origins[0].scale, 1.0, 1e-9);
  EXPECT_NEAR(r.origins[1].scale, 2.0, 1e-9);
  EXPECT_LT(r.ate_m.max, kTol);
  EXPECT_LT(r.rpe.trans_m.max, kTol);  // RPE is taken on the scaled estimate
  // SE(3) cannot undo the scale of origin 1.
  EXPECT_GT(EvaluateTrajectory(gt, TwoOrigins(gt, 0.5), Options("1s")).origins[1].ate_m.rmse, 0.01);
}

TEST(Evaluate, DeltaInSecondsMatchesFramesOnA30HzClock) {
  const Trajectory gt = CurveGt();
  Trajectory est;
  for (int f = 0; f <= 90; ++f) {
    StampedPose p = GtAtFrame(gt, f);
    p.T_world_cam.translation() += Vec3(0.001 * f, 0.0, 0.0);  // drift: RPE 0.03 m per 30 frames
    est.push_back(p);
  }
  const EvaluationResult frames = EvaluateTrajectory(gt, SingleOrigin(est), Options("30f"));
  const EvaluationResult seconds = EvaluateTrajectory(gt, SingleOrigin(est), Options("1s"));
  EXPECT_EQ(frames.rpe.pairs.size(), 61u);
  EXPECT_EQ(seconds.rpe.pairs.size(), 61u);
  EXPECT_NEAR(frames.rpe.trans_m.rmse, 0.03, kTol);
  EXPECT_NEAR(seconds.rpe.trans_m.rmse, 0.03, kTol);
  EXPECT_NEAR(EvaluateTrajectory(gt, SingleOrigin(est), Options("0.5s")).rpe.trans_m.mean, 0.015, kTol);
}

TEST(Evaluate, PerturbedRealGroundTruth) {
  const std::string data = test::SharedDataDir();
  const std::string path = data + "/tum_fr1_xyz_head/groundtruth.txt";
  if (data.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const Trajectory gt = ReadTumTrajectory(path);
  ASSERT_GT(gt.size(), 600u);

  // Every third ground-truth pose (~33 Hz), 2 ms late, with N(0, 1 cm) noise on each axis.
  // With noise n_k on the positions only, the RPE of pair (i, j) is exactly |n_j - n_i| in both
  // conventions (the rotations agree, so E = (I, R^T (n_j - n_i))).
  const double sigma = 0.01;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, sigma);
  Trajectory est;
  std::vector<Vec3> n;
  for (size_t k = 0; k < gt.size(); k += 3) {
    const double nz = noise(rng);  // one draw per statement: the same noise with every compiler
    const double ny = noise(rng);
    n.emplace_back(noise(rng), ny, nz);
    StampedPose p = gt[k];
    p.timestamp_s += 0.002;
    p.T_world_cam.translation() += n.back();
    est.push_back(p);
  }
  for (const std::string convention : {"evo", "tum-script"}) {
    const EvaluationResult r = EvaluateTrajectory(gt, SingleOrigin(est), Options("10f", convention));
    ASSERT_EQ(r.associated_poses, static_cast<int>(est.size()));
    ASSERT_EQ(r.rpe.pairs.size(), est.size() - 10);
    std::vector<double> expected;
    for (const RpePair& p : r.rpe.pairs) {
      expected.push_back((n[p.j] - n[p.i]).norm());
      EXPECT_NEAR(p.trans_error_m, expected.back(), 1e-9);
    }
    const ErrorStats want = ComputeErrorStats(expected);
    EXPECT_NEAR(r.rpe.trans_m.rmse, want.rmse, 1e-9);
    EXPECT_NEAR(r.rpe.trans_m.median, want.median, 1e-9);
    EXPECT_NEAR(r.rpe.trans_m.max, want.max, 1e-9);
    EXPECT_NEAR(r.rpe.rot_deg.max, 0.0, 1e-6);
    // |n_j - n_i| has 3 axes of variance 2 sigma^2: RMSE near sqrt(6) sigma.
    EXPECT_NEAR(r.rpe.trans_m.rmse, std::sqrt(6.0) * sigma, 0.1 * std::sqrt(6.0) * sigma);

    // ATE: the identity rotation with matched centroids leaves RMS(n - mean n); the optimal
    // alignment can only be better, and with 270 poses it is barely better.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : n) mean += v / static_cast<double>(n.size());
    double centred = 0.0;
    for (const Vec3& v : n) centred += (v - mean).squaredNorm() / n.size();
    centred = std::sqrt(centred);
    EXPECT_LE(r.ate_m.rmse, centred + 1e-12);
    EXPECT_GE(r.ate_m.rmse, 0.97 * centred);
    EXPECT_NEAR(r.ate_m.rmse, std::sqrt(3.0) * sigma, 0.1 * std::sqrt(3.0) * sigma);
    RecordProperty("ate_rmse_m_" + convention, std::to_string(r.ate_m.rmse));
    RecordProperty("rpe_rmse_m_" + convention, std::to_string(r.rpe.trans_m.rmse));
    std::printf(
        "real GT + noise (%s): ATE rmse %.5f m (RMS centred noise %.5f), RPE 10f rmse %.5f m "
        "(expected %.5f), %zu pairs\n",
        convention.c_str(), r.ate_m.rmse, centred, r.rpe.trans_m.rmse, want.rmse, r.rpe.pairs.size());
  }
}

TEST(Evaluate, NoAssociatedPoseIsAnError) {
  const Trajectory gt = CurveGt();
  Trajectory est;
  for (int f = 0; f < 30; ++f) est.push_back({100.0 + f / 30.0, Isometry3::Identity()});
  try {
    EvaluateTrajectory(gt, SingleOrigin(est), Options("1s"));
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no estimate pose has a ground-truth stamp within 0.02 s"), std::string::npos) << msg;
    EXPECT_NE(msg.find("100.000"), std::string::npos) << msg;
  }
}

TEST(Evaluate, DeltaLongerThanTheTrajectoryKeepsTheAteAndSaysWhyTheRpeIsMissing) {
  const Trajectory gt = CurveGt();
  const EvaluationResult r = EvaluateTrajectory(gt, TwoOrigins(gt), Options("3s"));
  EXPECT_NE(r.rpe_missing.find("RPE delta 3s is longer than the trajectory"), std::string::npos) << r.rpe_missing;
  EXPECT_NE(r.rpe_missing.find("longest origin 61 poses"), std::string::npos) << r.rpe_missing;
  EXPECT_TRUE(r.rpe.pairs.empty());
  EXPECT_GT(r.associated_poses, 0);
  EXPECT_TRUE(std::isfinite(r.ate_m.rmse));
  EXPECT_NE(FormatEvaluationSummary(r).find("no pair: RPE delta 3s"), std::string::npos);
  EXPECT_NE(EvaluationJson(r).find("rpe_missing"), std::string::npos);
  EXPECT_FALSE(EvaluateTrajectory(gt, TwoOrigins(gt), Options("70f")).rpe_missing.empty());
}

TEST(Evaluate, OptionsNameTheBadKey) {
  const auto expect_key = [](EvalOptions o, const std::string& key) {
    try {
      o.Validate();
      FAIL() << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  EvalOptions o;
  o.Validate();
  o.rpe_delta = "abc";
  expect_key(o, "rpe_delta");
  o = EvalOptions();
  o.alignment = "affine";
  expect_key(o, "alignment");
  o = EvalOptions();
  o.rpe_convention = "tum";
  expect_key(o, "rpe_convention");
  o = EvalOptions();
  o.max_diff_s = 0.0;
  expect_key(o, "max_diff_s");
  o = EvalOptions();
  o.gt_header_lines = -1;
  expect_key(o, "gt_header_lines");
}

TEST(EvaluateFiles, ReadsHeaderedGroundTruthMarkersAndSequence) {
  const std::string dir = test::MakeTempDir("evaluate_files");
  const Trajectory gt = CurveGt();
  // IndoorMCD-style ground truth: two header lines that are not comments.
  std::string gt_text = "IndoorMCD ground truth\ntimestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& p : gt) gt_text += FormatTumLine(p) + "\n";
  test::WriteFile(dir + "/gt.txt", gt_text);
  const EstimateTrajectory two = TwoOrigins(gt);
  test::WriteFile(dir + "/est.txt", test::TumText(two.poses, {{0, 0}, {20, 1}}));
  std::string rgb = "# timestamp filename\n";
  for (int f = 0; f < 100; ++f) rgb += std::to_string(f / 30.0) + " rgb/" + std::to_string(f) + ".png\n";
  test::WriteFile(dir + "/seq/rgb.txt", rgb);

  EvalOptions o = Options("10f");
  o.gt_header_lines = 2;
  const EvaluationResult r = EvaluateFiles({dir + "/gt.txt", dir + "/est.txt", dir + "/seq"}, o);
  EXPECT_EQ(r.origins.size(), 2u);
  EXPECT_LT(r.ate_m.max, kTol);  // file precision: 1e-7 m
  EXPECT_LT(r.rpe.trans_m.max, kTol);
  EXPECT_NEAR(r.completeness->ratio, 81.0 / 91.0, 1e-12);

  // Without the header option the first header line is a malformed line of gt.txt.
  try {
    EvaluateFiles({dir + "/gt.txt", dir + "/est.txt", ""}, Options("10f"));
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("gt.txt:1"), std::string::npos) << e.what();
  }
  // Evaluation errors name both files.
  Trajectory late = two.poses;
  for (StampedPose& p : late) p.timestamp_s += 50.0;
  test::WriteFile(dir + "/late.txt", test::TumText(late));
  try {
    EvaluateFiles({dir + "/gt.txt", dir + "/late.txt", ""}, o);
    FAIL();
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("late.txt against " + dir + "/gt.txt"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace mmvo
