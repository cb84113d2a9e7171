// Internal to the window bundle adjustment: the residual functors, templated for Ceres' automatic
// derivatives. A keyframe pose is 6 parameters, the angle-axis rotation and the translation of
// T_kf_origin (p_kf = R p_origin + t); a landmark is its 3 origin coordinates.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <atomic>

#include "mmvo/core/pose.h"
#include "mmvo/estimation/observation.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {
namespace ba_internal {

// Points closer to the image plane than this [m] have no usable projection.
constexpr double kMinDepthM = 1e-6;

// Reprojection in px, divided by the keypoint's sigma: focal (x/z - m) / sigma.
struct ReprojectionResidual {
  ReprojectionResidual(const Vec2& normalised, double focal_px, double inv_sigma)
      : m(normalised), scale(focal_px * inv_sigma) {}

  template <class T>
  bool operator()(const T* pose, const T* point, T* r) const {
    T p[3];
    ceres::AngleAxisRotatePoint(pose, point, p);
    for (int k = 0; k < 3; ++k) p[k] += pose[3 + k];
    if (p[2] < T(kMinDepthM)) return false;
    r[0] = T(scale) * (p[0] / p[2] - T(m.x()));
    r[1] = T(scale) * (p[1] / p[2] - T(m.y()));
    return true;
  }

  static ceres::CostFunction* Create(const Vec2& normalised, double focal_px, double inv_sigma) {
    return new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 6, 3>(
        new ReprojectionResidual(normalised, focal_px, inv_sigma));
  }

  Vec2 m;
  double scale;
};

// The reprojection and the keyframe depth as a virtual disparity: bf (1/z_meas - 1/z) / sigma,
// the third row (ORB-SLAM2's u_right residual for RGB-D).
struct ReprojectionDepthResidual {
  ReprojectionDepthResidual(const Vec2& normalised, double focal_px, double inv_sigma, double depth_m, double bf_px_m)
      : reprojection(normalised, focal_px, inv_sigma), inv_depth(1.0 / depth_m), bf_scale(bf_px_m * inv_sigma) {}

  template <class T>
  bool operator()(const T* pose, const T* point, T* r) const {
    if (!reprojection(pose, point, r)) return false;
    T p[3];
    ceres::AngleAxisRotatePoint(pose, point, p);
    const T z = p[2] + pose[5];
    r[2] = DisparityResidual(bf_scale, inv_depth, z);
    return true;
  }

  static ceres::CostFunction* Create(const Vec2& normalised, double focal_px, double inv_sigma, double depth_m,
                                     double bf_px_m) {
    return new ceres::AutoDiffCostFunction<ReprojectionDepthResidual, 3, 6, 3>(
        new ReprojectionDepthResidual(normalised, focal_px, inv_sigma, depth_m, bf_px_m));
  }

  ReprojectionResidual reprojection;
  double inv_depth;
  double bf_scale;
};

// Lets a background solve step aside while the tracker extracts a frame (*hold > 0): Wait()
// sleeps while the hold lasts, polling every 0.2 ms, for at most `max_ms` in all between two
// NewIteration() calls (so the solve still advances an iteration per max_ms under a hold that never
// ends). The solve calls it at its iteration boundaries and from its cost functions, so it also
// pauses inside an iteration's evaluations (not inside the linear solve). One thread only (the
// solve runs with num_threads = 1). A null hold or max_ms <= 0 never waits.
class ExtractionYield {
 public:
  ExtractionYield(const std::atomic<int>* hold, double max_ms) : hold_(hold), max_ms_(max_ms) {}
  void Wait() {
    if (hold_ && hold_->load(std::memory_order_relaxed) > 0 && waited_ms_ < max_ms_) WaitWhileHeld();
  }
  void NewIteration() { waited_ms_ = 0.0; }

 private:
  void WaitWhileHeld();
  const std::atomic<int>* hold_;
  double max_ms_;
  double waited_ms_ = 0.0;
};

// A keyframe pose at one evaluation point: R = Exp(w), t and, for Jacobians, Jr(w) (the right
// Jacobian of SO(3)) — computed once per pose, not once per observation.
struct PoseLinearisation {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Mat3 Jr = Mat3::Identity();
  void Set(const double* params, bool with_jacobian);
};

// One observation's residual model: the reprojection focal (x/z - m) / sigma and, with depth
// (rows 3), bf (1/z_meas - 1/z) / sigma.
struct ObservationModel {
  Vec2 m = Vec2::Zero();
  double scale = 1.0;      // focal_px / sigma
  double inv_depth = 0.0;  // 1 / z_meas (rows 3)
  double bf_scale = 0.0;   // bf_px_m / sigma (rows 3)
  int rows = 2;
  ObservationModel() = default;
  ObservationModel(const Vec2& normalised, double focal_px, double inv_sigma)
      : m(normalised), scale(focal_px * inv_sigma) {}
  ObservationModel(const Vec2& normalised, double focal_px, double inv_sigma, double depth_m, double bf_px_m)
      : m(normalised), scale(focal_px * inv_sigma), inv_depth(1.0 / depth_m), bf_scale(bf_px_m * inv_sigma), rows(3) {}
};

// The model of an observation of the window problem: with depth when the keyframe has it there.
ObservationModel ModelOf(const BaObservation& obs, double focal_px, double bf_px_m);

// The residual (`rows` entries) of landmark X seen from `pose` and, where the pointers are not
// null, its Jacobians (rows x 6 and rows x 3, row-major) for p = R(w) X + t: dp/dw = -R [X]x
// Jr(w), dp/dt = I, dp/dX = R (J_pose needs `pose` Set with its Jacobian). False when the point
// lies behind the camera.
bool EvaluateObservation(const ObservationModel& model, const PoseLinearisation& pose, const double* X, double* r,
                         double* J_pose, double* J_point);

// The same residuals as Ceres cost functions with analytic Jacobians (EvaluateObservation; the
// functors above are their reference in the tests). With a `yield`, each evaluation first waits
// on it.
class AnalyticReprojectionCost : public ceres::SizedCostFunction<2, 6, 3> {
 public:
  AnalyticReprojectionCost(const Vec2& normalised, double focal_px, double inv_sigma, ExtractionYield* yield = nullptr)
      : model_(normalised, focal_px, inv_sigma), yield_(yield) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  ObservationModel model_;
  ExtractionYield* yield_;
};

class AnalyticReprojectionDepthCost : public ceres::SizedCostFunction<3, 6, 3> {
 public:
  AnalyticReprojectionDepthCost(const Vec2& normalised, double focal_px, double inv_sigma, double depth_m,
                                double bf_px_m, ExtractionYield* yield = nullptr)
      : model_(normalised, focal_px, inv_sigma, depth_m, bf_px_m), yield_(yield) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  ObservationModel model_;
  ExtractionYield* yield_;
};

// T_kf_origin <-> the 6 pose parameters.
void PoseToParameters(const Isometry3& T_kf_origin, double* params);
Isometry3 ParametersToPose(const double* params);

}  // namespace ba_internal
}  // namespace mmvo
