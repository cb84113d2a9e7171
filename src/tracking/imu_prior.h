// Internal: what the IMU gives a frame and a keyframe (tracker.imu): the motion prior of a frame,
// the gyro's rotation prior, and the gravity alignment of a new origin's output.
#pragma once

#include <spdlog/logger.h>

#include "mmvo/core/pose.h"
#include "mmvo/estimation/rotation_prior.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/imu/inertial_estimator.h"

namespace mmvo {

struct ImuFramePrior {
  Isometry3 T_origin_pred = Isometry3::Identity();  // the motion prior: the IMU's, else the constant-velocity one
  bool from_imu = false;                            // FrameResult::imu_prior
  bool full = false;                                // ... with the IMU's translation (FrameResult::imu_full)
  RotationPrior rotation;                           // on R_cam_origin (tracker.imu.rotation_prior), or none
};

// The prior of the frame at t_frame tracked against the keyframe at t_keyframe (pose T_origin_kf):
// with the frame covered by the IMU (`covered`, InertialEstimator::BeginFrame), the IMU's pose
// replaces the constant-velocity prediction `T_origin_cv`, and the gyro's rotation since the
// keyframe on the keyframe's pose is a prior on the frame's rotation. `imu` may be null.
ImuFramePrior FramePrior(const InertialEstimator* imu, bool covered, const ImuOptions& options,
                         const Isometry3& T_origin_cv, double t_keyframe, const Isometry3& T_origin_kf, double t_frame);

// The gyro's rotation between two frames as a prior on R_from_to, with the standard deviation
// floor tracker.imu.rotation_prior_min_sigma_deg; not enabled without tracker.imu.rotation_prior,
// an IMU or its samples over the interval.
RotationPrior GyroRotationPrior(const InertialEstimator* imu, const ImuOptions& options, double t_from, double t_to);

// The output frame of a new origin anchored at t (tracker.imu.gravity_aligned_output): T_output_origin,
// gravity-aligned when the accelerometer allows (else identity, with a warning).
Isometry3 OutputAlignment(const InertialEstimator* imu, const ImuOptions& options, double t, int frame_index,
                          int origin_id, spdlog::logger* log);

}  // namespace mmvo
