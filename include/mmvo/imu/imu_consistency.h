// Cross-checks of the IMU against the camera, for the mistakes a configuration can make that no
// single sample shows: a gyro in deg/s declared as rad/s (or the reverse), an extrinsic rotation
// T_cam_imu that is wrong, an accelerometer in g declared as m/s^2. The InertialEstimator feeds it
// and drops the IMU once it gives a verdict, so that the pose is never worse than vision-only.
//
// Gyro: independent pairs of visually tracked frames (at least kPairSpacing_s apart, none
// overlapping) whose visual or gyro rotation is at least kMinAngle_rad; a pair disagrees when the
// two angles differ by more than a factor kMaxAngleRatio or (both large enough) their axes by more
// than kMaxAxisDeg. The verdict comes when kDisagreeing of the last kWindow such pairs disagree:
// one visual glitch or a fast spell with a few saturated samples does not make it.
// Accelerometer: the mean magnitude of the specific force over the first kAccelWindow_s of
// samples (handheld motion averages out near 1 g) outside [kMinAccel_g, kMaxAccel_g] g.
#pragma once

#include <deque>
#include <string>

#include "mmvo/core/pose.h"

namespace mmvo {

class ImuConsistency {
 public:
  static constexpr double kPairSpacing_s = 0.2;
  static constexpr double kMinAngle_rad = 0.1;
  static constexpr double kMaxAngleRatio = 2.5;
  static constexpr double kMaxAxisDeg = 40.0;
  static constexpr int kWindow = 6;
  static constexpr int kDisagreeing = 5;
  static constexpr double kAccelWindow_s = 2.0;
  static constexpr int kMinAccelSamples = 20;
  static constexpr double kMinAccel_g = 0.5;
  static constexpr double kMaxAccel_g = 2.0;

  // One pair of visually tracked frames: the IMU body's rotation between them as vision measured it
  // (through T_cam_imu) and as the gyro integrated it, both in the IMU frame of the first frame.
  // False when the pair is not informative (too small a rotation).
  bool AddRotationPair(const Mat3& R_visual, const Mat3& R_gyro);
  // One accelerometer sample's specific force magnitude [m/s^2] at IMU time t.
  void AddAccelMagnitude(double t, double norm_m_s2);

  // "" while the IMU agrees with the camera or nothing is decided yet; otherwise what disagrees
  // and its likely cause (a sentence for a warning).
  const std::string& Verdict() const { return verdict_; }

 private:
  struct Pair {
    double visual_rad = 0.0, gyro_rad = 0.0;
    double axis_deg = 0.0;  // -1: an angle too small for its axis to mean anything
    bool disagrees = false;
  };
  void DecideGyro();

  std::deque<Pair> pairs_;
  double accel_t0_ = 0.0, accel_sum_ = 0.0;
  int accel_count_ = 0;
  bool accel_decided_ = false;
  std::string verdict_;
};

}  // namespace mmvo
