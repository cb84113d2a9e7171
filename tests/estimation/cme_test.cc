// CME refinement and arrangements on synthetic correspondences (TUM fr1 camera with distortion).
#include "mmvo/estimation/cme.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>

#include "common/test_support.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

const Isometry3 kTruth =
    MakeIsometry(Quat(Eigen::AngleAxisd(0.1, Vec3(0.3, 1.0, -0.2).normalized())), Vec3(0.06, -0.03, 0.1));

struct Scene {
  CmeInput input;
  std::vector<bool> point_outlier, line_outlier;
};

// `n_points` points and `n_lines` segments seen from the source camera and, at kTruth, from the
// target camera, with Gaussian pixel noise. The current segment is a randomly cut piece of the
// projected segment (detectors cut lines differently in each frame). Outliers get random pixels.
Scene MakeScene(const PinholeCamera& cam, int n_points, int n_lines, double outlier_share, double noise_px,
                uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(1.0, 5.0), u01(0.0, 1.0), upx(10, 630), upy(10, 470);
  std::uniform_real_distribution<double> cut_a(-0.15, 0.15), cut_b(0.85, 1.15), len(0.4, 1.2);
  std::normal_distribution<double> noise(0.0, noise_px);
  Scene s;
  while (static_cast<int>(s.input.points_source.size()) < n_points) {
    const double z = uz(rng);  // one draw per statement, z first: the same scene with every compiler
    const double y = 0.8 * ux(rng);
    const Vec3 X(ux(rng), y, z);
    Vec2 px;
    if (!cam.Project(kTruth * X, &px) || !cam.InImage(px, 5)) continue;
    const bool out = u01(rng) < outlier_share;
    s.input.points_source.push_back(X);
    Vec2 pixel;
    if (out) {
      const double v = upy(rng);
      pixel = Vec2(upx(rng), v);
    } else {
      const double nv = noise(rng);
      pixel = px + Vec2(noise(rng), nv);
    }
    s.input.pixels_target.push_back(pixel);
    s.point_outlier.push_back(out);
  }
  while (static_cast<int>(s.input.lines.size()) < n_lines) {
    const double pz = uz(rng);
    const double py = 0.8 * ux(rng);
    const Vec3 P(ux(rng), py, pz);
    const double dz = 0.5 * ux(rng);
    const double dy = ux(rng);
    const Vec3 dir = Vec3(ux(rng), dy, dz).normalized();
    const Vec3 Q = P + len(rng) * dir;
    LineCorrespondence c;
    c.start_source = P;
    c.end_source = Q;
    const Vec3 A = P + cut_a(rng) * (Q - P), B = P + cut_b(rng) * (Q - P);
    if (!cam.Project(kTruth * A, &c.start_px) || !cam.Project(kTruth * B, &c.end_px)) continue;
    if (!cam.InImage(c.start_px, 5) || !cam.InImage(c.end_px, 5)) continue;
    if ((c.start_px - c.end_px).norm() < 40.0) continue;
    const bool out = u01(rng) < outlier_share;
    if (out) {
      do {
        const double sv = upy(rng);
        c.start_px = Vec2(upx(rng), sv);
        const double ev = upy(rng);
        c.end_px = Vec2(upx(rng), ev);
      } while ((c.start_px - c.end_px).norm() < 40.0);
    } else {
      const double sv = noise(rng);
      c.start_px += Vec2(noise(rng), sv);
      const double ev = noise(rng);
      c.end_px += Vec2(noise(rng), ev);
    }
    s.input.lines.push_back(c);
    s.line_outlier.push_back(out);
  }
  return s;
}

// kTruth perturbed by `deg` degrees and `m` metres in fixed, non-axis-aligned directions.
Isometry3 Perturbed(double deg, double m) {
  return MakeIsometry(Quat(Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3(0.5, -0.7, 0.4).normalized())),
                      m * Vec3(-0.6, 0.3, 0.74).normalized()) *
         kTruth;
}

double RotErrDeg(const Isometry3& T) { return RotationAngle(kTruth.inverse() * T) * 180.0 / M_PI; }
double TransErrM(const Isometry3& T) { return (kTruth.inverse() * T).translation().norm(); }

struct Outcome {
  bool ok = false;
  CmeReport report;
  double rot_deg = 0.0, trans_m = 0.0;
};

