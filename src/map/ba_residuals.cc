#include "map/ba_residuals.h"

#include <chrono>
#include <cmath>
#include <thread>

namespace mmvo {
namespace ba_internal {

void PoseLinearisation::Set(const double* params, bool with_jacobian) {
  const Eigen::Map<const Vec3> w(params);
  R = ExpSO3(w);
  t = Vec3(params[3], params[4], params[5]);
  if (with_jacobian) Jr = RightJacobianSO3(w);
}

ObservationModel ModelOf(const BaObservation& obs, double focal_px, double bf_px_m) {
  return obs.depth_m > 0.0 ? ObservationModel(obs.normalised, focal_px, obs.inv_sigma, obs.depth_m, bf_px_m)
                           : ObservationModel(obs.normalised, focal_px, obs.inv_sigma);
}

bool EvaluateObservation(const ObservationModel& model, const PoseLinearisation& pose, const double* X_data, double* r,
                         double* J_pose, double* J_point) {
  const Eigen::Map<const Vec3> X(X_data);
  const Vec3 p = pose.R * X + pose.t;
  if (p.z() < kMinDepthM) return false;
  const double iz = 1.0 / p.z();
  r[0] = model.scale * (p.x() * iz - model.m.x());
  r[1] = model.scale * (p.y() * iz - model.m.y());
  if (model.rows == 3) r[2] = DisparityResidual(model.bf_scale, model.inv_depth, p.z());
  if (J_pose == nullptr && J_point == nullptr) return true;
  // d(residual)/dp: the projection's 2 rows and, with depth, d(-1/z)/dp = e3ᵀ / z².
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
  P << model.scale * iz, 0.0, -model.scale * p.x() * iz * iz, 0.0, model.scale * iz, -model.scale * p.y() * iz * iz,
      0.0, 0.0, model.bf_scale * iz * iz;
  if (J_pose) {
    Eigen::Matrix<double, 3, 6, Eigen::RowMajor> dp;
    dp.leftCols<3>() = -pose.R * Skew(X) * pose.Jr;
    dp.rightCols<3>().setIdentity();
    if (model.rows == 3) {
      Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> J(J_pose);
      J.noalias() = P * dp;
    } else {
      Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(J_pose);
      J.noalias() = P.topRows<2>() * dp;
    }
  }
  if (J_point) {
    if (model.rows == 3) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(J_point);
      J.noalias() = P * pose.R;
    } else {
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(J_point);
      J.noalias() = P.topRows<2>() * pose.R;
    }
  }
  return true;
}

namespace {

bool EvaluateCost(const ObservationModel& model, double const* const* parameters, double* residuals,
                  double** jacobians) {
  PoseLinearisation pose;
  const bool pose_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  pose.Set(parameters[0], pose_jacobian);
  return EvaluateObservation(model, pose, parameters[1], residuals, pose_jacobian ? jacobians[0] : nullptr,
                             jacobians != nullptr ? jacobians[1] : nullptr);
}

}  // namespace

void ExtractionYield::WaitWhileHeld() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const Clock::time_point until = start + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double, std::milli>(max_ms_ - waited_ms_));
  while (hold_->load() > 0 && Clock::now() < until) std::this_thread::sleep_for(std::chrono::microseconds(200));
  waited_ms_ += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool AnalyticReprojectionCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (yield_) yield_->Wait();
  return EvaluateCost(model_, parameters, residuals, jacobians);
}

bool AnalyticReprojectionDepthCost::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  if (yield_) yield_->Wait();
  return EvaluateCost(model_, parameters, residuals, jacobians);
}

}  // namespace ba_internal
}  // namespace mmvo
