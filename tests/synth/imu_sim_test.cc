#include "mmvo/synth/imu_sim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SyntheticTrajectory Make(const std::string& type) {
  TrajectoryOptions o;
  o.type = type;
  return SyntheticTrajectory(o, 1000.0);
}

ImuSimOptions NoiseFree(double rate_hz = 200.0) {
  ImuSimOptions o;
  o.noise = false;
  o.rate_hz = rate_hz;
  return o;
}

class ImuBoth : public ::testing::TestWithParam<std::string> {};

TEST_P(ImuBoth, IntegratedGyroMatchesGroundTruthRotation) {
  const SyntheticTrajectory traj = Make(GetParam());
  for (double t0 : {1000.0, 1013.3, 1047.9}) {
    const ImuSamples imu = SimulateImu(traj, t0, t0 + 1.0, NoiseFree(), 1);
    ASSERT_EQ(imu.size(), 201u);
    // Midpoint rule between consecutive samples, composed on the right (body-frame rates).
    Mat3 R = Mat3::Identity();
    for (size_t k = 0; k + 1 < imu.size(); ++k) {
      const double dt = imu[k + 1].timestamp_s - imu[k].timestamp_s;
      R = R * ExpSO3(0.5 * (imu[k].gyro_rad_s + imu[k + 1].gyro_rad_s) * dt);
    }
    const Mat3 R_gt = traj.Pose(t0).linear().transpose() * traj.Pose(t0 + 1.0).linear();
    const double total = LogSO3(R_gt).norm();
    const double error = LogSO3(R.transpose() * R_gt).norm();
    std::cout << GetParam() << " t0=" << t0 << ": rotation over 1 s " << total / kDeg << " deg, gyro integration error "
              << error / kDeg << " deg\n";
    EXPECT_GT(total, 5 * kDeg);  // the test has something to integrate
    EXPECT_LT(error, 0.02 * kDeg);
  }
}

TEST_P(ImuBoth, AccelerometerIsSecondDerivativeMinusGravityInCameraFrame) {
  const SyntheticTrajectory traj = Make(GetParam());
  const double h = 1e-3;
  for (const ImuSample& s : SimulateImu(traj, 1000.0, 1010.0, NoiseFree(50.0), 1)) {
    const double t = s.timestamp_s;
    const Vec3 a =
        (traj.Pose(t + h).translation() - 2 * traj.Pose(t).translation() + traj.Pose(t - h).translation()) / (h * h);
    const Vec3 expected = traj.Pose(t).linear().transpose() * (a + Vec3(0, 0, kSyntheticGravity_m_s2));
    ASSERT_LT((s.accel_m_s2 - expected).norm(), 1e-4) << "t=" << t;
    ASSERT_TRUE(s.has_gyro && s.has_accel);
  }
}

INSTANTIATE_TEST_SUITE_P(Synth, ImuBoth, ::testing::Values("handheld", "planar"));

TEST(ImuSim, PlanarAccelerometerShowsGravityAlongCameraMinusY) {
  // The planar camera's y axis points down, so gravity's reaction reads -9.81 on y.
  const SyntheticTrajectory traj = Make("planar");
  double sum_y = 0.0;
  const ImuSamples imu = SimulateImu(traj, 1000.0, 1020.0, NoiseFree(), 1);
  for (const ImuSample& s : imu) sum_y += s.accel_m_s2.y();
  EXPECT_NEAR(sum_y / imu.size(), -kSyntheticGravity_m_s2, 1e-9);
}

TEST(ImuSim, NoiseAndBiasHaveTheConfiguredStatistics) {
  const SyntheticTrajectory traj = Make("handheld");
  ImuSimOptions o;
  o.rate_hz = 400.0;
  const ImuSamples noisy = SimulateImu(traj, 1000.0, 1050.0, o, 7);
  const ImuSamples clean = SimulateImu(traj, 1000.0, 1050.0, NoiseFree(400.0), 7);
  ASSERT_EQ(noisy.size(), clean.size());
  Vec3 mean_g = Vec3::Zero(), mean_a = Vec3::Zero();
  for (size_t i = 0; i < noisy.size(); ++i) {
    mean_g += noisy[i].gyro_rad_s - clean[i].gyro_rad_s;
    mean_a += noisy[i].accel_m_s2 - clean[i].accel_m_s2;
  }
  const double n = static_cast<double>(noisy.size());
  mean_g /= n;
  mean_a /= n;
  double var_g = 0.0, var_a = 0.0;
  for (size_t i = 0; i < noisy.size(); ++i) {
    var_g += (noisy[i].gyro_rad_s - clean[i].gyro_rad_s - mean_g).squaredNorm();
    var_a += (noisy[i].accel_m_s2 - clean[i].accel_m_s2 - mean_a).squaredNorm();
  }
  const double sigma_g = std::sqrt(var_g / (3 * n)), sigma_a = std::sqrt(var_a / (3 * n));
  const double want_g = o.gyro_noise_density * std::sqrt(o.rate_hz);
  const double want_a = o.accel_noise_density * std::sqrt(o.rate_hz);
  EXPECT_NEAR(sigma_g, want_g, 0.05 * want_g);
  EXPECT_NEAR(sigma_a, want_a, 0.05 * want_a);
  // The mean of n samples estimates the bias to sigma / sqrt(n); allow 5 of those.
  EXPECT_LT((mean_g - o.GyroBias()).cwiseAbs().maxCoeff(), 5 * want_g / std::sqrt(n));
  EXPECT_LT((mean_a - o.AccelBias()).cwiseAbs().maxCoeff(), 5 * want_a / std::sqrt(n));
}

