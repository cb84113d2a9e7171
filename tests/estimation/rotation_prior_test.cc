// The one rotation-prior type and the observation model shared by the estimators.
#include "mmvo/estimation/rotation_prior.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mmvo/estimation/observation.h"

namespace mmvo {
namespace {

TEST(RotationPrior, InformationIsTheInverseCovarianceWithTheFloor) {
  Mat3 cov;
  cov << 4e-6, 1e-6, 0.0, 1e-6, 9e-6, 0.0, 0.0, 0.0, 1e-6;
  const Mat3 R = ExpSO3(Vec3(0.1, -0.2, 0.05));
  const double floor_rad = DegToRad(0.1);
  RotationPrior p;
  ASSERT_TRUE(MakeRotationPrior(R, cov, floor_rad, &p));
  EXPECT_TRUE(p.enabled);
  EXPECT_TRUE(p.R_target_source.isApprox(R));
  const Mat3 information = p.sqrt_information.transpose() * p.sqrt_information;
  const Mat3 expected = (cov + floor_rad * floor_rad * Mat3::Identity()).inverse();
  EXPECT_TRUE(information.isApprox(expected, 1e-9)) << information << "\n" << expected;
  // The floor bounds the information: no direction is trusted beyond min_sigma.
  RotationPrior exact;
  ASSERT_TRUE(MakeRotationPrior(R, Mat3::Zero(), floor_rad, &exact));
  EXPECT_NEAR(exact.sqrt_information(0, 0), 1.0 / floor_rad, 1e-6 / floor_rad);
}

TEST(RotationPrior, ACovarianceThatIsNotPositiveDefiniteGivesNone) {
  RotationPrior p;
  Mat3 bad = -Mat3::Identity();
  EXPECT_FALSE(MakeRotationPrior(Mat3::Identity(), bad, 0.0, &p));
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(MakeRotationPrior(Mat3::Identity(), bad, 0.0, &p));
  EXPECT_FALSE(p.enabled);
}

TEST(RotationPrior, ComposedRightMovesThePriorToAnotherSource) {
  RotationPrior p;
  p.enabled = true;
  p.R_target_source = ExpSO3(Vec3(0.0, 0.3, 0.0));
  p.sqrt_information = 2.0 * Mat3::Identity();
  const Mat3 R_source_other = ExpSO3(Vec3(0.1, 0.0, 0.0));
  const RotationPrior q = p.ComposedRight(R_source_other);
  EXPECT_TRUE(q.R_target_source.isApprox(p.R_target_source * R_source_other));
  EXPECT_EQ(q.sqrt_information, p.sqrt_information);
  EXPECT_TRUE(q.enabled);
}

TEST(Observation, OctaveSigmaAndDisparity) {
  EXPECT_DOUBLE_EQ(OctaveSigmaPx(1.2, 0), 1.0);
  EXPECT_DOUBLE_EQ(OctaveSigmaPx(2.0, 3), 8.0);
  // bf (1/z_meas - 1/z): zero at the measured depth, positive when the estimate is farther.
  EXPECT_DOUBLE_EQ(DisparityResidual(40.0, 1.0 / 2.0, 2.0), 0.0);
  EXPECT_NEAR(DisparityResidual(40.0, 1.0 / 2.0, 2.5), 40.0 * (0.5 - 0.4), 1e-12);
  // Its derivative by z is bf / z².
  const double h = 1e-6, z = 1.7;
  const double numeric = (DisparityResidual(40.0, 0.5, z + h) - DisparityResidual(40.0, 0.5, z - h)) / (2 * h);
  EXPECT_NEAR(numeric, 40.0 / (z * z), 1e-5);
}

TEST(Angles, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2), 90.0);
  EXPECT_EQ(DegToRad(30.0), 30.0 * kPi / 180.0);  // the evaluation order the estimators rely on
}

}  // namespace
}  // namespace mmvo
