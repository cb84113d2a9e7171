// Analytic vs numeric Jacobians of every CME residual block, and the residuals' basic geometry.
#include "estimation/cme_residuals.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "common/test_support.h"

namespace mmvo {
namespace {

using cme_internal::Block;
using cme_internal::Mat26;
using cme_internal::Vec6;

Isometry3 RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // One draw per statement (argument order is unspecified in C++), in GCC's order: the same poses
  // with every compiler.
  auto vec = [&] {
    const double z = u(*rng);
    const double y = u(*rng);
    return Vec3(u(*rng), y, z);
  };
  const Vec3 axis = vec().normalized();
  const Vec3 t = 0.2 * vec();
  return MakeIsometry(Quat(Eigen::AngleAxisd(0.3 * u(*rng), axis)), t);
}

Vec3 RandomPoint(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(1.0, 5.0);
  const double pz = z(*rng);
  const double py = 0.8 * u(*rng);
  return Vec3(u(*rng), py, pz);
}

Vec2 RandomPixel(std::mt19937* rng) {
  std::uniform_real_distribution<double> x(20.0, 620.0), y(20.0, 460.0);
  const double v = y(*rng);
  return Vec2(x(*rng), v);
}

// Central differences of the block residual over the left perturbation, h = 1e-6.
Mat26 NumericJacobian(const std::function<Block(const Isometry3&)>& f, const Isometry3& T, int dim) {
  Mat26 J = Mat26::Zero();
  const double h = 1e-6;
  for (int d = 0; d < 6; ++d) {
    Vec6 xi = Vec6::Zero();
    xi(d) = h;
    const Block plus = f(cme_internal::Retract(xi, T));
    const Block minus = f(cme_internal::Retract(-xi, T));
    EXPECT_TRUE(plus.valid && minus.valid);
    J.col(d).head(dim) = (plus.r.head(dim) - minus.r.head(dim)) / (2.0 * h);
  }
  return J;
}

double RelativeError(const Mat26& analytic, const Mat26& numeric) {
  return (analytic - numeric).norm() / std::max(analytic.norm(), 1e-12);
}

TEST(CmeResiduals, PointJacobianMatchesCentralDifferences) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::mt19937 rng(1);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Isometry3 T = RandomPose(&rng);
    const Vec2 pixel = RandomPixel(&rng);
    const auto pt = cme_internal::PreparePoint(cam, RandomPoint(&rng), pixel);
    auto f = [&](const Isometry3& X) { return cme_internal::PointBlock(pt, X, 516.9, false); };
    const Block b = cme_internal::PointBlock(pt, T, 516.9, true);
    ASSERT_TRUE(b.valid);
    ASSERT_EQ(b.dim, 2);
    worst = std::max(worst, RelativeError(b.J, NumericJacobian(f, T, 2)));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(CmeResiduals, DepthJacobianMatchesCentralDifferences) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> z(0.8, 4.0);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Isometry3 T = RandomPose(&rng);
    const Vec2 pixel = RandomPixel(&rng);
    const auto pt = cme_internal::PreparePoint(cam, RandomPoint(&rng), pixel);
    const double z_meas = z(rng);
    auto f = [&](const Isometry3& X) { return cme_internal::DepthBlock(pt, z_meas, X, 40.0, false); };
    const Block b = cme_internal::DepthBlock(pt, z_meas, T, 40.0, true);
    ASSERT_TRUE(b.valid);
    ASSERT_EQ(b.dim, 1);
    worst = std::max(worst, RelativeError(b.J, NumericJacobian(f, T, 1)));
  }
  EXPECT_LT(worst, 1e-5);
  // Zero when the measured depth is the transformed point's; no block without a measurement.
  const auto pt = cme_internal::PreparePoint(cam, Vec3(0.1, -0.2, 2.0), Vec2(300, 200));
  EXPECT_NEAR(cme_internal::DepthBlock(pt, 2.0, Isometry3::Identity(), 40.0, false).r(0), 0.0, 1e-12);
  EXPECT_NEAR(cme_internal::DepthBlock(pt, 1.0, Isometry3::Identity(), 40.0, false).r(0), 20.0, 1e-9);  // 40 (1 - 1/2)
  EXPECT_FALSE(cme_internal::DepthBlock(pt, 0.0, Isometry3::Identity(), 40.0, false).valid);
}

cme_internal::PreparedLine RandomLine(const PinholeCamera& cam, std::mt19937* rng) {
  LineCorrespondence c;
  c.start_source = RandomPoint(rng);
  c.end_source = RandomPoint(rng);
  do {
    c.start_px = RandomPixel(rng);
    c.end_px = RandomPixel(rng);
  } while ((c.start_px - c.end_px).norm() < 30.0);
  cme_internal::PreparedLine l;
  EXPECT_TRUE(cme_internal::PrepareLine(cam, c, &l));
  return l;
}

