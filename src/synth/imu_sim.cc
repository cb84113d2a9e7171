#include "mmvo/synth/imu_sim.h"

#include <cmath>
#include <random>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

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
  v.Field("noise", &noise, "white noise and bias on/off");
  v.Field("gyro_noise_density", &gyro_noise_density, "gyro white noise [rad/s/sqrt(Hz)]",
          Range::NonNegative());
  v.Field("accel_noise_density", &accel_noise_density, "accelerometer white noise [m/s^2/sqrt(Hz)]",
          Range::NonNegative());
  v.Field("gyro_bias_x_rad_s", &gyro_bias_x_rad_s, "gyro bias, camera x [rad/s]");
  v.Field("gyro_bias_y_rad_s", &gyro_bias_y_rad_s, "gyro bias, camera y [rad/s]");
  v.Field("gyro_bias_z_rad_s", &gyro_bias_z_rad_s, "gyro bias, camera z [rad/s]");
  v.Field("accel_bias_x_m_s2", &accel_bias_x_m_s2, "accelerometer bias, camera x [m/s^2]");
  v.Field("accel_bias_y_m_s2", &accel_bias_y_m_s2, "accelerometer bias, camera y [m/s^2]");
  v.Field("accel_bias_z_m_s2", &accel_bias_z_m_s2, "accelerometer bias, camera z [m/s^2]");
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
      s.gyro_rad_s += options.GyroBias() + gyro_sigma * ng;
      s.accel_m_s2 += options.AccelBias() + accel_sigma * na;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace mmvo
