// The window bundle adjustment's residuals: values against a hand computation, and Ceres'
// automatic Jacobians against central differences, for poses and landmarks around a keyframe.
#include "map/ba_residuals.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>

namespace mmvo {
namespace {

using ba_internal::ParametersToPose;
using ba_internal::PoseToParameters;
using ba_internal::ReprojectionDepthResidual;
using ba_internal::ReprojectionResidual;

struct Case {
  Isometry3 T_kf_origin;
  Vec3 p_origin;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  const Vec3 axes[] = {Vec3(0.1, -0.2, 0.05), Vec3(0.0, 0.0, 0.0), Vec3(1.2, 0.4, -0.8), Vec3(1e-7, 2e-7, 0.0)};
  const Vec3 points[] = {Vec3(0.3, -0.2, 2.0), Vec3(-1.0, 0.5, 3.5), Vec3(0.05, 0.02, 0.8), Vec3(0.5, 0.4, 1.5)};
  for (int i = 0; i < 4; ++i) {
    Isometry3 T = Isometry3::Identity();
    T.linear() = ExpSO3(axes[i]);
    T.translation() = Vec3(0.1 * i, -0.05, 0.2);
    // A point in front of the camera, expressed in the origin.
    cases.push_back({T, T.inverse() * points[i]});
  }
  return cases;
}

// Numeric Jacobians by central differences of the cost function's own residuals.
void NumericJacobians(const ceres::CostFunction& f, double* pose, double* point, int rows, Eigen::MatrixXd* Jp,
                      Eigen::MatrixXd* Jx) {
  const double h = 1e-6;
  Jp->resize(rows, 6);
  Jx->resize(rows, 3);
  double* blocks[2] = {pose, point};
  Eigen::VectorXd rp(rows), rm(rows);
  for (int b = 0; b < 2; ++b) {
    const int n = b == 0 ? 6 : 3;
    for (int k = 0; k < n; ++k) {
      const double keep = blocks[b][k];
      blocks[b][k] = keep + h;
      ASSERT_TRUE(f.Evaluate(blocks, rp.data(), nullptr));
      blocks[b][k] = keep - h;
      ASSERT_TRUE(f.Evaluate(blocks, rm.data(), nullptr));
      blocks[b][k] = keep;
      (b == 0 ? *Jp : *Jx).col(k) = (rp - rm) / (2.0 * h);
    }
  }
}

void ExpectJacobiansMatch(const ceres::CostFunction& f, const Case& c, int rows) {
  double pose[6], point[3] = {c.p_origin.x(), c.p_origin.y(), c.p_origin.z()};
  PoseToParameters(c.T_kf_origin, pose);
  double* blocks[2] = {pose, point};
  Eigen::VectorXd r(rows);
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> Jp(rows, 6);
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Jx(rows, 3);
  double* jacobians[2] = {Jp.data(), Jx.data()};
  ASSERT_TRUE(f.Evaluate(blocks, r.data(), jacobians));
  Eigen::MatrixXd Np, Nx;
  NumericJacobians(f, pose, point, rows, &Np, &Nx);
  const double scale = std::max(1.0, Np.cwiseAbs().maxCoeff());
  EXPECT_LT((Eigen::MatrixXd(Jp) - Np).cwiseAbs().maxCoeff(), 1e-5 * scale) << "pose\n" << Jp << "\n" << Np;
  EXPECT_LT((Eigen::MatrixXd(Jx) - Nx).cwiseAbs().maxCoeff(), 1e-5 * scale) << "point\n" << Jx << "\n" << Nx;
}

TEST(BaResiduals, PoseParametersRoundTrip) {
  for (const Case& c : Cases()) {
    double params[6];
    PoseToParameters(c.T_kf_origin, params);
    EXPECT_TRUE(ParametersToPose(params).isApprox(c.T_kf_origin, 1e-12));
  }
}

TEST(BaResiduals, ValuesAreSigmaScaledPixels) {
  const Case c = Cases()[0];
  const Vec3 p = c.T_kf_origin * c.p_origin;
  const Vec2 m = p.head<2>() / p.z() + Vec2(2.0 / 500.0, -1.0 / 500.0);  // observed 2 px right, 1 px up
  double pose[6], point[3] = {c.p_origin.x(), c.p_origin.y(), c.p_origin.z()};
  PoseToParameters(c.T_kf_origin, pose);
  const double inv_sigma = 1.0 / 1.44;  // octave 2 at scale factor 1.2
  double r[3];
  ASSERT_TRUE(ReprojectionDepthResidual(m, 500.0, inv_sigma, p.z() + 0.1, 40.0)(pose, point, r));
  EXPECT_NEAR(r[0], -2.0 * inv_sigma, 1e-9);
  EXPECT_NEAR(r[1], 1.0 * inv_sigma, 1e-9);
  EXPECT_NEAR(r[2], 40.0 * (1.0 / (p.z() + 0.1) - 1.0 / p.z()) * inv_sigma, 1e-9);
}

TEST(BaResiduals, BehindTheCameraCannotBeEvaluated) {
  const Case c = Cases()[0];
  double pose[6], point[3];
  PoseToParameters(c.T_kf_origin, pose);
  const Vec3 behind = c.T_kf_origin.inverse() * Vec3(0.1, 0.1, -1.0);
  for (int k = 0; k < 3; ++k) point[k] = behind(k);
  double r[3];
  EXPECT_FALSE(ReprojectionResidual(Vec2::Zero(), 500.0, 1.0)(pose, point, r));
  EXPECT_FALSE(ReprojectionDepthResidual(Vec2::Zero(), 500.0, 1.0, 1.0, 40.0)(pose, point, r));
}

TEST(BaResiduals, ReprojectionJacobiansMatchNumeric) {
  for (const Case& c : Cases()) {
    const std::unique_ptr<ceres::CostFunction> f(ReprojectionResidual::Create(Vec2(0.01, -0.02), 517.0, 1.0 / 1.2));
    ExpectJacobiansMatch(*f, c, 2);
  }
}

TEST(BaResiduals, ReprojectionDepthJacobiansMatchNumeric) {
  for (const Case& c : Cases()) {
    const std::unique_ptr<ceres::CostFunction> f(
        ReprojectionDepthResidual::Create(Vec2(0.01, -0.02), 517.0, 1.0 / 1.44, 2.1, 40.0));
    ExpectJacobiansMatch(*f, c, 3);
  }
}

// The solve's analytic Jacobians (the rotation through the right Jacobian of SO(3)), at the same
// poses, including a rotation of nearly 90° and the identity.
TEST(BaResiduals, AnalyticReprojectionJacobiansMatchNumeric) {
  for (const Case& c : Cases()) {
    ba_internal::AnalyticReprojectionCost f(Vec2(0.01, -0.02), 517.0, 1.0 / 1.2);
    ExpectJacobiansMatch(f, c, 2);
  }
}

TEST(BaResiduals, AnalyticReprojectionDepthJacobiansMatchNumeric) {
  for (const Case& c : Cases()) {
    ba_internal::AnalyticReprojectionDepthCost f(Vec2(0.01, -0.02), 517.0, 1.0 / 1.44, 2.1, 40.0);
    ExpectJacobiansMatch(f, c, 3);
  }
}

TEST(BaResiduals, AnalyticAndAutomaticAgree) {
  for (const Case& c : Cases()) {
    double pose[6], point[3] = {c.p_origin.x(), c.p_origin.y(), c.p_origin.z()};
    PoseToParameters(c.T_kf_origin, pose);
    double* blocks[2] = {pose, point};
    const std::unique_ptr<ceres::CostFunction> automatic(
        ReprojectionDepthResidual::Create(Vec2(0.03, 0.01), 525.0, 1.0 / 1.2, 1.9, 40.0));
    ba_internal::AnalyticReprojectionDepthCost analytic(Vec2(0.03, 0.01), 525.0, 1.0 / 1.2, 1.9, 40.0);
    double ra[3], rb[3], Ja[18], Jb[18], Xa[9], Xb[9];
    double* ja[2] = {Ja, Xa};
    double* jb[2] = {Jb, Xb};
    ASSERT_TRUE(automatic->Evaluate(blocks, ra, ja));
    ASSERT_TRUE(analytic.Evaluate(blocks, rb, jb));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ra[k], rb[k], 1e-9);
    for (int k = 0; k < 18; ++k) EXPECT_NEAR(Ja[k], Jb[k], 1e-6 * std::max(1.0, std::abs(Ja[k])));
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(Xa[k], Xb[k], 1e-6 * std::max(1.0, std::abs(Xa[k])));
  }
}

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The background solve's pause while a frame is extracted: a budget per iteration.
TEST(BaResiduals, TheExtractionYieldWaitsItsBudgetPerIteration) {
  std::atomic<int> hold{1};
  ba_internal::ExtractionYield yield(&hold, 30.0);
  Clock::time_point t = Clock::now();
  yield.Wait();
  EXPECT_GE(MsSince(t), 30.0);
  // The budget is spent: until the next iteration, no call waits (100 of them would take 3 s).
  t = Clock::now();
  for (int k = 0; k < 100; ++k) yield.Wait();
  EXPECT_LT(MsSince(t), 30.0);
  yield.NewIteration();
  t = Clock::now();
  yield.Wait();
  EXPECT_GE(MsSince(t), 30.0);
  // Released: no wait, even with a fresh budget.
  hold = 0;
  yield.NewIteration();
  t = Clock::now();
  for (int k = 0; k < 100; ++k) yield.Wait();
  EXPECT_LT(MsSince(t), 30.0);
  // No hold or no budget: never waits.
  hold = 1;
  ba_internal::ExtractionYield none(nullptr, 30.0), zero(&hold, 0.0);
  t = Clock::now();
  for (int k = 0; k < 100; ++k) {
    none.Wait();
    zero.Wait();
  }
  EXPECT_LT(MsSince(t), 30.0);
}

// A cost with a yield waits on it before it evaluates, and evaluates the same.
TEST(BaResiduals, AnEvaluationWaitsOnItsYieldAndGivesTheSameResiduals) {
  const Case c = Cases().front();
  double pose[6], point[3] = {c.p_origin.x(), c.p_origin.y(), c.p_origin.z()};
  PoseToParameters(c.T_kf_origin, pose);
  double* blocks[2] = {pose, point};
  std::atomic<int> hold{1};
  ba_internal::ExtractionYield yield(&hold, 20.0);
  const ba_internal::AnalyticReprojectionDepthCost plain(Vec2(0.03, 0.01), 525.0, 1.0 / 1.2, 1.9, 40.0);
  const ba_internal::AnalyticReprojectionDepthCost waiting(Vec2(0.03, 0.01), 525.0, 1.0 / 1.2, 1.9, 40.0, &yield);
  const ba_internal::AnalyticReprojectionCost waiting2(Vec2(0.03, 0.01), 525.0, 1.0 / 1.2, &yield);
  double ra[3], rb[3], rc[2];
  ASSERT_TRUE(plain.Evaluate(blocks, ra, nullptr));
  Clock::time_point t = Clock::now();
  ASSERT_TRUE(waiting.Evaluate(blocks, rb, nullptr));
  EXPECT_GE(MsSince(t), 20.0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(ra[k], rb[k]);
  yield.NewIteration();
  t = Clock::now();
  ASSERT_TRUE(waiting2.Evaluate(blocks, rc, nullptr));
  EXPECT_GE(MsSince(t), 20.0);
  EXPECT_EQ(rc[0], ra[0]);
  EXPECT_EQ(rc[1], ra[1]);
}

}  // namespace
}  // namespace mmvo
