// What the tracker knows about its motion from the IMU: the gyro bias (from visual rotations),
// gravity and velocity in the current origin (from visual positions and the preintegrated
// accelerometer), and the pose it predicts for the next frame.
//
// Per frame, on the tracking thread:
//   BeginFrame(t)        preintegrates from the previous frame to t (false: the IMU does not cover it)
//   Predict(cv, &T)      the prior / predicted pose: the IMU's rotation, and its translation once
//                        gravity and velocity are known (else the constant-velocity one in `cv`)
//   EndFrame(t, T, vis)  records the frame's pose (visual or predicted)
// Gyro bias: least squares over pairs of visual frames bias_pair_s apart in the last bias_window_s,
// residual Log(dR(bg)^T R_i^T R_j) linearised with dR/dbg. Gravity: from triples (i, j, k) of visual
// frames init_spacing_s apart, eliminating the velocities (as in Mur-Artal & Tardos, "Visual-inertial
// monocular SLAM with map reuse", RA-L 2017, eq. 9, here with metric depth: no scale):
//   g = 2/(dt_ij + dt_jk) [ (p_k - p_j - R_j dp_jk)/dt_jk - (p_j - p_i - R_i dp_ij)/dt_ij - R_i dv_ij ]
// with dp, dv corrected to first order for the accelerometer bias: each triple is 3 linear equations
// in (g, ba); over gravity_window_s they are solved with |g| = 9.81 m/s^2 and a weak prior ba ~ 0
// (the bias is observable only as far as the orientation varies).
#pragma once

#include <deque>
#include <optional>
#include <string>

#include "mmvo/core/frame.h"
#include "mmvo/imu/imu_consistency.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/imu/imu_status.h"
#include "mmvo/imu/imu_stream.h"
#include "mmvo/imu/preintegration.h"

namespace mmvo {

class InertialEstimator {
 public:
  explicit InertialEstimator(const ImuOptions& options);

  // A sample in the IMU clock. Rejected samples are counted and logged (first of each kind).
  void AddSample(const ImuSample& sample);
  bool BeginFrame(double t_cam);
  // The pose at BeginFrame's time from the last frame's: false when BeginFrame failed or no frame
  // has been recorded in this origin. `full`: the translation is the IMU's too.
  bool Predict(const Isometry3& T_origin_cam_cv, Isometry3* T_origin_cam, bool* full) const;
  // The camera's rotation at t_to_cam relative to the camera at t_from_cam, from the gyro alone,
  // and its covariance [rad^2] (left perturbation in the `to` camera frame: gyro white noise and
  // the bias's uncertainty over the interval). Both are recorded frames, or t_to_cam is
  // BeginFrame's. False when a frame is not recorded or the gyro missed an interval between.
  bool GyroRotationBetween(double t_from_cam, double t_to_cam, Mat3* R_from_to, Mat3* covariance) const;
  void EndFrame(double t_cam, const Isometry3& T_origin_cam, bool visual);
  // A new origin: forgets poses, velocity and gravity (the bias stays: it belongs to the sensor).
  void Reset();
  // Moves the recorded poses by T_new_old (the keyframe they were tracked against was corrected).
  void Transform(const Isometry3& T_new_old);
  // The rotation R_aligned_cam of a gravity-aligned frame (z up, x along the camera's optical axis
  // made horizontal) for the camera at t_cam, from the mean accelerometer over the window_s before
  // it. False when no accelerometer sample lies in that window or the mean is not a usable
  // direction (below 0.5 g).
  bool GravityAlignment(double t_cam, double window_s, Mat3* R_aligned_cam) const;
  // Whether the IMU covered every frame since the last visual one (it may extend the prediction time).
  bool BridgedSinceVisual() const { return bridged_since_visual_; }
  ImuStatus Status() const;

 private:
  struct Record {
    double t = 0.0;  // IMU clock
    NavState state;  // IMU body in the origin (v valid when velocity_known)
    bool velocity_known = false;
    bool visual = false;
    bool linked = false;             // `from_prev` covers the interval from the previous record
    Mat3 R_gyro = Mat3::Identity();  // IMU attitude integrated from the gyro alone along `chain`
    int chain = 0;                   // records linked to each other without a gap share it
    ImuPreintegration from_prev;
  };
  // Preintegration from record a to record b (indices), false if an interval is not linked.
  bool Between(size_t a, size_t b, ImuPreintegration* out) const;
  // The newest visual record at least `spacing` before record `b` with linked intervals (or -1).
  int VisualBefore(size_t b, double spacing) const;
  void UpdateGyroBias();
  // The consistency checks on the newest visual record; a verdict drops the IMU (Drop).
  void CheckAgainstVision();
  void Drop(const std::string& why);
  void UpdateGravityAndVelocity(Record* current);
  void SolveGravity();

  // A pair of visual frames for the gyro bias: their visual relative rotation and preintegration.
  struct BiasPair {
    double t_i = 0.0, t_j = 0.0;
    Mat3 R_ij = Mat3::Identity();
    ImuPreintegration pre;
  };
  // A triple's three equations A (g, ba) = b.
  struct GravityRows {
    double t = 0.0;
    Eigen::Matrix<double, 3, 6> A;
    Vec3 b;
  };

  ImuOptions options_;
  Isometry3 T_cam_imu_, T_imu_cam_;
  ImuStream stream_;
  std::deque<Record> history_;  // this origin's frames, oldest first
  double t_frame_ = 0.0;        // BeginFrame's time (IMU clock)
  bool frame_ok_ = false;
  ImuPreintegration frame_preint_;
  bool bridged_since_visual_ = true;
  Vec3 bg_ = Vec3::Zero();
  bool bias_estimated_ = false;
  std::deque<BiasPair> bias_pairs_;
  std::deque<GravityRows> gravity_rows_;
  std::optional<Vec3> gravity_;
  Vec3 ba_ = Vec3::Zero();
  double first_gravity_t_ = -1.0;
  double init_time_ = -1.0;
  int frames_with_imu_ = 0, predicted_frames_ = 0;
  bool used_ = false;
  int warned_ = 0;
  int next_chain_ = 1;
  // Consecutive visual frames (a unit mistake shows within a few frames) and pairs at least
  // kCheckSpan_s apart, none overlapping (slow motion: a wrong extrinsic shows over a longer rotation).
  ImuConsistency consistency_, span_consistency_;
  double last_span_end_ = -1e300;
  bool dropped_ = false;  // after a verdict every call answers as without an IMU
  std::string dropped_reason_;
};

}  // namespace mmvo
