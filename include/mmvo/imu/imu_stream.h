// The IMU samples the tracker has been given, checked on arrival, and their preintegration over an
// interval of the IMU clock. Samples are linearly interpolated: the rate over each piece between
// two breakpoints (interval ends and sample stamps) is the mean of its two ends.
#pragma once

#include <deque>
#include <string>

#include "mmvo/core/frame.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/imu/imu_status.h"
#include "mmvo/imu/preintegration.h"

namespace mmvo {

class ImuStream {
 public:
  explicit ImuStream(const ImuOptions& options) : options_(options) {}

  // Checks and stores one sample. Returns false when it is rejected (counted by reason; `why`
  // then says which check, with the stamp).
  bool Add(const ImuSample& sample, std::string* why = nullptr);
  // Preintegrates over [t0, t1] (IMU clock) with the given linearisation bias. Fails, with the
  // reason in `why`, when the samples do not reach t0 and t1 (within max_gap_s) or have a gap
  // longer than max_gap_s inside.
  bool Integrate(double t0, double t1, const Vec3& gyro_bias, const Vec3& accel_bias, ImuPreintegration* out,
                 std::string* why);
  // Mean specific force of the samples in [t0, t1], in the IMU frame at t1: readings rotated there
  // by the integrated gyro (less `gyro_bias`) when gyro samples span the window, else a plain
  // mean (accelerometer-only IMUs). False when there are no accelerometer samples in the window.
  bool MeanAccel(double t0, double t1, Vec3* mean, const Vec3& gyro_bias = Vec3::Zero()) const;
  // Forgets samples before t (keeping the last one before it, for interpolation).
  void DropBefore(double t);

  const ImuStreamCounts& counts() const { return counts_; }
  bool empty() const { return samples_.empty(); }
  bool has_accel() const { return has_accel_; }

 private:
  ImuOptions options_;
  std::deque<ImuSample> samples_;  // with gyro, increasing stamps
  std::deque<ImuSample> accel_;    // accelerometer-only samples
  ImuStreamCounts counts_;
  bool has_accel_ = false;
  double last_stamp_ = -1e300;
};

}  // namespace mmvo
