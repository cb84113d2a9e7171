#include "mmvo/imu/preintegration.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "mmvo/synth/imu_sim.h"
#include "mmvo/synth/trajectory.h"

namespace mmvo {
namespace {

const Vec3 kGravity(0.0, 0.0, -kSyntheticGravity_m_s2);

NavState Truth(const SyntheticTrajectory& traj, double t) {
  const TrajectoryState s = traj.State(t);
  NavState n;
  n.R = s.T_world_cam.linear();
  n.p = s.T_world_cam.translation();
  n.v = s.velocity_world_m_s;
  return n;
}

// Integrates ideal samples at `rate` over [t0, t1] (midpoint of each step's two ends).
ImuPreintegration IntegrateIdeal(const SyntheticTrajectory& traj, double t0, double t1, double rate,
                                 const Vec3& bg = Vec3::Zero(), const Vec3& ba = Vec3::Zero()) {
  ImuPreintegration pre(bg, ba);
  const int n = static_cast<int>(std::round((t1 - t0) * rate));
  for (int k = 0; k < n; ++k) {
    const double a = t0 + (t1 - t0) * k / n, b = t0 + (t1 - t0) * (k + 1) / n;
    const ImuSample sa = IdealImuSample(traj, a), sb = IdealImuSample(traj, b);
    pre.Integrate(0.5 * (sa.gyro_rad_s + sb.gyro_rad_s) + bg, 0.5 * (sa.accel_m_s2 + sb.accel_m_s2) + ba, b - a, 2.4e-4,
                  1.5e-3);
  }
  return pre;
}

TEST(ImuPreintegration, ConstantRateIsTheExponential) {
  ImuPreintegration pre;
  const Vec3 w(0.3, -0.2, 0.5);
  for (int k = 0; k < 200; ++k) pre.Integrate(w, Vec3::Zero(), 0.005);
  EXPECT_NEAR(pre.dt(), 1.0, 1e-12);
  EXPECT_LT(LogSO3(pre.dR().transpose() * ExpSO3(w * 1.0)).norm(), 1e-9);
  EXPECT_LT(pre.dv().norm(), 1e-12);
}

TEST(ImuPreintegration, PredictsTheHandheldTrajectory) {
  const SyntheticTrajectory traj(TrajectoryOptions{}, 0.0);
  for (double t0 : {0.0, 3.0, 7.5}) {
    const double t1 = t0 + 1.0;
    const ImuPreintegration pre = IntegrateIdeal(traj, t0, t1, 400.0);
    const NavState pred = pre.Predict(Truth(traj, t0), kGravity, Vec3::Zero(), Vec3::Zero());
    const NavState truth = Truth(traj, t1);
    EXPECT_LT(LogSO3(pred.R.transpose() * truth.R).norm(), 1e-4) << t0;
    EXPECT_LT((pred.v - truth.v).norm(), 2e-3) << t0;
    EXPECT_LT((pred.p - truth.p).norm(), 1e-3) << t0;  // 1 s of dead reckoning
  }
}

TEST(ImuPreintegration, BiasJacobiansPredictReintegration) {
  const SyntheticTrajectory traj(TrajectoryOptions{}, 0.0);
  const Vec3 bg0(0.01, -0.02, 0.005), ba0(0.1, 0.05, -0.08);
  const ImuPreintegration lin = IntegrateIdeal(traj, 2.0, 2.5, 200.0, bg0, ba0);
  const Vec3 dbg(0.002, 0.001, -0.003), dba(0.02, -0.03, 0.01);
  // Samples generated with bias bg0 + dbg, integrated at bg0 + dbg: the truth for the correction.
  ImuPreintegration exact(bg0 + dbg, ba0 + dba);
  {
    const int n = 100;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 + 0.5 * k / n, b = 2.0 + 0.5 * (k + 1) / n;
      const ImuSample sa = IdealImuSample(traj, a), sb = IdealImuSample(traj, b);
      exact.Integrate(0.5 * (sa.gyro_rad_s + sb.gyro_rad_s) + bg0, 0.5 * (sa.accel_m_s2 + sb.accel_m_s2) + ba0, b - a);
    }
  }
  // The same samples integrated at the linearisation bias and corrected by the Jacobians.
  const Mat3 dR = lin.dR(bg0 + dbg);
  const Vec3 dv = lin.dv(bg0 + dbg, ba0 + dba), dp = lin.dp(bg0 + dbg, ba0 + dba);
  EXPECT_LT(LogSO3(dR.transpose() * exact.dR()).norm(), 1e-5);
  EXPECT_LT((dv - exact.dv()).norm(), 1e-4);
  EXPECT_LT((dp - exact.dp()).norm(), 2e-5);
  // And the correction matters: uncorrected deltas are much further off.
  EXPECT_GT(LogSO3(lin.dR().transpose() * exact.dR()).norm(), 1e-3);
  EXPECT_GT((lin.dv() - exact.dv()).norm(), 1e-2);
}

TEST(ImuPreintegration, AppendEqualsOneIntegration) {
  const SyntheticTrajectory traj(TrajectoryOptions{}, 0.0);
  const Vec3 bg(0.003, 0.0, -0.002);
  const ImuPreintegration whole = IntegrateIdeal(traj, 1.0, 1.6, 200.0, bg);
  ImuPreintegration a = IntegrateIdeal(traj, 1.0, 1.3, 200.0, bg);
  const ImuPreintegration b = IntegrateIdeal(traj, 1.3, 1.6, 200.0, bg);
  a.Append(b);
  EXPECT_NEAR(a.dt(), whole.dt(), 1e-12);
  EXPECT_LT(LogSO3(a.dR().transpose() * whole.dR()).norm(), 1e-10);
  EXPECT_LT((a.dv() - whole.dv()).norm(), 1e-10);
  EXPECT_LT((a.dp() - whole.dp()).norm(), 1e-10);
  EXPECT_LT((a.dR_dbg() - whole.dR_dbg()).norm(), 1e-9);
  const Vec3 d(0.01, 0.02, -0.01);
  EXPECT_LT((a.dv(bg + d, Vec3::Zero()) - whole.dv(bg + d, Vec3::Zero())).norm(), 1e-9);
  EXPECT_LT((a.dp(bg + d, Vec3::Zero()) - whole.dp(bg + d, Vec3::Zero())).norm(), 1e-9);
  EXPECT_LT((a.covariance() - whole.covariance()).norm(), 1e-9 * whole.covariance().norm() + 1e-15);
}

TEST(ImuPreintegration, CovarianceIsSymmetricAndGrows) {
  const SyntheticTrajectory traj(TrajectoryOptions{}, 0.0);
  const ImuPreintegration shorter = IntegrateIdeal(traj, 0.0, 0.2, 200.0);
  const ImuPreintegration longer = IntegrateIdeal(traj, 0.0, 1.0, 200.0);
  for (const ImuPreintegration* p : {&shorter, &longer}) {
    EXPECT_LT((p->covariance() - p->covariance().transpose()).norm(), 1e-15);
    const Eigen::SelfAdjointEigenSolver<Mat9> eig(p->covariance());
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-18);
  }
  // Rotation variance grows linearly with time: density^2 * T.
  EXPECT_NEAR(longer.covariance()(0, 0), 2.4e-4 * 2.4e-4 * 1.0, 0.2 * 2.4e-4 * 2.4e-4);
  EXPECT_GT(longer.covariance()(6, 6), 10.0 * shorter.covariance()(6, 6));  // position: ~T^3
}

}  // namespace
}  // namespace mmvo