TEST(ImuSim, BiasRandomWalkGrowsWithTheSquareRootOfTime) {
  // Over T seconds each bias axis wanders by rw * sqrt(T) (standard deviation). Measured over many
  // seeds on the noise-free trajectory so that white noise averages out of 1 s windows.
  const SyntheticTrajectory traj = Make("handheld");
  ImuSimOptions o;
  o.rate_hz = 200.0;
  o.gyro_noise_density = 0.0;
  o.accel_noise_density = 0.0;
  o.gyro_random_walk = 2e-4;
  o.accel_random_walk = 3e-3;
  const double T = 16.0;
  double sum_g = 0.0, sum_a = 0.0;
  int axes = 0;
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    const ImuSamples noisy = SimulateImu(traj, 1000.0, 1000.0 + T, o, seed);
    const ImuSample clean = IdealImuSample(traj, noisy.back().timestamp_s);
    const Vec3 dg = noisy.back().gyro_rad_s - clean.gyro_rad_s - o.GyroBias();
    const Vec3 da = noisy.back().accel_m_s2 - clean.accel_m_s2 - o.AccelBias();
    sum_g += dg.squaredNorm();
    sum_a += da.squaredNorm();
    axes += 3;
  }
  const double sigma_g = std::sqrt(sum_g / axes), sigma_a = std::sqrt(sum_a / axes);
  std::cout << "bias walk after " << T << " s: gyro " << sigma_g << " rad/s (expected "
            << o.gyro_random_walk * std::sqrt(T) << "), accel " << sigma_a << " m/s^2 (expected "
            << o.accel_random_walk * std::sqrt(T) << ")\n";
  // 120 draws: the sample deviation is within about 20 % of the true one.
  EXPECT_NEAR(sigma_g, o.gyro_random_walk * std::sqrt(T), 0.2 * o.gyro_random_walk * std::sqrt(T));
  EXPECT_NEAR(sigma_a, o.accel_random_walk * std::sqrt(T), 0.2 * o.accel_random_walk * std::sqrt(T));
  // Without a walk the white-noise samples are the ones a sequence had before walks existed.
  ImuSimOptions plain;
  const ImuSamples a = SimulateImu(traj, 1000.0, 1001.0, plain, 5);
  plain.gyro_random_walk = 1e-4;
  const ImuSamples b = SimulateImu(traj, 1000.0, 1001.0, plain, 5);
  EXPECT_EQ(a.front().gyro_rad_s, b.front().gyro_rad_s);
  EXPECT_NE(a.back().gyro_rad_s, b.back().gyro_rad_s);
}

TEST(ImuSim, StampsAreRegularAndDeterministic) {
  const SyntheticTrajectory traj = Make("handheld");
  ImuSimOptions o;
  const ImuSamples a = SimulateImu(traj, 999.9, 1002.0, o, 3);
  const ImuSamples b = SimulateImu(traj, 999.9, 1002.0, o, 3);
  const ImuSamples c = SimulateImu(traj, 999.9, 1002.0, o, 4);
  ASSERT_EQ(a.size(), 421u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].timestamp_s, 999.9 + i * 0.005, 1e-9);
    EXPECT_EQ(a[i].gyro_rad_s, b[i].gyro_rad_s);
    EXPECT_EQ(a[i].accel_m_s2, b[i].accel_m_s2);
  }
  EXPECT_NE(a[10].gyro_rad_s, c[10].gyro_rad_s);
  o.enabled = false;
  EXPECT_TRUE(SimulateImu(traj, 999.9, 1002.0, o, 3).empty());
}

TEST(ImuSim, BadRateNamesTheKey) {
  ImuSimOptions o;
  o.rate_hz = 1.0;
  try {
    o.Validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rate_hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
