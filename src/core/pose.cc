#include "mmvo/core/pose.h"

#include <algorithm>
#include <cmath>

namespace mmvo {

Isometry3 MakeIsometry(const Quat& q, const Vec3& t) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

double RotationAngle(const Isometry3& T) {
  const double c = (T.linear().trace() - 1.0) * 0.5;
  return std::acos(std::clamp(c, -1.0, 1.0));
}

Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Mat3 ExpSO3(const Vec3& omega) {
  const double theta = omega.norm();
  if (theta < 1e-12) return Mat3::Identity() + Skew(omega);
  return Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix();
}

Mat3 RightJacobianSO3(const Vec3& w) {
  const double t2 = w.squaredNorm();
  const Mat3 W = Skew(w);
  if (t2 < 1e-10) return Mat3::Identity() - 0.5 * W + W * W / 6.0;
  const double t = std::sqrt(t2);
  return Mat3::Identity() - (1.0 - std::cos(t)) / t2 * W + (t - std::sin(t)) / (t2 * t) * W * W;
}

Vec3 LogSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace mmvo