Outcome Refine(const CmeOptions& o, const CmeInput& in, const Isometry3& start) {
  const PinholeCamera cam(test::TumFr1Camera());
  Outcome out;
  Isometry3 T = start;
  out.ok = RefinePoseCme(o, in, cam, &T, &out.report);
  out.rot_deg = RotErrDeg(T);
  out.trans_m = TransErrM(T);
  std::cout << "  rot " << out.rot_deg << " deg, trans " << out.trans_m * 1000 << " mm, iters " << out.report.iterations
            << ", cost " << out.report.initial_cost << " -> " << out.report.final_cost << ", inliers "
            << out.report.num_inlier_points << "p/" << out.report.num_inlier_lines << "l, rmse "
            << out.report.point_rmse_px << "/" << out.report.line_rmse_px << " px\n";
  return out;
}

CmeInput PointsOnly(CmeInput in) {
  in.lines.clear();
  return in;
}
CmeInput LinesOnly(CmeInput in) {
  in.points_source.clear();
  in.pixels_target.clear();
  return in;
}

TEST(Cme, PointsOnlyImprovesPerturbedPose) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.0, 0.5, 1);
  const Outcome r = Refine(CmeOptions{}, PointsOnly(s.input), Perturbed(2.0, 0.05));
  ASSERT_TRUE(r.ok) << r.report.failure;
  EXPECT_LT(r.rot_deg, 0.2);
  EXPECT_LT(r.trans_m, 0.005);
  EXPECT_TRUE(r.report.converged);
  // 0.5 px noise: the sum of squares is about 300 * 2 * 0.25 = 150 px², the Cauchy cost a bit less.
  EXPECT_LT(r.report.final_cost, 160.0);
  EXPECT_LT(r.report.final_cost, 0.05 * r.report.initial_cost);
  EXPECT_EQ(r.report.num_inlier_points, 300);
  EXPECT_NEAR(r.report.point_rmse_px, 0.5, 0.1);  // the injected noise
}

TEST(Cme, LinesOnlyImprovesPerturbedPose) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 0, 100, 0.0, 0.5, 2);
  const Outcome r = Refine(CmeOptions{}, LinesOnly(s.input), Perturbed(2.0, 0.05));
  ASSERT_TRUE(r.ok) << r.report.failure;
  EXPECT_LT(r.rot_deg, 0.2);
  EXPECT_LT(r.trans_m, 0.005);
  EXPECT_EQ(r.report.num_inlier_lines, 100);
  EXPECT_EQ(r.report.num_points, 0);
}

TEST(Cme, PointsAndLinesImprovePerturbedPose) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.0, 0.5, 3);
  const Outcome points = Refine(CmeOptions{}, PointsOnly(s.input), Perturbed(2.0, 0.05));
  const Outcome both = Refine(CmeOptions{}, s.input, Perturbed(2.0, 0.05));
  ASSERT_TRUE(both.ok) << both.report.failure;
  EXPECT_LT(both.rot_deg, 0.2);
  EXPECT_LT(both.trans_m, 0.005);
  EXPECT_EQ(both.report.num_inlier_points, 300);
  EXPECT_EQ(both.report.num_inlier_lines, 100);
  // More (independent) data: the covariance shrinks.
  EXPECT_LT(both.report.covariance.trace(), points.report.covariance.trace());
}

// The thesis's pure orientation term, no points: the rotation is recovered.
TEST(Cme, LineOrientationAloneRecoversRotation) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 0, 100, 0.0, 0.5, 4);
  CmeOptions o;
  o.line_residual = "orientation";
  o.max_iterations = 60;
  const Outcome r = Refine(o, LinesOnly(s.input), Perturbed(2.0, 0.0));
  ASSERT_TRUE(r.ok) << r.report.failure;
  EXPECT_LT(r.rot_deg, 0.2);
}

