#include "mmvo/estimation/rotation_prior.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace mmvo {

bool MakeRotationPrior(const Mat3& R_target_source, const Mat3& covariance_rad2, double min_sigma_rad,
                       RotationPrior* prior) {
  const Eigen::LLT<Mat3> llt((covariance_rad2 + min_sigma_rad * min_sigma_rad * Mat3::Identity()).inverse());
  if (llt.info() != Eigen::Success) return false;
  prior->enabled = true;
  prior->R_target_source = R_target_source;
  prior->sqrt_information = llt.matrixL().transpose();  // L^T L = Sigma^-1
  return true;
}

}  // namespace mmvo
