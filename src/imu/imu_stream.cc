#include "mmvo/imu/imu_stream.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mmvo {

namespace {

bool Finite(const Vec3& v) { return v.allFinite(); }

std::string Stamp(double t) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.6f", t);
  return buf;
}

ImuSample Lerp(const ImuSample& a, const ImuSample& b, double t) {
  ImuSample s = a;
  const double span = b.timestamp_s - a.timestamp_s;
  const double w = span > 0.0 ? std::clamp((t - a.timestamp_s) / span, 0.0, 1.0) : 0.0;
  s.timestamp_s = t;
  s.gyro_rad_s = (1.0 - w) * a.gyro_rad_s + w * b.gyro_rad_s;
  s.accel_m_s2 = (1.0 - w) * a.accel_m_s2 + w * b.accel_m_s2;
  return s;
}

}  // namespace

bool ImuStream::Add(const ImuSample& s, std::string* why) {
  auto reject = [&](int* counter, const std::string& reason) {
    ++*counter;
    if (why) *why = "IMU sample at t=" + Stamp(s.timestamp_s) + " rejected: " + reason;
    return false;
  };
  if (!std::isfinite(s.timestamp_s) || (s.has_gyro && !Finite(s.gyro_rad_s)) ||
      (s.has_accel && !Finite(s.accel_m_s2))) {
    return reject(&counts_.rejected_nonfinite, "NaN or inf");
  }
  if (s.has_gyro && s.gyro_rad_s.cwiseAbs().maxCoeff() > options_.max_gyro_rad_s) {
    return reject(&counts_.rejected_range, "gyro beyond tracker.imu.max_gyro_rad_s");
  }
  if (s.has_accel && s.accel_m_s2.cwiseAbs().maxCoeff() > options_.max_accel_m_s2) {
    return reject(&counts_.rejected_range, "accelerometer beyond tracker.imu.max_accel_m_s2");
  }
  if (!s.has_gyro) {
    if (!s.has_accel) return reject(&counts_.rejected_range, "neither gyro nor accelerometer");
    if (!accel_.empty() && s.timestamp_s <= accel_.back().timestamp_s) {
      return reject(&counts_.rejected_order, "stamp not after the previous sample's");
    }
    accel_.push_back(s);
    ++counts_.accel_only;
    has_accel_ = true;
    return true;
  }
  if (s.timestamp_s <= last_stamp_) return reject(&counts_.rejected_order, "stamp not after the previous sample's");
  last_stamp_ = s.timestamp_s;
  samples_.push_back(s);
  if (s.has_accel) has_accel_ = true;
  ++counts_.accepted;
  return true;
}

bool ImuStream::Integrate(double t0, double t1, const Vec3& bg, const Vec3& ba, ImuPreintegration* out,
                          std::string* why) {
  *out = ImuPreintegration(bg, ba);
  auto fail = [&](const std::string& reason) {
    ++counts_.gaps;
    if (why) *why = "no IMU over [" + Stamp(t0) + ", " + Stamp(t1) + "]: " + reason;
    return false;
  };
  if (t1 < t0) return fail("interval ends before it starts");
  if (counts_.accepted == 0) {  // no gyro at all (e.g. accelerometer only): not a gap
    if (why) *why = "no gyro samples";
    return false;
  }
  if (samples_.empty()) return fail("no samples");
  const double tol = options_.max_gap_s;
  if (samples_.front().timestamp_s > t0 + tol) return fail("the IMU starts later");
  if (samples_.back().timestamp_s < t1 - tol) return fail("the IMU stops earlier");
  // First sample at or before t0 (or the first one, within tolerance).
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.timestamp_s; });
  if (it != samples_.begin()) --it;
  // Gaps between the samples that bracket [t0, t1].
  for (auto k = it; k != samples_.end() && std::next(k) != samples_.end() && k->timestamp_s < t1; ++k) {
    const double gap = std::next(k)->timestamp_s - k->timestamp_s;
    if (gap > tol) {
      return fail("samples at " + Stamp(k->timestamp_s) + " and " + Stamp(std::next(k)->timestamp_s) +
                  " are further apart than tracker.imu.max_gap_s");
    }
  }
  // Breakpoints: t0, every sample stamp inside (t0, t1), t1; values interpolated (held beyond the ends).
  auto value_at = [&](std::deque<ImuSample>::const_iterator lo, double t) {
    const auto hi = std::next(lo);
    if (t <= lo->timestamp_s || hi == samples_.end()) {
      ImuSample v = *lo;
      v.timestamp_s = t;
      return v;
    }
    return Lerp(*lo, *hi, t);
  };
  ImuSample prev = value_at(it, t0);
  for (auto next = std::next(it);; ++next) {
    const bool inside = next != samples_.end() && next->timestamp_s < t1;
    const ImuSample cur = inside ? *next : value_at(std::prev(next), t1);
    const double dt = cur.timestamp_s - prev.timestamp_s;
    if (dt > 0.0) {
      out->Integrate(0.5 * (prev.gyro_rad_s + cur.gyro_rad_s), 0.5 * (prev.accel_m_s2 + cur.accel_m_s2), dt,
                     options_.gyro_noise_density, options_.accel_noise_density);
    }
    if (!inside) break;
    prev = cur;
  }
  return true;
}

bool ImuStream::MeanAccel(double t0, double t1, Vec3* mean, const Vec3& gyro_bias) const {
  // With gyro samples spanning the window without gaps, each reading is rotated into the IMU frame
  // at t1 (midpoint rule), so the camera may turn during the window.
  const bool rotate = !samples_.empty() && has_accel_ && samples_.front().timestamp_s <= t0 + options_.max_gap_s &&
                      samples_.back().timestamp_s >= t1 - options_.max_gap_s;
  if (rotate) {
    Mat3 R = Mat3::Identity();  // IMU at t0 <- IMU at the current sample
    Vec3 sum = Vec3::Zero();
    int n = 0;
    const ImuSample* prev = nullptr;
    bool gap = false;
    for (const ImuSample& s : samples_) {
      if (s.timestamp_s < t0 || s.timestamp_s > t1) continue;
      if (prev) {
        const double dt = s.timestamp_s - prev->timestamp_s;
        if (dt > options_.max_gap_s) gap = true;
        R = R * ExpSO3((0.5 * (prev->gyro_rad_s + s.gyro_rad_s) - gyro_bias) * dt);
      }
      if (s.has_accel) {
        sum += R * s.accel_m_s2;
        ++n;
      }
      prev = &s;
    }
    if (n > 0 && !gap) {
      *mean = R.transpose() * (sum / n);
      return true;
    }
  }
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (const auto* q : {&samples_, &accel_}) {
    for (const ImuSample& s : *q) {
      if (s.has_accel && s.timestamp_s >= t0 && s.timestamp_s <= t1) {
        sum += s.accel_m_s2;
        ++n;
      }
    }
  }
  if (n == 0) return false;
  *mean = sum / n;
  return true;
}

void ImuStream::DropBefore(double t) {
  while (samples_.size() > 1 && samples_[1].timestamp_s <= t) samples_.pop_front();
  while (accel_.size() > 1 && accel_[1].timestamp_s <= t) accel_.pop_front();
}

}  // namespace mmvo
