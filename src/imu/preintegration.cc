#include "mmvo/imu/preintegration.h"

#include <Eigen/SVD>

namespace mmvo {

namespace {

// Nearest rotation: repeated products drift off SO(3).
Mat3 Orthonormalised(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  return q.normalized().toRotationMatrix();
}

}  // namespace

void ImuPreintegration::Integrate(const Vec3& w, const Vec3& a, double dt, double gyro_density, double accel_density) {
  if (dt <= 0.0) return;
  const Vec3 wc = w - bg0_;
  const Vec3 ac = a - ba0_;
  const Mat3 step = ExpSO3(wc * dt);
  const Mat3 Jr = RightJacobianSO3(wc * dt);
  const Mat3 acx = Skew(ac);
  const double dt2 = dt * dt;

  // Covariance of (dphi, dv, dp): x_{k+1} = A x_k + B_g n_g + B_a n_a.
  if (gyro_density > 0.0 || accel_density > 0.0) {
    Mat9 A = Mat9::Identity();
    A.block<3, 3>(0, 0) = step.transpose();
    A.block<3, 3>(3, 0) = -dR_ * acx * dt;
    A.block<3, 3>(6, 0) = -0.5 * dR_ * acx * dt2;
    A.block<3, 3>(6, 3) = Mat3::Identity() * dt;
    Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero();
    Eigen::Matrix<double, 9, 3> Ba = Eigen::Matrix<double, 9, 3>::Zero();
    Bg.block<3, 3>(0, 0) = Jr * dt;
    Ba.block<3, 3>(3, 0) = dR_ * dt;
    Ba.block<3, 3>(6, 0) = 0.5 * dR_ * dt2;
    // Discrete-time noise of a continuous density: sigma^2 = density^2 / dt.
    const double qg = gyro_density * gyro_density / dt;
    const double qa = accel_density * accel_density / dt;
    cov_ = A * cov_ * A.transpose() + qg * Bg * Bg.transpose() + qa * Ba * Ba.transpose();
  }

  // Bias Jacobians (position and velocity first: they use the rotation before this step).
  dp_dba_ += dv_dba_ * dt - 0.5 * dR_ * dt2;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * dR_ * acx * dR_dbg_ * dt2;
  dv_dba_ -= dR_ * dt;
  dv_dbg_ -= dR_ * acx * dR_dbg_ * dt;
  dR_dbg_ = step.transpose() * dR_dbg_ - Jr * dt;

  dp_ += dv_ * dt + 0.5 * dR_ * ac * dt2;
  dv_ += dR_ * ac * dt;
  dR_ = Orthonormalised(dR_ * step);
  dt_ += dt;
}

void ImuPreintegration::Append(const ImuPreintegration& n, bool with_covariance) {
  // (i -> j) then (j -> k): the second's deltas rotate into i's frame; Jacobians by the chain rule.
  const Mat3 Rij = dR_;
  dp_dbg_ += dv_dbg_ * n.dt_ - Rij * Skew(n.dp_) * dR_dbg_ + Rij * n.dp_dbg_;
  dp_dba_ += dv_dba_ * n.dt_ + Rij * n.dp_dba_;
  dv_dbg_ += -Rij * Skew(n.dv_) * dR_dbg_ + Rij * n.dv_dbg_;
  dv_dba_ += Rij * n.dv_dba_;
  dR_dbg_ = n.dR_.transpose() * dR_dbg_ + n.dR_dbg_;

  if (with_covariance) {
    Mat9 A = Mat9::Identity();
    A.block<3, 3>(0, 0) = n.dR_.transpose();
    A.block<3, 3>(3, 0) = -Rij * Skew(n.dv_);
    A.block<3, 3>(6, 0) = -Rij * Skew(n.dp_);
    A.block<3, 3>(6, 3) = Mat3::Identity() * n.dt_;
    Mat9 B = Mat9::Zero();
    B.block<3, 3>(0, 0) = Mat3::Identity();
    B.block<3, 3>(3, 3) = Rij;
    B.block<3, 3>(6, 6) = Rij;
    cov_ = A * cov_ * A.transpose() + B * n.cov_ * B.transpose();
  }

  dp_ += dv_ * n.dt_ + Rij * n.dp_;
  dv_ += Rij * n.dv_;
  dR_ = Orthonormalised(Rij * n.dR_);
  dt_ += n.dt_;
}

Mat3 ImuPreintegration::dR(const Vec3& bg) const { return dR_ * ExpSO3(dR_dbg_ * (bg - bg0_)); }

Vec3 ImuPreintegration::dv(const Vec3& bg, const Vec3& ba) const {
  return dv_ + dv_dbg_ * (bg - bg0_) + dv_dba_ * (ba - ba0_);
}

Vec3 ImuPreintegration::dp(const Vec3& bg, const Vec3& ba) const {
  return dp_ + dp_dbg_ * (bg - bg0_) + dp_dba_ * (ba - ba0_);
}

NavState ImuPreintegration::Predict(const NavState& s, const Vec3& g, const Vec3& bg, const Vec3& ba) const {
  NavState out;
  out.R = Orthonormalised(s.R * dR(bg));
  out.v = s.v + g * dt_ + s.R * dv(bg, ba);
  out.p = s.p + s.v * dt_ + 0.5 * g * dt_ * dt_ + s.R * dp(bg, ba);
  return out;
}

}  // namespace mmvo
