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
  // A small offset (above the visual rotation noise of a frame) keeps a near-zero angle from making
  // any ratio huge.
  const double ratio = (p.gyro_rad + 0.01) / (p.visual_rad + 0.01);
  p.ratio = ratio;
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
  const int disagreeing =
      static_cast<int>(std::count_if(pairs_.begin(), pairs_.end(), [](const Pair& p) { return p.disagrees; }));
  int gross = 0;  // the newest pairs in a row beyond kGrossRatio
  for (auto it = pairs_.rbegin(); it != pairs_.rend() && (it->ratio > kGrossRatio || it->ratio < 1.0 / kGrossRatio);
       ++it) {
    ++gross;
  }
  if (disagreeing < kDisagreeing && gross < kGrossPairs) return;
  std::vector<double> ratios, axes;
  for (const Pair& p : pairs_) {
    if (!p.disagrees) continue;
    ratios.push_back((p.gyro_rad + 1e-9) / (p.visual_rad + 1e-9));
    if (p.axis_deg >= 0.0) axes.push_back(p.axis_deg);
  }
  const double ratio = Median(ratios);
  const std::string counted =
      std::to_string(disagreeing) + " of the last " + std::to_string(pairs_.size()) + " checked frame pairs";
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
    verdict_ = StrPrintf(
        "the gyro's rotation axis is %.0f degrees off the camera's (median over %s): the extrinsic "
        "rotation T_cam_imu (camera file's imu: section or tracker.imu.T_cam_imu) is likely wrong",
        Median(axes), counted.c_str());
  }
}

void ImuConsistency::AddImuSample(double t, const Vec3& gyro_rad_s, const Vec3& accel_m_s2) {
  if (!verdict_.empty()) return;
  if (window_open_ && t - window_t0_ >= kTiltWindow_s) EndTiltWindow();
  if (!window_open_) {
    window_open_ = true;
    window_t0_ = t;
    window_R_ = Mat3::Identity();
    window_accel_ = Vec3::Zero();
    window_n_ = 0;
  } else {
    const Vec3 w = gyro_rad_s * (t - last_t_);
    if (w.norm() > 1e-12) window_R_ = window_R_ * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  }
  last_t_ = t;
  window_accel_ += accel_m_s2;
  ++window_n_;
}

void ImuConsistency::EndTiltWindow() {
  window_open_ = false;
  if (window_n_ < 3) {
    have_previous_ = false;
    return;
  }
  const Vec3 mean = window_accel_ / window_n_;
  const bool quiet = std::abs(mean.norm() / kGravity_m_s2 - 1.0) < kTiltMaxDynamic_g;
  if (have_previous_ && quiet && RotationVector(previous_R_).norm() >= kMinAngle_rad) {
    // The previous window's mean, carried by its gyro rotation into this window's frame.
    const Vec3 predicted = previous_R_.transpose() * previous_accel_;
    const double miss_deg = std::acos(std::clamp(predicted.normalized().dot(mean.normalized()), -1.0, 1.0)) * kRadToDeg;
    tilt_misses_.push_back(miss_deg > kMaxTiltDeg);
    if (miss_deg > kMaxTiltDeg) miss_deg_.push_back(miss_deg);
    if (static_cast<int>(tilt_misses_.size()) > kWindow) tilt_misses_.pop_front();
    const int misses = static_cast<int>(std::count(tilt_misses_.begin(), tilt_misses_.end(), true));
    if (misses >= kDisagreeing) {
      verdict_ = StrPrintf(
          "the gyro's rotation does not carry the accelerometer's gravity from one %.1f s window to "
          "the next (%d of the last %zu windows miss it, by a median %.0f degrees): the gyro is "
          "likely in deg/s declared as rad/s (dataset.imu.gyro_unit), or its axes are not the "
          "accelerometer's",
          kTiltWindow_s, misses, tilt_misses_.size(), Median(miss_deg_));
      return;
    }
  }
  have_previous_ = quiet;
  previous_R_ = window_R_;
  previous_accel_ = mean;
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
    verdict_ = StrPrintf(
        "the accelerometer's mean magnitude over its first %.1f s (%d samples) is %.3g m/s^2, not "
        "about 9.81: %s",
        t - accel_t0_, accel_count_, mean, cause.c_str());
    return;
  }
  accel_sum_ += norm_m_s2;
  ++accel_count_;
}

}  // namespace mmvo
