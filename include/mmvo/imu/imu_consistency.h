// Cross-checks of the IMU against the camera, for the mistakes a configuration can make that no
// single sample shows: a gyro in deg/s declared as rad/s (or the reverse), an extrinsic rotation
// T_cam_imu that is wrong, an accelerometer in g declared as m/s^2. The InertialEstimator feeds it
// and drops the IMU once it gives a verdict, so that the pose is never worse than vision-only.
//
// Gyro against vision: pairs of visually tracked frames (the estimator feeds consecutive ones and,
// for slow motion, non-overlapping ones 0.5 s apart, each to its own instance) whose visual or gyro
// rotation is at least kMinAngle_rad; a pair disagrees when the two angles differ by more than a factor kMaxAngleRatio
// or (both large enough) their axes by more than kMaxAxisDeg. The verdict comes when kDisagreeing
// of the last kWindow such pairs disagree: one visual glitch or a fast spell with a few saturated
// samples does not make it, and a unit or extrinsic mistake, which every pair shows, is caught a
// few frames in, before its priors have led the tracker far (the factors are gross on purpose: a
// unit is off by 57, a wrong extrinsic by tens of degrees).
// The tracker takes the gyro's rotation as a strong prior from the second frame on, so the first
// frames' visual rotations follow even a wrong gyro: the check against vision catches a wrong
// extrinsic within a few frames, and a unit mistake is caught first by the IMU alone.
// Gyro against accelerometer, from the IMU alone and so before the first frame's prior: over
// windows of kTiltWindow_s, the gyro's rotation must carry one window's mean specific force
// (mostly gravity) onto the next's; a gyro 57 times too large (deg/s declared as rad/s) turns it
// far off. Windows count when the gyro turned at least kMinAngle_rad and both means lie within
// kTiltMaxDynamic_g of 1 g (no strong linear acceleration); the verdict comes when kDisagreeing of
// the last kWindow such windows miss by more than kMaxTiltDeg.
// Accelerometer: the mean magnitude of the specific force over the first kAccelWindow_s of
// samples (handheld motion averages out near 1 g) outside [kMinAccel_g, kMaxAccel_g] g.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "mmvo/core/pose.h"

namespace mmvo {

class ImuConsistency {
 public:
  static constexpr double kMinAngle_rad = 0.05;
  static constexpr double kMaxAngleRatio = 6.0;
  static constexpr double kMaxAxisDeg = 45.0;
  static constexpr int kWindow = 4;
  static constexpr int kDisagreeing = 3;
  // A factor beyond this in kGrossPairs pairs in a row is a unit mistake (57), decided at once: the
  // tracker takes the gyro's rotation as a prior from the second frame on, and each frame with a
  // prior 57 times too large is a pose far off.
  static constexpr double kGrossRatio = 20.0;
  static constexpr int kGrossPairs = 2;
  static constexpr double kTiltWindow_s = 0.1;
  static constexpr double kTiltMaxDynamic_g = 0.3;
  // Good data misses by well under a degree (rendered) to a few (handheld linear acceleration); a
  // gyro 57 times too large by tens of degrees.
  static constexpr double kMaxTiltDeg = 12.0;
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
  // One sample with both gyro [rad/s] and accelerometer [m/s^2], in time order.
  void AddImuSample(double t, const Vec3& gyro_rad_s, const Vec3& accel_m_s2);

  // "" while the IMU agrees with the camera or nothing is decided yet; otherwise what disagrees
  // and its likely cause (a sentence for a warning).
  const std::string& Verdict() const { return verdict_; }

 private:
  struct Pair {
    double visual_rad = 0.0, gyro_rad = 0.0;
    double ratio = 1.0;     // gyro over visual angle, with the offset
    double axis_deg = 0.0;  // -1: an angle too small for its axis to mean anything
    bool disagrees = false;
  };
  void DecideGyro();
  void EndTiltWindow();

  std::deque<Pair> pairs_;
  // The tilt check's current window (start, gyro rotation so far, accelerometer sum) and the last.
  double window_t0_ = 0.0, last_t_ = 0.0;
  bool window_open_ = false;
  Mat3 window_R_ = Mat3::Identity();
  Vec3 window_accel_ = Vec3::Zero();
  int window_n_ = 0;
  bool have_previous_ = false;
  Mat3 previous_R_ = Mat3::Identity();
  Vec3 previous_accel_ = Vec3::Zero();
  std::deque<bool> tilt_misses_;
  std::vector<double> miss_deg_;
  double accel_t0_ = 0.0, accel_sum_ = 0.0;
  int accel_count_ = 0;
  bool accel_decided_ = false;
  std::string verdict_;
};

}  // namespace mmvo
