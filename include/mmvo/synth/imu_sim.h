// IMU simulation along a SyntheticTrajectory.
//
// The IMU frame is the camera frame (identity extrinsics, no lever arm). The gyroscope measures the
// body rate in that frame; the accelerometer the specific force f = R_world_cam^T (a_world -
// g_world) with g_world = (0, 0, -9.81) m/s², so a camera at rest looking horizontally reads about
// (0, -9.81, 0) (camera y points down), as a RealSense D435i does. Each axis gets white noise with
// the given density (sigma per sample = density * sqrt(rate)) and a bias that starts at the
// configured value and, when a random-walk density is set, walks: b_k+1 = b_k + rw * sqrt(dt) * n.
#pragma once

#include <cstdint>

#include "mmvo/core/frame.h"
#include "mmvo/core/options.h"
#include "mmvo/synth/trajectory.h"

namespace mmvo {

constexpr double kSyntheticGravity_m_s2 = 9.81;  // along world -z

struct ImuSimOptions {
  bool enabled = true;                  // produce IMU samples at all
  double rate_hz = 200.0;               // sample rate [Hz]
  double lead_in_s = 1.0;               // the IMU runs this long before the first frame (and 0.1 s after the last) [s]
  bool noise = true;                    // white noise and bias on/off
  double gyro_noise_density = 2.4e-4;   // [rad/s/sqrt(Hz)]
  double accel_noise_density = 1.5e-3;  // [m/s^2/sqrt(Hz)]
  double gyro_bias_x_rad_s = 0.002;     // constant gyro bias, camera x [rad/s]
  double gyro_bias_y_rad_s = -0.0015;   // camera y [rad/s]
  double gyro_bias_z_rad_s = 0.001;     // camera z [rad/s]
  double accel_bias_x_m_s2 = 0.03;      // constant accelerometer bias, camera x [m/s^2]
  double accel_bias_y_m_s2 = -0.02;     // camera y [m/s^2]
  double accel_bias_z_m_s2 = 0.04;      // camera z [m/s^2]
  double gyro_random_walk = 0.0;        // gyro bias random walk [rad/s^2/sqrt(Hz)]; 0 = constant
  double accel_random_walk = 0.0;       // accelerometer bias random walk [m/s^3/sqrt(Hz)]

  void Visit(OptionVisitor& v);
  void Validate() const;
  Vec3 GyroBias() const { return {gyro_bias_x_rad_s, gyro_bias_y_rad_s, gyro_bias_z_rad_s}; }
  Vec3 AccelBias() const { return {accel_bias_x_m_s2, accel_bias_y_m_s2, accel_bias_z_m_s2}; }
};

// Noise-free gyro and accelerometer readings at time t.
ImuSample IdealImuSample(const SyntheticTrajectory& trajectory, double t_s);

// Samples at t_begin + k / rate (stamps rounded to microseconds) up to t_end inclusive, with noise
// and bias unless options.noise is false. Deterministic for a given seed. Empty when !enabled.
ImuSamples SimulateImu(const SyntheticTrajectory& trajectory, double t_begin_s, double t_end_s,
                       const ImuSimOptions& options, uint32_t seed);

}  // namespace mmvo
