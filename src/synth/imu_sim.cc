#include "mmvo/synth/imu_sim.h"

#include <cmath>
#include <random>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

namespace {

template <typename Normal, typename Rng>
Vec3 NormalVec3(Normal& normal, Rng& rng) {
  const double z = normal(rng);
  const double y = normal(rng);
  const double x = normal(rng);
  return Vec3(x, y, z);
}

}  // namespace

void ImuSimOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "simulate an IMU");
  v.Field("rate_hz", &rate_hz, "IMU sample rate [Hz]", Range::Closed(10.0, 2000.0));
  v.Field("lead_in_s", &lead_in_s, "IMU samples before the first frame [s]", Range::Closed(0.0, 60.0));
  v.Field("noise", &noise, "white noise and bias on/off");
  v.Field("gyro_noise_density", &gyro_noise_density, "gyro white noise [rad/s/sqrt(Hz)]", Range::NonNegative());
  v.Field("accel_noise_density", &accel_noise_density, "accelerometer white noise [m/s^2/sqrt(Hz)]",
          Range::NonNegative());
  v.Field("gyro_bias_x_rad_s", &gyro_bias_x_rad_s, "gyro bias, camera x [rad/s]");
  v.Field("gyro_bias_y_rad_s", &gyro_bias_y_rad_s, "gyro bias, camera y [rad/s]");
  v.Field("gyro_bias_z_rad_s", &gyro_bias_z_rad_s, "gyro bias, camera z [rad/s]");
  v.Field("accel_bias_x_m_s2", &accel_bias_x_m_s2, "accelerometer bias, camera x [m/s^2]");
  v.Field("accel_bias_y_m_s2", &accel_bias_y_m_s2, "accelerometer bias, camera y [m/s^2]");
  v.Field("accel_bias_z_m_s2", &accel_bias_z_m_s2, "accelerometer bias, camera z [m/s^2]");
  v.Field("gyro_random_walk", &gyro_random_walk, "gyro bias random walk [rad/s^2/sqrt(Hz)]", Range::Closed(0.0, 0.01));
  v.Field("accel_random_walk", &accel_random_walk, "accelerometer bias random walk [m/s^3/sqrt(Hz)]",
          Range::Closed(0.0, 0.1));
}

void ImuSimOptions::Validate() const {
  ImuSimOptions copy = *this;
  CheckRanges(VisitOf(&copy), "imu");
}

ImuSample IdealImuSample(const SyntheticTrajectory& trajectory, double t_s) {
  const TrajectoryState s = trajectory.State(t_s);
  const Vec3 g_world(0.0, 0.0, -kSyntheticGravity_m_s2);
  ImuSample sample;
  sample.timestamp_s = t_s;
  sample.gyro_rad_s = s.angular_velocity_cam_rad_s;
  sample.accel_m_s2 = s.T_world_cam.linear().transpose() * (s.acceleration_world_m_s2 - g_world);
  sample.has_gyro = sample.has_accel = true;
  return sample;
}

ImuSamples SimulateImu(const SyntheticTrajectory& trajectory, double t_begin_s, double t_end_s,
                       const ImuSimOptions& options, uint32_t seed) {
  options.Validate();
  ImuSamples out;
  if (!options.enabled || !(t_end_s >= t_begin_s)) return out;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double gyro_sigma = options.gyro_noise_density * std::sqrt(options.rate_hz);
  const double accel_sigma = options.accel_noise_density * std::sqrt(options.rate_hz);
  // The bias walk draws from its own stream, so a sequence without it keeps its noise samples.
  std::mt19937 walk_rng(seed ^ 0x9e3779b9u);
  const double step = std::sqrt(1.0 / options.rate_hz);
  Vec3 gyro_bias = options.GyroBias(), accel_bias = options.AccelBias();
  const bool walks = options.gyro_random_walk > 0.0 || options.accel_random_walk > 0.0;
  const auto n = static_cast<long>(std::floor((t_end_s - t_begin_s) * options.rate_hz + 1e-9));
  out.reserve(n + 1);
  for (long k = 0; k <= n; ++k) {
    const double t = t_begin_s + std::round(k * 1e6 / options.rate_hz) * 1e-6;
    ImuSample s = IdealImuSample(trajectory, t);
    if (options.noise) {
      // One draw per statement, z first: the same numbers with every compiler (argument order
      // is unspecified), in the order GCC gave the sequences made before.
      const Vec3 ng = NormalVec3(normal, rng);
      const Vec3 na = NormalVec3(normal, rng);
      s.gyro_rad_s += gyro_bias + gyro_sigma * ng;
      s.accel_m_s2 += accel_bias + accel_sigma * na;
      if (walks) {
        const Vec3 wg = NormalVec3(normal, walk_rng);
        const Vec3 wa = NormalVec3(normal, walk_rng);
        gyro_bias += options.gyro_random_walk * step * wg;
        accel_bias += options.accel_random_walk * step * wa;
      }
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace mmvo
