// Sensor data types: an RGB-D frame and IMU samples.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/core/pose.h"

namespace mmvo {

// One registered colour + depth pair. Depth is kept raw (16-bit units) with its scale, so that
// nothing is converted unless a stage needs metres.
struct RgbdFrame {
  int index = -1;                  // position in the sequence, 0-based (after association)
  double timestamp_s = 0.0;        // colour image timestamp [s]
  double depth_timestamp_s = 0.0;  // depth image timestamp [s]
  cv::Mat color;                   // CV_8UC3, BGR
  cv::Mat depth_raw;               // CV_16UC1, 0 = no measurement; same size as `color`
  double depth_scale = 5000.0;     // raw units per metre
  std::string color_path;          // for messages; may be empty for synthetic frames

  // Depth at pixel (u, v) in metres, 0 when missing or out of the image.
  double DepthAt(int u, int v) const {
    if (u < 0 || v < 0 || u >= depth_raw.cols || v >= depth_raw.rows) return 0.0;
    return depth_raw.at<uint16_t>(v, u) / depth_scale;
  }
  // The whole depth image in metres (CV_32FC1, 0 where missing).
  cv::Mat DepthMeters() const;
};

// One IMU measurement. Either part may be missing (separate gyro / accelerometer streams).
struct ImuSample {
  double timestamp_s = 0.0;
  Vec3 gyro_rad_s = Vec3::Zero();  // angular rate in the IMU frame [rad/s]
  Vec3 accel_m_s2 = Vec3::Zero();  // specific force in the IMU frame [m/s^2]
  bool has_gyro = false;
  bool has_accel = false;
};

using ImuSamples = std::vector<ImuSample>;

}  // namespace mmvo