TEST(CmeResiduals, LineDistanceJacobianMatchesCentralDifferences) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::mt19937 rng(2);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Isometry3 T = RandomPose(&rng);
    const auto ln = RandomLine(cam, &rng);
    auto f = [&](const Isometry3& X) { return cme_internal::LineDistanceBlock(ln, X, 516.9, false); };
    const Block b = cme_internal::LineDistanceBlock(ln, T, 516.9, true);
    ASSERT_TRUE(b.valid);
    ASSERT_EQ(b.dim, 2);
    worst = std::max(worst, RelativeError(b.J, NumericJacobian(f, T, 2)));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(CmeResiduals, LineOrientationJacobianMatchesCentralDifferences) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Isometry3 T = RandomPose(&rng);
    const auto ln = RandomLine(cam, &rng);
    auto f = [&](const Isometry3& X) { return cme_internal::LineOrientationBlock(ln, X, 516.9, false); };
    const Block b = cme_internal::LineOrientationBlock(ln, T, 516.9, true);
    ASSERT_TRUE(b.valid);
    ASSERT_EQ(b.dim, 1);
    EXPECT_EQ(b.J.row(1).norm(), 0.0);
    worst = std::max(worst, RelativeError(b.J, NumericJacobian(f, T, 1)));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(CmeResiduals, RetractIsLeftPerturbationInTargetFrame) {
  std::mt19937 rng(4);
  const Isometry3 T = RandomPose(&rng);
  const Vec3 X = RandomPoint(&rng);
  Vec6 xi;
  xi << 0.01, -0.02, 0.03, 0.05, -0.04, 0.02;
  const Vec3 expected = ExpSO3(xi.tail<3>()) * (T * X) + xi.head<3>();
  EXPECT_LT((cme_internal::Retract(xi, T) * X - expected).norm(), 1e-12);
}

// Residuals vanish at the true pose even with distortion, and the line distance ignores where the
// current segment's endpoints lie along the line.
TEST(CmeResiduals, ZeroAtTruthAndInvariantToEndpointSliding) {
  const PinholeCamera cam(test::TumFr1Camera());
  const Isometry3 T = MakeIsometry(Quat(Eigen::AngleAxisd(0.1, Vec3(0, 1, 0))), Vec3(0.05, 0.0, 0.1));
  const Vec3 X(0.4, -0.3, 2.5);
  Vec2 px;
  ASSERT_TRUE(cam.Project(T * X, &px));
  const auto pt = cme_internal::PreparePoint(cam, X, px);
  EXPECT_LT(cme_internal::PointBlock(pt, T, 516.9, false).r.norm(), 1e-6);

  const Vec3 P(-0.5, 0.2, 2.0), Q(0.6, 0.35, 3.0);
  LineCorrespondence c;
  c.start_source = P;
  c.end_source = Q;
  ASSERT_TRUE(cam.Project(T * (P + 0.2 * (Q - P)), &c.start_px));  // current segment: a sub-segment
  ASSERT_TRUE(cam.Project(T * (P + 0.7 * (Q - P)), &c.end_px));
  cme_internal::PreparedLine ln;
  ASSERT_TRUE(cme_internal::PrepareLine(cam, c, &ln));
  EXPECT_LT(cme_internal::LineDistanceBlock(ln, T, 516.9, false).r.norm(), 1e-6);
  EXPECT_LT(std::abs(cme_internal::LineOrientationBlock(ln, T, 516.9, false).r(0)), 1e-6);
  // A 1-degree rotation about the optical axis is visible in both line terms.
  const Isometry3 R = MakeIsometry(Quat(Eigen::AngleAxisd(M_PI / 180.0, Vec3(0, 0, 1))), Vec3::Zero()) * T;
  EXPECT_GT(cme_internal::LineDistanceBlock(ln, R, 516.9, false).r.norm(), 1.0);
  EXPECT_GT(std::abs(cme_internal::LineOrientationBlock(ln, R, 516.9, false).r(0)), 0.5);
}

TEST(CmeResiduals, BehindCameraAndDegenerateSegmentsAreFlagged) {
  const PinholeCamera cam(test::TumFr1Camera());
  const auto pt = cme_internal::PreparePoint(cam, Vec3(0, 0, -1.0), Vec2(300, 200));
  EXPECT_FALSE(cme_internal::PointBlock(pt, Isometry3::Identity(), 516.9, true).valid);
  LineCorrespondence c;
  c.start_px = c.end_px = Vec2(100, 100);
  cme_internal::PreparedLine ln;
  EXPECT_FALSE(cme_internal::PrepareLine(cam, c, &ln));
}

}  // namespace
}  // namespace mmvo
