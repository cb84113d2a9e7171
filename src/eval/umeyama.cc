#include "mmvo/eval/umeyama.h"

#include <Eigen/SVD>
#include <string>

#include "mmvo/core/error.h"

namespace mmvo {

Isometry3 Similarity3::Apply(const Isometry3& T) const {
  Isometry3 out = Isometry3::Identity();
  out.linear() = R * T.linear();
  out.translation() = *this * Vec3(T.translation());
  return out;
}

UmeyamaResult UmeyamaAlignment(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, bool with_scale) {
  if (src.size() != dst.size() || src.empty()) {
    throw InvalidInput("Umeyama alignment needs two equally long, non-empty point lists (got " +
                       std::to_string(src.size()) + " and " + std::to_string(dst.size()) + ")");
  }
  const double n = static_cast<double>(src.size());
  Vec3 mean_src = Vec3::Zero(), mean_dst = Vec3::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    mean_src += src[i];
    mean_dst += dst[i];
  }
  mean_src /= n;
  mean_dst /= n;

  // Cross-covariance Sigma_xy (Umeyama Eq. 38) and the variance of the source (Eq. 36).
  Mat3 sigma = Mat3::Zero();
  double var_src = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    const Vec3 ds = src[i] - mean_src;
    sigma += (dst[i] - mean_dst) * ds.transpose();
    var_src += ds.squaredNorm();
  }
  sigma /= n;
  var_src /= n;

  const Eigen::JacobiSVD<Mat3> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3& U = svd.matrixU();
  const Mat3& V = svd.matrixV();
  // S flips the weakest axis when U V^T would be a reflection (Eq. 39/43).
  Vec3 s_diag(1.0, 1.0, 1.0);
  if (U.determinant() * V.determinant() < 0.0) s_diag.z() = -1.0;

  UmeyamaResult result;
  Similarity3& T = result.T_dst_src;
  T.R = U * s_diag.asDiagonal() * V.transpose();
  if (with_scale) {
    if (var_src > 1e-16) {
      T.scale = svd.singularValues().dot(s_diag) / var_src;  // Eq. 42
    } else {
      result.scale_degenerate = true;
    }
  }
  T.t = mean_dst - T.scale * (T.R * mean_src);  // Eq. 41
  return result;
}

}  // namespace mmvo