TEST(Cme, RobustLossesSurviveTwentyPercentOutliers) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.2, 0.5, 5);
  const int true_points = static_cast<int>(std::count(s.point_outlier.begin(), s.point_outlier.end(), false));
  const int true_lines = static_cast<int>(std::count(s.line_outlier.begin(), s.line_outlier.end(), false));
  for (const char* loss : {"huber", "cauchy"}) {
    SCOPED_TRACE(loss);
    CmeOptions o;
    o.loss = loss;
    const Outcome r = Refine(o, s.input, Perturbed(2.0, 0.05));
    ASSERT_TRUE(r.ok) << r.report.failure;
    EXPECT_LT(r.rot_deg, 0.2);
    // Huber's influence does not vanish for gross outliers: 57 of them bias the translation by a
    // few mm (measured 4.1 mm, converged). Cauchy redescends (measured 0.3 mm).
    EXPECT_LT(r.trans_m, std::string(loss) == "huber" ? 0.008 : 0.002);
    EXPECT_GE(r.report.num_inlier_points, true_points - 2);
    EXPECT_LE(r.report.num_inlier_points, true_points + 5);  // a random pixel can land near by chance
    EXPECT_GE(r.report.num_inlier_lines, true_lines - 2);
    EXPECT_LE(r.report.num_inlier_lines, true_lines + 3);
  }
  // Without a robust loss the outliers pull the pose away: the test data is not too easy.
  CmeOptions none;
  none.loss = "none";
  const Outcome plain = Refine(none, s.input, Perturbed(2.0, 0.05));
  EXPECT_GT(plain.rot_deg + 100.0 * plain.trans_m, 0.5);
}

// The IMU's rotation prior (CmeInput::rotation_prior): with few, noisy points it sets the rotation;
// a very confident prior is followed exactly; a non-finite one is refused.
TEST(Cme, RotationPriorSetsTheRotationWhereThePointsAreWeak) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 12, 0, 0.0, 2.0, 3);
  CmeOptions o;
  const Outcome plain = Refine(o, PointsOnly(s.input), Perturbed(2.0, 0.05));
  ASSERT_TRUE(plain.ok) << plain.report.failure;
  CmeInput with = PointsOnly(s.input);
  with.rotation_prior.enabled = true;
  with.rotation_prior.R_target_source = kTruth.linear();
  with.rotation_prior.sqrt_information = Mat3::Identity() / (0.02 * M_PI / 180.0);
  const Outcome prior = Refine(o, with, Perturbed(2.0, 0.05));
  ASSERT_TRUE(prior.ok) << prior.report.failure;
  EXPECT_GT(plain.rot_deg, 0.1);  // the test has something to fix
  EXPECT_LT(prior.rot_deg, 0.05);
  EXPECT_LT(prior.trans_m, plain.trans_m);
  // A prior 0.5 deg off the truth, 1e-4 deg sigma: the result takes its rotation.
  const Mat3 R_off =
      Eigen::AngleAxisd(0.5 * M_PI / 180.0, Vec3(0.2, 0.9, 0.1).normalized()).toRotationMatrix() * kTruth.linear();
  with.rotation_prior.R_target_source = R_off;
  with.rotation_prior.sqrt_information = Mat3::Identity() / (1e-4 * M_PI / 180.0);
  const PinholeCamera cam(test::TumFr1Camera());
  Isometry3 T = Perturbed(2.0, 0.05);
  CmeReport report;
  ASSERT_TRUE(RefinePoseCme(o, with, cam, &T, &report)) << report.failure;
  EXPECT_LT(LogSO3(T.linear() * R_off.transpose()).norm() * 180.0 / M_PI, 0.002);
  with.rotation_prior.sqrt_information(1, 1) = std::nan("");
  EXPECT_THROW(RefinePoseCme(o, with, cam, &T, &report), InvalidInput);
}

TEST(Cme, TooFewCorrespondencesFailWithReason) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 3, 2, 0.0, 0.5, 6);
  const PinholeCamera cam(test::TumFr1Camera());
  const Isometry3 start = Perturbed(2.0, 0.05);
  Isometry3 T = start;
  CmeReport r;
  EXPECT_FALSE(RefinePoseCme(CmeOptions{}, s.input, cam, &T, &r));
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("too few correspondences: 3 points (min_points 6) and 2 usable lines"), std::string::npos)
      << r.failure;
  EXPECT_TRUE(T.isApprox(start, 0.0));
  EXPECT_FALSE(RefinePoseCme(CmeOptions{}, CmeInput{}, cam, &T, &r));
  EXPECT_NE(r.failure.find("0 points"), std::string::npos);

  // Enough lines in number, but all through one point of the image and one plane: degenerate
  // segments (zero length) do not count as usable.
  CmeInput zero = LinesOnly(s.input);
  zero.lines.assign(10, LineCorrespondence{Vec3(0, 0, 2), Vec3(1, 0, 2), Vec2(100, 100), Vec2(100, 100)});
  EXPECT_FALSE(RefinePoseCme(CmeOptions{}, zero, cam, &T, &r));
  EXPECT_NE(r.failure.find("0 usable lines"), std::string::npos) << r.failure;

  CmeInput bad = s.input;
  bad.pixels_target.pop_back();
  try {
    RefinePoseCme(CmeOptions{}, bad, cam, &T, &r);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("3 points but 2 pixels"), std::string::npos) << e.what();
  }
}

