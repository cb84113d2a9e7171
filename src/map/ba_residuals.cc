#include "map/ba_residuals.h"

#include <chrono>
#include <cmath>
#include <thread>

namespace mmvo {
namespace ba_internal {

namespace {

using RowMajor36 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;

// p = R(w) X + t and, when wanted, dp/d(w, t) (3x6) and dp/dX (3x3).
bool Transform(double const* const* parameters, bool with_jacobians, Vec3* p, RowMajor36* dp_dpose, Mat3* dp_dX) {
  const Eigen::Map<const Vec3> w(parameters[0]), t(parameters[0] + 3), X(parameters[1]);
  const Mat3 R = ExpSO3(w);
  *p = R * X + t;
  if (p->z() < kMinDepthM) return false;
  if (with_jacobians) {
    dp_dpose->leftCols<3>() = -R * Skew(X) * RightJacobianSO3(w);
    dp_dpose->rightCols<3>().setIdentity();
    *dp_dX = R;
  }
  return true;
}

// Fills the reprojection rows (0, 1) of the residual and of the Jacobians with `rows` rows.
template <int kRows>
void Reprojection(const Vec3& p, const Vec2& m, double scale, const RowMajor36& dp_dpose, const Mat3& dp_dX, double* r,
                  double** jacobians) {
  const double iz = 1.0 / p.z();
  r[0] = scale * (p.x() * iz - m.x());
  r[1] = scale * (p.y() * iz - m.y());
  if (jacobians == nullptr) return;
  Eigen::Matrix<double, 2, 3> P;
  P << scale * iz, 0.0, -scale * p.x() * iz * iz, 0.0, scale * iz, -scale * p.y() * iz * iz;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, kRows, 6, Eigen::RowMajor>> J(jacobians[0]);
    J.template topRows<2>() = P * dp_dpose;
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>> J(jacobians[1]);
    J.template topRows<2>() = P * dp_dX;
  }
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
  Vec3 p;
  RowMajor36 dp_dpose;
  Mat3 dp_dX;
  if (!Transform(parameters, jacobians != nullptr, &p, &dp_dpose, &dp_dX)) return false;
  Reprojection<2>(p, m_, scale_, dp_dpose, dp_dX, residuals, jacobians);
  return true;
}

bool AnalyticReprojectionDepthCost::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  if (yield_) yield_->Wait();
  Vec3 p;
  RowMajor36 dp_dpose;
  Mat3 dp_dX;
  if (!Transform(parameters, jacobians != nullptr, &p, &dp_dpose, &dp_dX)) return false;
  Reprojection<3>(p, m_, scale_, dp_dpose, dp_dX, residuals, jacobians);
  residuals[2] = DisparityResidual(bf_scale_, inv_depth_, p.z());
  if (jacobians == nullptr) return true;
  // d(-1/z)/dp = e3ᵀ / z²
  const double dz = bf_scale_ / (p.z() * p.z());
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>> J(jacobians[0]);
    J.row(2) = dz * dp_dpose.row(2);
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[1]);
    J.row(2) = dz * dp_dX.row(2);
  }
  return true;
}

}  // namespace ba_internal
}  // namespace mmvo
