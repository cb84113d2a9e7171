#include "tracking/imu_prior.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace mmvo {

ImuFramePrior FramePrior(const InertialEstimator* imu, bool covered, const ImuOptions& options,
                         const Isometry3& T_origin_cv, double t_keyframe, const Isometry3& T_origin_kf,
                         double t_frame) {
  ImuFramePrior p;
  p.T_origin_pred = T_origin_cv;
  if (!covered) return p;
  // The IMU's rotation (and translation, once gravity and velocity are known) replaces the
  // constant-velocity prior.
  Isometry3 T_imu;
  bool full = false;
  if (imu->Predict(T_origin_cv, &T_imu, &full)) {
    p.T_origin_pred = T_imu;
    p.from_imu = true;
    p.full = full;
  }
  const RotationPrior gyro = GyroRotationPrior(imu, options, t_keyframe, t_frame);  // on R_kf_cam
  if (gyro.enabled) {
    p.rotation = gyro;
    p.rotation.R_target_source = gyro.R_target_source.transpose() * T_origin_kf.linear().transpose();
  }
  return p;
}

RotationPrior GyroRotationPrior(const InertialEstimator* imu, const ImuOptions& options, double t_from, double t_to) {
  RotationPrior prior;
  Mat3 R_from_to, covariance;
  if (!imu || !options.rotation_prior || !imu->GyroRotationBetween(t_from, t_to, &R_from_to, &covariance)) {
    return prior;
  }
  if (!MakeRotationPrior(R_from_to, covariance, DegToRad(options.rotation_prior_min_sigma_deg), &prior)) return {};
  return prior;
}

Isometry3 OutputAlignment(const InertialEstimator* imu, const ImuOptions& options, double t, int frame_index,
                          int origin_id, spdlog::logger* log) {
  Isometry3 T_output_origin = Isometry3::Identity();
  if (!options.gravity_aligned_output) return T_output_origin;
  Mat3 R;
  if (imu && imu->GravityAlignment(t, options.align_window_s, &R)) {
    T_output_origin.linear() = R;
    log->info("frame {}: origin {} written gravity-aligned (z up); camera tilt {:.1f} deg", frame_index, origin_id,
              RadToDeg(std::acos(std::clamp(R.row(2).dot(Vec3(0, -1, 0)), -1.0, 1.0))));
  } else {
    // The cause, as the user can act on it: no IMU configured, an IMU the cross-checks dropped
    // (its samples are no longer kept), or no accelerometer over the window.
    std::string why;
    if (!imu) {
      why = "tracker.imu.enabled is false";
    } else if (const ImuStatus status = imu->Status(); status.dropped) {
      why = "the IMU was dropped earlier in the run (" + status.dropped_reason + ")";
    } else {
      why = fmt::format("no usable accelerometer samples in the {:.2f} s before it", options.align_window_s);
    }
    log->warn("frame {}: origin {} cannot be gravity-aligned: {}; written in the anchor camera's frame", frame_index,
              origin_id, why);
  }
  return T_output_origin;
}

}  // namespace mmvo