// Four identical lines: min_lines is met but the pose is not determined.
TEST(Cme, UnobservablePoseIsReportedNotReturned) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 0, 1, 0.0, 0.0, 7);
  CmeInput in;
  in.lines.assign(4, s.input.lines[0]);
  const PinholeCamera cam(test::TumFr1Camera());
  Isometry3 T = Perturbed(1.0, 0.01);
  CmeReport r;
  EXPECT_FALSE(RefinePoseCme(CmeOptions{}, in, cam, &T, &r));
  EXPECT_NE(r.failure.find("degenerate geometry"), std::string::npos) << r.failure;
}

TEST(Cme, ZeroLineWeightIgnoresLines) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 0, 50, 0.0, 0.5, 13);
  CmeOptions o;
  o.line_weight = 0.0;
  Isometry3 T = Perturbed(1.0, 0.01);
  CmeReport r;
  EXPECT_FALSE(RefinePoseCme(o, s.input, PinholeCamera(test::TumFr1Camera()), &T, &r));
  EXPECT_NE(r.failure.find("0 usable lines"), std::string::npos) << r.failure;
}

TEST(Cme, Deterministic) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 200, 60, 0.2, 0.5, 8);
  const PinholeCamera cam(test::TumFr1Camera());
  for (const char* mode : {"sequential", "joint"}) {
    CmeOptions o;
    o.mode = mode;
    Isometry3 T1, T2;
    CmeReport r1, r2;
    PnpReport p1, p2;
    ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(2, 0.05), &T1, &r1, &p1));
    ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(2, 0.05), &T2, &r2, &p2));
    EXPECT_EQ(T1.matrix(), T2.matrix());
    EXPECT_EQ(r1.inlier_points, r2.inlier_points);
    EXPECT_EQ(r1.inlier_lines, r2.inlier_lines);
    EXPECT_EQ(r1.iterations, r2.iterations);
  }
}

TEST(Cme, BothArrangementsRecoverPoseWithOutliers) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.2, 0.5, 9);
  const PinholeCamera cam(test::TumFr1Camera());
  for (const char* mode : {"sequential", "joint"}) {
    SCOPED_TRACE(mode);
    CmeOptions o;
    o.mode = mode;
    Isometry3 T;
    CmeReport r;
    PnpReport pnp;
    ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(3.0, 0.08), &T, &r, &pnp));
    ASSERT_TRUE(r.success) << r.failure;
    EXPECT_EQ(r.mode, mode);
    std::cout << "  " << mode << ": rot " << RotErrDeg(T) << " deg, trans " << TransErrM(T) * 1000 << " mm, "
              << r.num_inlier_points << "p/" << r.num_inlier_lines << "l inliers\n";
    EXPECT_LT(RotErrDeg(T), 0.2);
    EXPECT_LT(TransErrM(T), 0.005);
    if (std::string(mode) == "joint") {
      // The gate removed the outlier lines (a random segment rarely fits within gate_px).
      const int true_lines = static_cast<int>(std::count(s.line_outlier.begin(), s.line_outlier.end(), false));
      EXPECT_GE(r.num_lines, true_lines - 2);
      EXPECT_LE(r.num_lines, true_lines + 3);
    } else {
      EXPECT_EQ(r.num_lines, 100);  // sequential: all lines, the robust loss alone handles outliers
      EXPECT_EQ(r.num_points, pnp.num_inliers);
    }
    for (int i : r.inlier_points) EXPECT_LT(i, 300);
    int wrong = 0;
    for (int i : r.inlier_points) wrong += s.point_outlier[i];
    EXPECT_LE(wrong, 5);
  }
}

