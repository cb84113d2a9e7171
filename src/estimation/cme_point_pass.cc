#include "estimation/cme_problem.h"

namespace mmvo::cme_internal {
namespace {

constexpr double kMinDepth = 1e-6;  // as PointBlock / DepthBlock

// Normal equations of 6 parameters: the 21 entries of H's lower triangle (row by row) and g.
struct Accumulator {
  double h[21] = {};
  double g[6] = {};

  // One row j (6 entries) with residual r and weight w.
  void AddRow(const double* j, double r, double w) {
    int n = 0;
    for (int a = 0; a < 6; ++a) {
      const double wja = w * j[a];
      g[a] += wja * r;
      for (int b = 0; b <= a; ++b) h[n++] += wja * j[b];
    }
  }
  // Two rows of one block with one weight.
  void AddRows(const double* j0, const double* j1, double r0, double r1, double w) {
    int n = 0;
    for (int a = 0; a < 6; ++a) {
      const double w0 = w * j0[a], w1 = w * j1[a];
      g[a] += w0 * r0 + w1 * r1;
      for (int b = 0; b <= a; ++b) h[n++] += w0 * j0[b] + w1 * j1[b];
    }
  }
  void AddTo(Evaluation* e) const {
    int n = 0;
    for (int a = 0; a < 6; ++a) {
      e->g(a) += g[a];
      for (int b = 0; b <= a; ++b, ++n) {
        e->H(a, b) += h[n];
        if (b != a) e->H(b, a) += h[n];
      }
    }
  }
};

// The robust cost of a pass's blocks and each block's IRLS weight. Cauchy's k² log(1 + s/k²) is
// summed as k² log of the product of eight blocks' (1 + s/k²) at a time: one log for eight blocks
// (one per block measured as much time as the rest of the pass). The product is flushed early once
// above 1e150, so it stays inside double's range for any residual a point in front of the camera
// has; the sum differs from the per-block one by rounding only.
class LossSum {
 public:
  LossSum(Loss loss, double k) : loss_(loss), k_(k), k2_(k * k), inv_k2_(1.0 / (k * k)) {}

  // A valid block with squared norm `sq` [px²]; returns its IRLS weight.
  double Add(double sq) {
    if (loss_ == Loss::kCauchy) {
      const double factor = 1.0 + sq * inv_k2_;
      product_ *= factor;
      if (++pending_ == kBlocksPerLog || product_ > kMaxProduct) Flush();
      return 1.0 / factor;
    }
    cost_ += Rho(loss_, k_, sq);
    return IrlsWeight(loss_, k_, std::sqrt(sq));
  }
  void AddCost(double cost) { cost_ += cost; }
  double Cost() {
    Flush();
    return cost_;
  }

 private:
  static constexpr int kBlocksPerLog = 8;
  static constexpr double kMaxProduct = 1e150;
  void Flush() {
    if (pending_ == 0) return;
    cost_ += k2_ * std::log(product_);
    product_ = 1.0;
    pending_ = 0;
  }
  Loss loss_;
  double k_, k2_, inv_k2_;
  double cost_ = 0.0;
  double product_ = 1.0;
  int pending_ = 0;
};

}  // namespace

void AddPointBlocks(const Problem& p, const Isometry3& T, Loss loss, double k, bool normal_equations, Evaluation* e) {
  const Mat3 R = T.linear();
  const Vec3 t = T.translation();
  const double f = p.focal_px;
  const double bf = p.depth_bf_px_m;
  const double invalid_cost = Rho(loss, k, kInvalidErrorPx * kInvalidErrorPx);
  Accumulator acc;
  LossSum cost(loss, k);
  for (size_t i = 0; i < p.points.size(); ++i) {
    if (!p.point_active[i]) continue;
    const PreparedPoint& pt = p.points[i];
    const bool has_depth = bf > 0.0 && p.point_depth_m[i] > 0.0;
    const Vec3 c = R * pt.X + t;
    if (c.z() <= kMinDepth) {
      cost.AddCost(has_depth ? 2.0 * invalid_cost : invalid_cost);
      continue;
    }
    const double s = p.point_inv_sigma[i];
    const double x = c.x(), y = c.y(), z = c.z();
    // Reprojection: f (x/z - m) in units of sigma.
    const double r0 = f * (x / z - pt.m.x()) * s;
    const double r1 = f * (y / z - pt.m.y()) * s;
    const double sq = r0 * r0 + r1 * r1;
    const double w = cost.Add(sq);
    if (normal_equations) {
      const double iz = 1.0 / z, u = x * iz, v = y * iz, fs = f * s;
      // d(f s (x/z, y/z)) / d(rho, phi) for c <- Exp(xi) c: the projection's Jacobian times [I | -[c]x].
      const double j0[6] = {fs * iz, 0.0, -fs * u * iz, -fs * u * v, fs * (1.0 + u * u), -fs * v};
      const double j1[6] = {0.0, fs * iz, -fs * v * iz, -fs * (1.0 + v * v), fs * u * v, fs * u};
      acc.AddRows(j0, j1, r0, r1, w);
      e->weighted_ss += w * sq;
      e->rows += 2;
    }
    if (!has_depth) continue;
    // Depth as a virtual disparity: bf (1/z_meas - 1/z), in units of sigma.
    const double rd = bf * (1.0 / p.point_depth_m[i] - 1.0 / z) * s;
    const double sqd = rd * rd;
    const double wd = cost.Add(sqd);
    if (normal_equations) {
      const double dz = bf / (z * z) * s;
      // d(-1/z)/dc = e3ᵀ / z² times [I | -[c]x], whose third row is (0, 0, 1, y, -x, 0).
      const double jd[6] = {0.0, 0.0, dz, dz * y, -dz * x, 0.0};
      acc.AddRow(jd, rd, wd);
      e->weighted_ss += wd * sqd;
      e->rows += 1;
    }
  }
  e->cost += cost.Cost();
  if (normal_equations) acc.AddTo(e);
}

}  // namespace mmvo::cme_internal
