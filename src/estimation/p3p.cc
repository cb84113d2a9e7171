#include "estimation/p3p.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mmvo {
namespace p3p_internal {

namespace {

// det[a b c] of three columns.
double Det(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// One real root of c3 g³ + c2 g² + c1 g + c0 (c3 != 0): Cardano's formula, the largest of three
// real roots by the trigonometric form, then polished by Newton's method on the cubic itself.
double CubicRealRoot(double c3, double c2, double c1, double c0) {
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  double t;
  if (disc >= 0.0) {
    const double s = std::sqrt(disc);
    t = std::cbrt(-0.5 * q + s) + std::cbrt(-0.5 * q - s);
  } else {  // p < 0 here
    const double r = std::sqrt(-p / 3.0);
    const double arg = std::clamp(-0.5 * q / (r * r * r), -1.0, 1.0);
    t = 2.0 * r * std::cos(std::acos(arg) / 3.0);
  }
  double g = t - a / 3.0;
  for (int it = 0; it < 3; ++it) {
    const double f = ((g + a) * g + b) * g + c;
    const double df = (3.0 * g + 2.0 * a) * g + b;
    if (std::abs(df) < 1e-300) break;
    g -= f / df;
  }
  return g;
}

// Gauss-Newton on the three distance equations Λᵀ Mk Λ = ak, from a solution of the degenerate
// conic (removes the round-off of the eigen decomposition).
void RefineLambda(const Mat3 M[3], const double a[3], Vec3* lambda) {
  const auto residual = [&](const Vec3& l) {
    return Vec3(l.dot(M[0] * l) - a[0], l.dot(M[1] * l) - a[1], l.dot(M[2] * l) - a[2]);
  };
  Vec3 r = residual(*lambda);
  for (int it = 0; it < 5 && r.squaredNorm() > 0.0; ++it) {
    Mat3 J;
    for (int k = 0; k < 3; ++k) J.row(k) = 2.0 * (M[k] * *lambda).transpose();
    const double det = J.determinant();
    if (std::abs(det) < 1e-14) return;
    const Vec3 next = *lambda - J.inverse() * r;
    const Vec3 r_next = residual(next);
    if (r_next.squaredNorm() >= r.squaredNorm()) return;
    *lambda = next;
    r = r_next;
  }
}

}  // namespace

int SolveP3P(const Vec3 x[3], const Vec3 y_in[3], Isometry3 poses[4]) {
  Vec3 y[3];
  for (int i = 0; i < 3; ++i) {
    const double n = y_in[i].norm();
    if (!(n > 0.0) || !std::isfinite(n)) return 0;
    y[i] = y_in[i] / n;
  }
  const Vec3 d12 = x[0] - x[1], d13 = x[0] - x[2], d23 = x[1] - x[2];
  const Vec3 normal = d12.cross(d13);
  const double scale2 = std::max({d12.squaredNorm(), d13.squaredNorm(), d23.squaredNorm()});
  if (!(scale2 > 0.0) || normal.squaredNorm() < 1e-18 * scale2 * scale2) return 0;  // collinear
  const double a[3] = {d12.squaredNorm(), d13.squaredNorm(), d23.squaredNorm()};
  const double c12 = y[0].dot(y[1]), c13 = y[0].dot(y[2]), c23 = y[1].dot(y[2]);
  Mat3 M[3];
  M[0] << 1.0, -c12, 0.0, -c12, 1.0, 0.0, 0.0, 0.0, 0.0;
  M[1] << 1.0, 0.0, -c13, 0.0, 0.0, 0.0, -c13, 0.0, 1.0;
  M[2] << 0.0, 0.0, 0.0, 0.0, 1.0, -c23, 0.0, -c23, 1.0;
  // Homogeneous conics through the solution: Λᵀ D1 Λ = 0, Λᵀ D2 Λ = 0.
  const Mat3 D1 = a[2] * M[0] - a[0] * M[2];
  const Mat3 D2 = a[2] * M[1] - a[1] * M[2];

  // det(D1 + g D2) = c3 g³ + c2 g² + c1 g + c0, column by column.
  const Vec3 p1 = D1.col(0), p2 = D1.col(1), p3 = D1.col(2);
  const Vec3 q1 = D2.col(0), q2 = D2.col(1), q3 = D2.col(2);
  const double c3 = Det(q1, q2, q3);
  const double c2 = Det(p1, q2, q3) + Det(q1, p2, q3) + Det(q1, q2, p3);
  const double c1 = Det(q1, p2, p3) + Det(p1, q2, p3) + Det(p1, p2, q3);
  const double c0 = Det(p1, p2, p3);
  const double cmax = std::max({std::abs(c0), std::abs(c1), std::abs(c2), std::abs(c3)});
  if (!(cmax > 0.0) || !std::isfinite(cmax)) return 0;
  // A vanishing leading coefficient: D2 itself is degenerate (the root at infinity).
  const Mat3 D0 = std::abs(c3) < 1e-12 * cmax ? D2 : Mat3(D1 + CubicRealRoot(c3, c2, c1, c0) * D2);

  // D0 is rank two: σa (ea·Λ)² + σb (eb·Λ)² = 0 with σa σb < 0, two planes through the origin.
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(D0);
  const Vec3& sigma = eig.eigenvalues();
  int null = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(sigma(k)) < std::abs(sigma(null))) null = k;
  }
  const int ia = (null + 1) % 3, ib = (null + 2) % 3;
  if (!(sigma(ia) * sigma(ib) < 0.0)) return 0;
  const Vec3 ea = eig.eigenvectors().col(ia), eb = eig.eigenvectors().col(ib);
  const double s = std::sqrt(-sigma(ib) / sigma(ia));