// The gated refinement on its own: outliers beyond the gate leave before the final pass, the
// inliers index the input, and EstimatePoseCme's joint mode is it (started from the better of the
// prior and the PnP pose): from the same start both give the same pose, bit for bit.
TEST(Cme, GatedRefinementDropsOutliersAndIsTheJointArrangement) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.2, 0.5, 9);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  o.mode = "joint";
  Isometry3 T = Perturbed(1.0, 0.02);
  CmeReport r;
  ASSERT_TRUE(RefinePoseGated(o, o.gate_px, s.input, cam, &T, &r)) << r.failure;
  EXPECT_TRUE(r.success);
  EXPECT_LT(RotErrDeg(T), 0.2);
  EXPECT_LT(TransErrM(T), 0.005);
  int wrong = 0;
  for (int i : r.inlier_points) {
    ASSERT_LT(i, 300);
    wrong += s.point_outlier[i];
  }
  EXPECT_LE(wrong, 5);
  const int true_points = static_cast<int>(std::count(s.point_outlier.begin(), s.point_outlier.end(), false));
  EXPECT_LE(r.num_points, true_points + 5) << "the gate let outliers into the final pass";

  // Joint mode with PnP failing (a prior far better than anything PnP finds is not needed: with
  // PnP disabled by min_inliers above the point count, the prior is the start).
  PnpRansacOptions no_pnp;
  no_pnp.min_inliers = 1000;
  Isometry3 T_joint = Isometry3::Identity();
  CmeReport joint;
  PnpReport pnp;
  ASSERT_TRUE(EstimatePoseCme(o, no_pnp, s.input, cam, Perturbed(1.0, 0.02), &T_joint, &joint, &pnp));
  EXPECT_TRUE(joint.started_from_prior);
  EXPECT_TRUE(T_joint.matrix() == T.matrix()) << "joint mode is the gated refinement from its start";
  EXPECT_EQ(joint.inlier_points, r.inlier_points);

  // A gate nothing passes: a named failure, the pose untouched.
  Isometry3 T_tight = Perturbed(1.0, 0.02);
  const Isometry3 before = T_tight;
  CmeReport tight;
  EXPECT_FALSE(RefinePoseGated(o, 1e-6, s.input, cam, &T_tight, &tight));
  EXPECT_NE(tight.failure.find("after gating"), std::string::npos) << tight.failure;
  EXPECT_TRUE(T_tight.matrix() == before.matrix());
}

TEST(Cme, WithPointsKeepsSigmasDepthsLinesAndThePrior) {
  CmeInput in;
  for (int i = 0; i < 4; ++i) {
    in.points_source.push_back(Vec3(i, 0, 1));
    in.pixels_target.push_back(Vec2(i, i));
    in.point_sigma_px.push_back(1.0 + i);
    in.depth_target_m.push_back(2.0 + i);
  }
  in.lines.resize(3);
  in.rotation_prior.enabled = true;
  const CmeInput sub = in.WithPoints({3, 1});
  ASSERT_EQ(sub.points_source.size(), 2u);
  EXPECT_EQ(sub.points_source[0], Vec3(3, 0, 1));
  EXPECT_EQ(sub.pixels_target[1], Vec2(1, 1));
  EXPECT_EQ(sub.point_sigma_px, (std::vector<double>{4.0, 2.0}));
  EXPECT_EQ(sub.depth_target_m, (std::vector<double>{5.0, 3.0}));
  EXPECT_EQ(sub.lines.size(), 3u);
  EXPECT_TRUE(sub.rotation_prior.enabled);
  CmeInput plain = in;
  plain.point_sigma_px.clear();
  plain.depth_target_m.clear();
  EXPECT_TRUE(plain.WithPoints({0}).point_sigma_px.empty());
  EXPECT_TRUE(plain.WithPoints({0}).depth_target_m.empty());
}

TEST(Cme, PointSigmaFollowsTheOctaveWhenAsked) {
  CmeOptions o;
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 0), 1.0);
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 3), 1.2 * 1.2 * 1.2);
  o.octave_sigmas = false;
  EXPECT_DOUBLE_EQ(PointSigmaPx(o, 1.2, 3), 1.0);
}

// Too few points for PnP-RANSAC: sequential cannot run, joint carries the frame on its lines.
TEST(Cme, JointRecoversWhenPnpFails) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 8, 80, 0.0, 0.5, 10);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  Isometry3 T = Isometry3::Identity();
  CmeReport r;
  PnpReport pnp;
  EXPECT_FALSE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1.0, 0.02), &T, &r, &pnp));
  EXPECT_NE(r.failure.find("PnP-RANSAC failed: no consensus"), std::string::npos) << r.failure;
  o.mode = "joint";
  ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1.0, 0.02), &T, &r, &pnp));
  EXPECT_FALSE(pnp.success);
  EXPECT_TRUE(r.started_from_prior);
  EXPECT_LT(RotErrDeg(T), 0.2);
  EXPECT_LT(TransErrM(T), 0.005);
}

