#include "mmvo/estimation/rotation_prior.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace mmvo {

bool MakeRotationPrior(const Mat3& R_target_source, const Mat3& covariance_rad2, double min_sigma_rad,
                       RotationPrior* prior) {
  if (!covariance_rad2.allFinite() || !R_target_source.allFinite()) return false;
  const Eigen::LLT<Mat3> llt((covariance_rad2 + min_sigma_rad * min_sigma_rad * Mat3::Identity()).inverse());
  const Mat3 L = llt.matrixL();
  // Eigen's LLT does not flag every matrix that is not positive definite: its factor then has a
  // diagonal entry that is not positive (or not finite).
  if (llt.info() != Eigen::Success || !L.allFinite() || !(L.diagonal().minCoeff() > 0.0)) return false;
  prior->enabled = true;
  prior->R_target_source = R_target_source;
  prior->sqrt_information = L.transpose();  // L^T L = Sigma^-1
  return true;
}

}  // namespace mmvo
