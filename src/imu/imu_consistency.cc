#include "mmvo/imu/imu_consistency.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mmvo/core/text_output.h"

namespace mmvo {

namespace {

constexpr double kGravity_m_s2 = 9.81;
constexpr double kRadToDeg = 180.0 / M_PI;

Vec3 RotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

bool ImuConsistency::AddRotationPair(const Mat3& R_visual, const Mat3& R_gyro) {
  if (!verdict_.empty()) return false;
  const Vec3 v = RotationVector(R_visual), g = RotationVector(R_gyro);
  Pair p;
  p.visual_rad = v.norm();
  p.gyro_rad = g.norm();
  if (std::max(p.visual_rad, p.gyro_rad) < kMinAngle_rad) return false;
  // A small offset keeps a near-zero angle from making any ratio huge.
  const double ratio = (p.gyro_rad + 0.02) / (p.visual_rad + 0.02);
  p.axis_deg = -1.0;
  if (std::min(p.visual_rad, p.gyro_rad) >= 0.5 * kMinAngle_rad) {
    p.axis_deg = std::acos(std::clamp(v.normalized().dot(g.normalized()), -1.0, 1.0)) * kRadToDeg;
  }
  p.disagrees = ratio > kMaxAngleRatio || ratio < 1.0 / kMaxAngleRatio || p.axis_deg > kMaxAxisDeg;
  pairs_.push_back(p);
  if (static_cast<int>(pairs_.size()) > kWindow) pairs_.pop_front();
  DecideGyro();
  return true;
}

void ImuConsistency::DecideGyro() {
  const int disagreeing = static_cast<int>(std::count_if(pairs_.begin(), pairs_.end(), [](const Pair& p) {
    return p.disagrees;
  }));
  if (disagreeing < kDisagreeing) return;
  std::vector<double> ratios, axes;
  for (const Pair& p : pairs_) {
    if (!p.disagrees) continue;
    ratios.push_back((p.gyro_rad + 1e-9) / (p.visual_rad + 1e-9));
    if (p.axis_deg >= 0.0) axes.push_back(p.axis_deg);
  }
  const double ratio = Median(ratios);
  const std::string counted = std::to_string(disagreeing) + " of the last " + std::to_string(pairs_.size()) +
                              " checked frame pairs";
  if (ratio > kMaxAngleRatio || ratio < 1.0 / kMaxAngleRatio) {
    std::string cause;
    if (ratio > 30.0 && ratio < 110.0) {
      cause = "the gyro is likely in deg/s declared as rad/s (dataset.imu.gyro_unit)";
    } else if (ratio > 1.0 / 110.0 && ratio < 1.0 / 30.0) {
      cause = "the gyro is likely in rad/s declared as deg/s (dataset.imu.gyro_unit)";
    } else {
      cause = "its unit, scale or clock offset (tracker.imu.time_offset_s) is likely wrong";
    }
    verdict_ = StrPrintf("the gyro rotates %.3g times as far as the camera (median over %s): %s", ratio,
                         counted.c_str(), cause.c_str());
  } else {
    verdict_ = StrPrintf("the gyro's rotation axis is %.0f degrees off the camera's (median over %s): the extrinsic "
                         "rotation T_cam_imu (camera file's imu: section or tracker.imu.T_cam_imu) is likely wrong",
                         Median(axes), counted.c_str());
  }
}

void ImuConsistency::AddAccelMagnitude(double t, double norm_m_s2) {
  if (accel_decided_ || !verdict_.empty()) return;
  if (accel_count_ == 0) accel_t0_ = t;
  if (t - accel_t0_ > kAccelWindow_s && accel_count_ >= kMinAccelSamples) {
    accel_decided_ = true;
    const double mean = accel_sum_ / accel_count_;
    if (mean >= kMinAccel_g * kGravity_m_s2 && mean <= kMaxAccel_g * kGravity_m_s2) return;
    std::string cause = "its unit or scale is likely wrong (dataset.imu.accel_unit)";
    if (mean > 0.05 * kGravity_m_s2 && mean < 0.2 * kGravity_m_s2) {
      cause = "it is likely in g declared as m/s^2 (dataset.imu.accel_unit)";
    } else if (mean > 5.0 * kGravity_m_s2 && mean < 20.0 * kGravity_m_s2) {
      cause = "it is likely in m/s^2 declared as g (dataset.imu.accel_unit)";
    }
    verdict_ = StrPrintf("the accelerometer's mean magnitude over its first %.1f s (%d samples) is %.3g m/s^2, not "
                         "about 9.81: %s",
                         t - accel_t0_, accel_count_, mean, cause.c_str());
    return;
  }
  accel_sum_ += norm_m_s2;
  ++accel_count_;
}

}  // namespace mmvo