TEST(Cme, DisabledReturnsPnpPose) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 100, 10, 0.0, 0.5, 11);
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  o.enabled = false;
  Isometry3 T, T_pnp;
  CmeReport r;
  PnpReport pnp;
  ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(1, 0.02), &T, &r, &pnp));
  ASSERT_TRUE(EstimatePosePnpRansac(PnpRansacOptions{}, s.input.points_source, s.input.pixels_target, cam,
                                    Perturbed(1, 0.02), &T_pnp, &pnp));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "disabled");
  EXPECT_EQ(T.matrix(), T_pnp.matrix());
}

void ExpectConfigError(const std::function<void(CmeOptions*)>& edit, const std::string& key) {
  CmeOptions o;
  edit(&o);
  try {
    o.Validate();
    FAIL() << "expected ConfigError for " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(CmeOptions, ValidationNamesTheKey) {
  EXPECT_NO_THROW(CmeOptions{}.Validate());
  ExpectConfigError([](CmeOptions* o) { o->loss_scale_px = -1.0; }, "tracker.cme.loss_scale_px");
  ExpectConfigError([](CmeOptions* o) { o->mode = "parallel"; }, "tracker.cme.mode");
  ExpectConfigError([](CmeOptions* o) { o->loss = "tukey"; }, "tracker.cme.loss");
  ExpectConfigError([](CmeOptions* o) { o->max_iterations = 0; }, "tracker.cme.max_iterations");
  ExpectConfigError([](CmeOptions* o) { o->line_weight = -0.5; }, "tracker.cme.line_weight");
  ExpectConfigError([](CmeOptions* o) { o->min_lines = 2; }, "tracker.cme.min_lines");
  ExpectConfigError([](CmeOptions* o) { o->gate_px = 1.0; }, "tracker.cme.gate_px");
}

TEST(CmeOptions, YamlRoundTrip) {
  CmeOptions o;
  ApplyYamlText("mode: joint\nloss: cauchy\nline_weight: 0.5\n", "cme.yaml", VisitOf(&o));
  EXPECT_EQ(o.mode, "joint");
  EXPECT_EQ(o.loss, "cauchy");
  EXPECT_DOUBLE_EQ(o.line_weight, 0.5);
  try {
    ApplyYamlText("line_wieght: 0.5\n", "cme.yaml", VisitOf(&o));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cme.yaml: unknown key 'line_wieght'"), std::string::npos) << e.what();
  }
  EXPECT_NE(DumpYaml(VisitOf(&o)).find("loss_scale_px: 1.5"), std::string::npos);
}

// The reported covariance predicts the spread of the estimate over noise draws (plain least
// squares, where the approximation is exact to first order; with Cauchy at 1 px noise and a 1.5 px
// scale the IRLS-weighted estimate is about 1.4 times too small).
TEST(Cme, CovarianceMatchesMonteCarloSpread) {
  const PinholeCamera cam(test::TumFr1Camera());
  CmeOptions o;
  o.loss = "none";
  Eigen::Matrix<double, 6, 6> empirical = Eigen::Matrix<double, 6, 6>::Zero(), predicted = empirical;
  const int draws = 40;
  for (int k = 0; k < draws; ++k) {
    const Scene s = MakeScene(cam, 150, 50, 0.0, 1.0, 100 + k);
    Isometry3 T = Perturbed(1.0, 0.02);
    CmeReport r;
    ASSERT_TRUE(RefinePoseCme(o, s.input, cam, &T, &r));
    // xi such that T = Delta(xi) * kTruth.
    const Isometry3 D = T * kTruth.inverse();
    Eigen::Matrix<double, 6, 1> xi;
    xi << D.translation(), LogSO3(D.linear());
    empirical += xi * xi.transpose() / draws;
    predicted += r.covariance / draws;
  }
  const double ratio = empirical.trace() / predicted.trace();
  std::cout << "  covariance trace: empirical " << empirical.trace() << ", predicted " << predicted.trace()
            << " (ratio " << ratio << ")\n";
  EXPECT_GT(ratio, 0.7);
  EXPECT_LT(ratio, 1.4);
}

// Keyframe depth noise (2 % of depth, like a structured-light sensor at range) on points and line
// endpoints, 20 % outliers, 20 draws: mean pose errors of PnP-RANSAC alone and of both arrangements.
// CME adds the lines' independent evidence, so both arrangements must beat PnP-RANSAC alone clearly
// in rotation and translation (measured: rotation 0.024 against 0.030 deg, translation 1.61 against 1.83 mm).
TEST(Cme, BothArrangementsBeatPnpAloneUnderDepthNoise) {
  const PinholeCamera cam(test::TumFr1Camera());
  const int draws = 20;
  double rot[3] = {0, 0, 0}, trans[3] = {0, 0, 0};
  for (int k = 0; k < draws; ++k) {
    Scene s = MakeScene(cam, 150, 60, 0.2, 0.7, 200 + k);
    std::mt19937 rng(300 + k);
    std::normal_distribution<double> depth(0.0, 0.02);
    for (Vec3& X : s.input.points_source) X *= 1.0 + depth(rng);
    for (LineCorrespondence& c : s.input.lines) {
      c.start_source *= 1.0 + depth(rng);
      c.end_source *= 1.0 + depth(rng);
    }
    const Isometry3 prior = Perturbed(2.0, 0.04);
    Isometry3 T;
    PnpReport pnp;
    ASSERT_TRUE(
        EstimatePosePnpRansac(PnpRansacOptions{}, s.input.points_source, s.input.pixels_target, cam, prior, &T, &pnp));
    rot[0] += RotErrDeg(T) / draws;
    trans[0] += TransErrM(T) / draws;
    const char* modes[2] = {"sequential", "joint"};
    for (int m = 0; m < 2; ++m) {
      CmeOptions o;
      o.mode = modes[m];
      CmeReport r;
      ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, prior, &T, &r, &pnp));
      EXPECT_TRUE(r.success) << r.failure;
      rot[m + 1] += RotErrDeg(T) / draws;
      trans[m + 1] += TransErrM(T) / draws;
    }
  }
  const char* names[3] = {"pnp-ransac", "sequential", "joint"};
  for (int m = 0; m < 3; ++m) {
    std::cout << "  " << names[m] << ": mean rot " << rot[m] << " deg, mean trans " << trans[m] * 1000 << " mm\n";
    EXPECT_LT(rot[m], 0.5);
    EXPECT_LT(trans[m], 0.02);
  }
  for (int m = 1; m < 3; ++m) {
    EXPECT_LT(rot[m], 0.9 * rot[0]) << names[m] << " must beat PnP-RANSAC alone in rotation";
    EXPECT_LT(trans[m], 0.93 * trans[0]) << names[m] << " must beat PnP-RANSAC alone in translation";
  }
}

