// What the IMU did over a run, as the tracker reports it (FrameProcessor::Imu()).
#pragma once

#include <string>

#include "mmvo/core/pose.h"

namespace mmvo {

struct ImuStreamCounts {
  int accepted = 0;
  int rejected_order = 0;      // stamp not after the previous sample's
  int rejected_nonfinite = 0;  // NaN or inf in a stamp or reading
  int rejected_range = 0;      // beyond max_gyro_rad_s / max_accel_m_s2 (saturation, spikes)
  int accel_only = 0;          // without gyro (e.g. TUM accelerometer.txt): kept for gravity only
  int gaps = 0;                // intervals the IMU could not bridge (gap, or not yet / no longer there)

  int Rejected() const { return rejected_order + rejected_nonfinite + rejected_range; }
};

struct ImuStatus {
  bool used = false;  // at least one frame got an IMU prior or prediction
  ImuStreamCounts samples;
  int frames_with_imu = 0;         // frames whose interval the IMU covered
  int predicted_frames = 0;        // frames whose pose came from the IMU alone (vision failed)
  Vec3 gyro_bias = Vec3::Zero();   // [rad/s], IMU frame
  Vec3 accel_bias = Vec3::Zero();  // [m/s^2], IMU frame (once gravity is known)
  bool gyro_bias_estimated = false;
  bool gravity_known = false;
  Vec3 gravity_in_origin = Vec3::Zero();  // unit vector, current origin (camera frame of its anchor)
  double init_time_s = -1.0;              // camera time at which gravity became known (-1: never)
  // The cross-checks against vision (imu/imu_consistency.h) found the IMU inconsistent with the
  // camera and the run went on without it; `dropped_reason` names the likely cause.
  bool dropped = false;
  std::string dropped_reason;
};

}  // namespace mmvo
