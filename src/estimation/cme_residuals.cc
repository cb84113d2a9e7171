#include "estimation/cme_residuals.h"

#include <cmath>

#include "mmvo/estimation/observation.h"

namespace mmvo {
namespace cme_internal {
namespace {

constexpr double kMinDepth = 1e-6;

// d(x/z, y/z)/dp.
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Vec3& p) {
  const double iz = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> J;
  J << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return J;
}

// dp/dxi for p = Delta(xi) * p at xi = 0: [I | -[p]x].
Eigen::Matrix<double, 3, 6> PerturbationJacobian(const Vec3& p) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -Skew(p);
  return J;
}

}  // namespace

PreparedPoint PreparePoint(const PinholeCamera& camera, const Vec3& X, const Vec2& px) {
  PreparedPoint p;
  p.X = X;
  p.m = camera.Normalise(px);
  return p;
}

bool PrepareLine(const PinholeCamera& camera, const LineCorrespondence& c, PreparedLine* out) {
  const Vec2 a = camera.Normalise(c.start_px);
  const Vec2 b = camera.Normalise(c.end_px);
  const Vec3 l = Vec3(a.x(), a.y(), 1.0).cross(Vec3(b.x(), b.y(), 1.0));
  const double n = l.head<2>().norm();
  // About 0.1 px at fr1's focal length: shorter segments have no usable direction.
  if (!(n > 2e-4)) return false;
  out->P = c.start_source;
  out->Q = c.end_source;
  out->l = l / n;
  out->half_length = 0.5 * (b - a).norm();
  return true;
}

Isometry3 Retract(const Vec6& xi, const Isometry3& T) {
  Isometry3 D = Isometry3::Identity();
  D.linear() = ExpSO3(xi.tail<3>());
  D.translation() = xi.head<3>();
  Isometry3 out = D * T;
  // Re-orthonormalise so that thousands of compositions do not drift off SO(3).
  out.linear() = Quat(out.linear()).normalized().toRotationMatrix();
  return out;
}

Block PointBlock(const PreparedPoint& pt, const Isometry3& T, double focal_px, bool with_jacobian) {
  Block b;
  b.dim = 2;
  const Vec3 p = T * pt.X;
  if (p.z() <= kMinDepth) return b;
  b.valid = true;
  b.r = focal_px * (p.head<2>() / p.z() - pt.m);
  if (with_jacobian) b.J = focal_px * ProjectionJacobian(p) * PerturbationJacobian(p);
  return b;
}

Block DepthBlock(const PreparedPoint& pt, double z_meas_m, const Isometry3& T, double bf_px_m, bool with_jacobian) {
  Block b;
  b.dim = 1;
  const Vec3 p = T * pt.X;
  if (p.z() <= kMinDepth || z_meas_m <= 0.0) return b;
  b.valid = true;
  b.r(0) = DisparityResidual(bf_px_m, 1.0 / z_meas_m, p.z());
  if (with_jacobian) {
    // d(-1/z)/dp = e3ᵀ / z²
    const Eigen::RowVector3d dz(0.0, 0.0, bf_px_m / (p.z() * p.z()));
    b.J.row(0) = dz * PerturbationJacobian(p);
  }
  return b;
}

Block LineDistanceBlock(const PreparedLine& ln, const Isometry3& T, double focal_px, bool with_jacobian) {
  Block b;
  b.dim = 2;
  const Vec3 p[2] = {T * ln.P, T * ln.Q};
  if (p[0].z() <= kMinDepth || p[1].z() <= kMinDepth) return b;
  b.valid = true;
  for (int k = 0; k < 2; ++k) {
    const double d = ln.l.dot(p[k]) / p[k].z();
    b.r(k) = focal_px * d;
    if (with_jacobian) {
      // d(l·p / z)/dp = (lᵀ - d e3ᵀ) / z
      Eigen::RowVector3d dd = ln.l.transpose();
      dd(2) -= d;
      dd /= p[k].z();
      b.J.row(k) = focal_px * dd * PerturbationJacobian(p[k]);
    }
  }
  return b;
}

Block LineOrientationBlock(const PreparedLine& ln, const Isometry3& T, double focal_px, bool with_jacobian) {
  Block b;
  b.dim = 1;
  const Vec3 p1 = T * ln.P, p2 = T * ln.Q;
  if (p1.z() <= kMinDepth || p2.z() <= kMinDepth) return b;
  const Vec2 delta = p2.head<2>() / p2.z() - p1.head<2>() / p1.z();
  const double len = delta.norm();
  if (!(len > 1e-9)) return b;
  b.valid = true;
  const Vec2 u = delta / len;
  const Vec2 n = ln.l.head<2>();
  const double s = focal_px * ln.half_length;
  b.r(0) = s * n.dot(u);
  if (with_jacobian) {
    const Eigen::RowVector2d dr_ddelta = s * n.transpose() * (Eigen::Matrix2d::Identity() - u * u.transpose()) / len;
    b.J.row(0) = dr_ddelta * (ProjectionJacobian(p2) * PerturbationJacobian(p2) -
                              ProjectionJacobian(p1) * PerturbationJacobian(p1));
  }
  return b;
}

}  // namespace cme_internal
}  // namespace mmvo
