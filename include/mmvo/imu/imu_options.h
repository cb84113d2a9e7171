// The `tracker.imu:` section: how the tracker uses gyro and accelerometer samples (src/imu).
//
// Noise densities are continuous-time (Kalibr's convention): white noise [unit/sqrt(Hz)] and bias
// random walk [unit/s/sqrt(Hz)]. Defaults are of a RealSense D435i's BMI055 (its data sheet), with
// margin. The IMU frame is related to the camera by T_cam_imu (p_cam = T_cam_imu * p_imu) and its
// clock by t_imu = t_cam + time_offset_s.
#pragma once

#include <string>

#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"

namespace mmvo {

struct ImuExtrinsicsOptions {
  // T_cam_imu: rotation as a unit quaternion (w, x, y, z) and translation [m].
  double qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;

  void Visit(OptionVisitor& v);
  Isometry3 T_cam_imu() const;
};

struct ImuOptions {
  bool enabled = true;                // use gyro / accelerometer samples when the sequence has them
  double max_predicted_s = 1.5;       // IMU-predicted time before loss of tracking [s]
  double max_gap_s = 0.05;            // a longer gap between samples: the IMU is not used across it [s]
  double time_offset_s = 0.0;         // t_imu = t_cam + time_offset_s [s]
  double max_time_offset_s = 0.2;     // |time_offset_s| above this is a configuration error [s]
  double gyro_noise_density = 3e-3;   // [rad/s/sqrt(Hz)]
  double accel_noise_density = 2e-2;  // [m/s^2/sqrt(Hz)]
  double gyro_random_walk = 2e-5;     // [rad/s^2/sqrt(Hz)]
  double accel_random_walk = 3e-3;    // [m/s^3/sqrt(Hz)]
  double max_gyro_rad_s = 35.0;       // samples beyond this (saturation, spikes) are rejected [rad/s]
  double max_accel_m_s2 = 160.0;      // [m/s^2]
  // Gyro bias from visual rotations: pairs of tracked frames bias_pair_s apart over the last
  // bias_window_s, once there are pairs spanning at least bias_min_s.
  double bias_pair_s = 1.0;    // [s]
  double bias_window_s = 5.0;  // [s]
  double bias_min_s = 2.0;     // [s]
  // Gravity and velocity from visual positions and preintegrated accelerometer: frame triples
  // spaced init_spacing_s apart over the last gravity_window_s; gravity is known once the window
  // spans init_min_s. Until then the IMU gives rotation only (translation: constant velocity).
  double init_spacing_s = 0.3;    // [s]
  double gravity_window_s = 3.0;  // [s]
  double init_min_s = 1.0;        // [s]
  // Output in a gravity-aligned origin: each origin's poses are rotated so that its z axis points
  // up (against gravity) and its x axis is the anchor camera's optical axis made horizontal; gravity
  // from the mean accelerometer over the align_window_s before the anchor frame, each reading
  // rotated into the anchor's frame by the gyro where there is one (accelerometer-only IMUs such as
  // TUM's Kinect suffice). Without accelerometer samples there: a warning, unaligned.
  // CME's rotation-prior residual: the IMU-predicted rotation (chained from the last frame's
  // estimate), weighted by its covariance (the last estimate's, the preintegrated gyro noise and the
  // gyro bias's uncertainty, at least rotation_prior_min_sigma_deg).
  bool rotation_prior = true;
  double rotation_prior_min_sigma_deg = 0.05;  // [deg]
  bool gravity_aligned_output = false;
  double align_window_s = 1.0;     // [s]
  ImuExtrinsicsOptions T_cam_imu;  // section `T_cam_imu:`

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming tracker.imu.<key>
};

// The IMU of a camera rig, as a camera file's optional top-level `imu:` section (next to `camera:`):
//   imu:
//     time_offset_s: 0.0
//     T_cam_imu: {qw: 0, qx: 0, qy: 0, qz: 1, x_m: 0, y_m: 0, z_m: 0}
// Tools apply it to tracker.imu (T_cam_imu, time_offset_s) before the --set overrides.
struct CameraImuOptions {
  double time_offset_s = 0.0;
  ImuExtrinsicsOptions T_cam_imu;

  void Visit(OptionVisitor& v);
};

// The `imu:` section of the camera file at `path`, if it has one (ConfigError naming the file and
// key for a bad one).
bool LoadCameraImu(const std::string& path, CameraImuOptions* out);

}  // namespace mmvo
