// RefinePoseCme: the refinement of a pose over point reprojections and line residuals (losses,
// the rotation prior, failures, determinism, the covariance).
#include "mmvo/estimation/cme.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "estimation/cme_scene.h"
#include "mmvo/core/error.h"

namespace mmvo::cme_test {
namespace {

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

}  // namespace
}  // namespace mmvo::cme_test
