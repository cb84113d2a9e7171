// On-manifold IMU preintegration (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", T-RO 2017, Sec. V-VI).
//
// Between two instants i and j, with the bias held at its linearisation point (bg0, ba0):
//   dR_ij = prod_k Exp((w_k - bg0) dt_k)
//   dv_ij = sum_k dR_ik (a_k - ba0) dt_k
//   dp_ij = sum_k dv_ik dt_k + 1/2 dR_ik (a_k - ba0) dt_k^2
// with the first-order bias Jacobians (eq. 44 of the paper's appendix) and the 9x9 covariance of
// (dphi, dv, dp) propagated from the white-noise densities. Given the body state at i in a world
// frame with gravity g:  R_j = R_i dR,  v_j = v_i + g dt + R_i dv,  p_j = p_i + v_i dt + g dt^2/2 + R_i dp.
#pragma once

#include <Eigen/Core>

#include "mmvo/core/pose.h"

namespace mmvo {

using Mat9 = Eigen::Matrix<double, 9, 9>;

// Body state in a world (origin) frame: orientation, velocity, position of the IMU.
struct NavState {
  Mat3 R = Mat3::Identity();
  Vec3 v = Vec3::Zero();
  Vec3 p = Vec3::Zero();
};

class ImuPreintegration {
 public:
  ImuPreintegration() = default;
  ImuPreintegration(const Vec3& gyro_bias, const Vec3& accel_bias) : bg0_(gyro_bias), ba0_(accel_bias) {}

  // Adds one step of dt seconds with constant rate w [rad/s] and specific force a [m/s^2]
  // (bias not yet removed). gyro_density / accel_density: white noise [unit/sqrt(Hz)]; 0 leaves
  // the covariance at zero.
  void Integrate(const Vec3& w, const Vec3& a, double dt, double gyro_density = 0.0, double accel_density = 0.0);
  // Appends another preintegration that starts where this one ends (same linearisation bias);
  // without `with_covariance` the covariance is left as it was (cheaper, for bias and gravity fits).
  void Append(const ImuPreintegration& next, bool with_covariance = true);

  double dt() const { return dt_; }
  const Vec3& gyro_bias() const { return bg0_; }
  const Vec3& accel_bias() const { return ba0_; }
  // Deltas at the linearisation bias, and corrected to first order for another bias.
  const Mat3& dR() const { return dR_; }
  const Vec3& dv() const { return dv_; }
  const Vec3& dp() const { return dp_; }
  Mat3 dR(const Vec3& gyro_bias) const;
  Vec3 dv(const Vec3& gyro_bias, const Vec3& accel_bias) const;
  Vec3 dp(const Vec3& gyro_bias, const Vec3& accel_bias) const;
  const Mat3& dR_dbg() const { return dR_dbg_; }
  const Mat3& dv_dba() const { return dv_dba_; }
  const Mat3& dp_dba() const { return dp_dba_; }
  const Mat9& covariance() const { return cov_; }  // of (dphi, dv, dp)

  // The state at j from the state at i (see the header comment), with the given biases.
  NavState Predict(const NavState& i, const Vec3& gravity, const Vec3& gyro_bias, const Vec3& accel_bias) const;

 private:
  Vec3 bg0_ = Vec3::Zero(), ba0_ = Vec3::Zero();
  double dt_ = 0.0;
  Mat3 dR_ = Mat3::Identity();
  Vec3 dv_ = Vec3::Zero(), dp_ = Vec3::Zero();
  Mat3 dR_dbg_ = Mat3::Zero();
  Mat3 dv_dbg_ = Mat3::Zero(), dv_dba_ = Mat3::Zero();
  Mat3 dp_dbg_ = Mat3::Zero(), dp_dba_ = Mat3::Zero();
  Mat9 cov_ = Mat9::Zero();
};

}  // namespace mmvo
