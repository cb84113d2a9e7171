#include "mmvo/imu/imu_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {

void ImuExtrinsicsOptions::Visit(OptionVisitor& v) {
  v.Field("qw", &qw, "rotation of T_cam_imu, quaternion w");
  v.Field("qx", &qx, "quaternion x");
  v.Field("qy", &qy, "quaternion y");
  v.Field("qz", &qz, "quaternion z");
  v.Field("x_m", &x_m, "translation of T_cam_imu, x [m]", Range::Closed(-1.0, 1.0));
  v.Field("y_m", &y_m, "translation y [m]", Range::Closed(-1.0, 1.0));
  v.Field("z_m", &z_m, "translation z [m]", Range::Closed(-1.0, 1.0));
}

Isometry3 ImuExtrinsicsOptions::T_cam_imu() const { return MakeIsometry(Quat(qw, qx, qy, qz), Vec3(x_m, y_m, z_m)); }

void ImuOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "use IMU samples when the sequence has them");
  v.Field("max_predicted_s", &max_predicted_s, "IMU-predicted time before loss of tracking [s]", Range::NonNegative());
  v.Field("max_gap_s", &max_gap_s, "longest gap between samples the IMU is used across [s]", Range::Positive());
  v.Field("time_offset_s", &time_offset_s, "t_imu = t_cam + time_offset_s [s]");
  v.Field("max_time_offset_s", &max_time_offset_s, "largest accepted |time_offset_s| [s]", Range::NonNegative());
  v.Field("gyro_noise_density", &gyro_noise_density, "gyro white noise [rad/s/sqrt(Hz)]", Range::Positive());
  v.Field("accel_noise_density", &accel_noise_density, "accelerometer white noise [m/s^2/sqrt(Hz)]", Range::Positive());
  v.Field("gyro_random_walk", &gyro_random_walk, "gyro bias random walk [rad/s^2/sqrt(Hz)]", Range::NonNegative());
  v.Field("accel_random_walk", &accel_random_walk, "accelerometer bias random walk [m/s^3/sqrt(Hz)]",
          Range::NonNegative());
  v.Field("max_gyro_rad_s", &max_gyro_rad_s, "gyro range; samples beyond are rejected [rad/s]", Range::Positive());
  v.Field("max_accel_m_s2", &max_accel_m_s2, "accelerometer range; samples beyond are rejected [m/s^2]",
          Range::Positive());
  v.Field("bias_pair_s", &bias_pair_s, "spacing of the frame pairs the gyro bias is estimated from [s]",
          Range::Positive());
  v.Field("bias_window_s", &bias_window_s, "window of the gyro bias estimate [s]", Range::Positive());
  v.Field("bias_min_s", &bias_min_s, "span of pairs before the gyro bias is estimated [s]", Range::NonNegative());
  v.Field("init_spacing_s", &init_spacing_s, "spacing of the frame triples gravity is estimated from [s]",
          Range::Positive());
  v.Field("gravity_window_s", &gravity_window_s, "window of the gravity estimate [s]", Range::Positive());
  v.Field("init_min_s", &init_min_s, "span of triples before gravity is known [s]", Range::NonNegative());
  v.Field("rotation_prior", &rotation_prior, "CME rotation-prior residual from the IMU");
  v.Field("rotation_prior_min_sigma_deg", &rotation_prior_min_sigma_deg,
          "floor of the rotation prior's standard deviation [deg]", Range::Closed(1e-4, 30.0));
  v.Field("gravity_aligned_output", &gravity_aligned_output,
          "write poses in a gravity-aligned origin (z up) from the accelerometer at each anchor");
  v.Field("align_window_s", &align_window_s, "accelerometer window before the anchor frame [s]",
          Range::Closed(0.01, 10.0));
  v.Nested("T_cam_imu", &T_cam_imu);
}

void ImuOptions::Validate() const {
  ImuOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.imu");
  if (std::abs(time_offset_s) > max_time_offset_s) {
    throw ConfigError("tracker.imu.time_offset_s (" + std::to_string(time_offset_s) +
                      " s) is beyond tracker.imu.max_time_offset_s (" + std::to_string(max_time_offset_s) + " s)");
  }
  const double qn = std::sqrt(T_cam_imu.qw * T_cam_imu.qw + T_cam_imu.qx * T_cam_imu.qx + T_cam_imu.qy * T_cam_imu.qy +
                              T_cam_imu.qz * T_cam_imu.qz);
  if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3) {
    throw ConfigError("tracker.imu.T_cam_imu: the quaternion (qw, qx, qy, qz) must have unit norm (it has " +
                      std::to_string(qn) + ")");
  }
  if (bias_min_s > bias_window_s) throw ConfigError("tracker.imu.bias_min_s exceeds tracker.imu.bias_window_s");
  if (bias_pair_s >= bias_window_s)
    throw ConfigError("tracker.imu.bias_pair_s must be below tracker.imu.bias_window_s");
  if (init_min_s > gravity_window_s) throw ConfigError("tracker.imu.init_min_s exceeds tracker.imu.gravity_window_s");
}

void CameraImuOptions::Visit(OptionVisitor& v) {
  v.Field("time_offset_s", &time_offset_s, "t_imu = t_cam + time_offset_s [s]");
  v.Nested("T_cam_imu", &T_cam_imu);
}

bool LoadCameraImu(const std::string& path, CameraImuOptions* out) {
  const std::string text = ReadYamlFile(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["imu"]) return false;
  CameraImuOptions o;
  ApplyYamlText(text, path, VisitOf(&o), "imu");
  ImuOptions check;
  check.T_cam_imu = o.T_cam_imu;
  check.time_offset_s = o.time_offset_s;
  check.max_time_offset_s = 1e9;  // the tracker checks the offset against its own bound
  try {
    check.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": imu: " + e.what());
  }
  *out = o;
  return true;
}

}  // namespace mmvo