  int count = 0;
  for (const double sign : {1.0, -1.0}) {
    const Vec3 n = (ea - sign * s * eb).normalized();
    // An orthonormal basis (u, v) of the plane n·Λ = 0.
    const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = n.cross(helper).normalized();
    const Vec3 v = n.cross(u);
    // On the plane both conics are proportional; the one that does not vanish there decides.
    Eigen::Matrix2d Q;
    Eigen::Matrix2d Q1, Q2;
    Q1 << u.dot(D1 * u), u.dot(D1 * v), v.dot(D1 * u), v.dot(D1 * v);
    Q2 << u.dot(D2 * u), u.dot(D2 * v), v.dot(D2 * u), v.dot(D2 * v);
    Q = Q1.norm() >= Q2.norm() ? Q1 : Q2;
    const double q00 = Q(0, 0), q01 = 0.5 * (Q(0, 1) + Q(1, 0)), q11 = Q(1, 1);
    const double disc = q01 * q01 - q00 * q11;
    if (disc < 0.0) continue;
    const double root = std::sqrt(disc);
    for (const double branch : {1.0, -1.0}) {
      Vec3 dir;
      if (std::abs(q00) >= std::abs(q11)) {
        if (std::abs(q00) < 1e-300) continue;
        dir = ((-q01 + branch * root) / q00) * u + v;  // α/β, β = 1
      } else {
        dir = u + ((-q01 + branch * root) / q11) * v;  // β/α, α = 1
      }
      if (dir.x() < 0.0) dir = -dir;
      if (!(dir.x() > 0.0 && dir.y() > 0.0 && dir.z() > 0.0)) continue;  // in front of the camera
      double num = 0.0, den = 0.0;
      for (int k = 0; k < 3; ++k) {
        num += a[k];
        den += dir.dot(M[k] * dir);
      }
      if (!(den > 0.0)) continue;
      Vec3 lambda = std::sqrt(num / den) * dir;
      RefineLambda(M, a, &lambda);
      if (!(lambda.minCoeff() > 0.0) || !lambda.allFinite()) continue;
      const Vec3 X1 = lambda(0) * y[0], X2 = lambda(1) * y[1], X3 = lambda(2) * y[2];
      const Vec3 b12 = X1 - X2, b13 = X1 - X3;
      Mat3 A, B;
      A << d12, d13, normal;
      B << b12, b13, b12.cross(b13);
      const Mat3 R = B * A.inverse();
      if (!R.allFinite()) continue;
      // Round-off leaves R a little off SO(3): the nearest rotation.
      Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Mat3 Rn = svd.matrixU() * svd.matrixV().transpose();
      if (Rn.determinant() < 0.0) continue;
      Isometry3 T = Isometry3::Identity();
      T.linear() = Rn;
      T.translation() = (X1 + X2 + X3) / 3.0 - Rn * ((x[0] + x[1] + x[2]) / 3.0);
      // The two planes (and two branches) can meet in the same solution.
      bool duplicate = false;
      for (int k = 0; k < count && !duplicate; ++k) {
        duplicate = (poses[k].matrix() - T.matrix()).cwiseAbs().maxCoeff() < 1e-9 * (1.0 + T.translation().norm());
      }
      if (!duplicate && count < 4) poses[count++] = T;
    }
  }
  return count;
}

}  // namespace p3p_internal
}  // namespace mmvo