TEST(Cme, TimingFor300PointsAnd100Lines) {
  const Scene s = MakeScene(PinholeCamera(test::TumFr1Camera()), 300, 100, 0.1, 0.5, 12);
  const PinholeCamera cam(test::TumFr1Camera());
  const int runs = 20;
  int iterations = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < runs; ++k) {
    Isometry3 T = Perturbed(2.0, 0.05);
    CmeReport r;
    ASSERT_TRUE(RefinePoseCme(CmeOptions{}, s.input, cam, &T, &r));
    iterations += r.iterations;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / runs;
  std::cout << "  RefinePoseCme, 300 points + 100 lines: " << ms << " ms per refinement, " << double(iterations) / runs
            << " iterations\n";
  // Printed, not asserted: speed is the benchmarks' to measure (docs/BENCHMARKS.md); a timed
  // assertion fails under sanitizers and on a loaded machine without saying anything about the code.
  for (const char* mode : {"sequential", "joint"}) {
    CmeOptions o;
    o.mode = mode;
    const auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < runs; ++k) {
      Isometry3 T;
      CmeReport r;
      PnpReport pnp;
      ASSERT_TRUE(EstimatePoseCme(o, PnpRansacOptions{}, s.input, cam, Perturbed(2.0, 0.05), &T, &r, &pnp));
    }
    std::cout << "  EstimatePoseCme (" << mode << ", PnP-RANSAC included): "
              << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count() / runs
              << " ms\n";
  }
}

}  // namespace
}  // namespace mmvo
