// CME's written-out point pass (cme_point_pass.cc) against the reference blocks it replaces
// (PointBlock, DepthBlock of cme_residuals.cc): the same cost, normal equations, weighted sum of
// squares and row count, for every loss, with points behind the camera and points without depth.
#include <gtest/gtest.h>

#include <random>

#include "common/test_support.h"
#include "estimation/cme_problem.h"

namespace mmvo {
namespace {

using namespace cme_internal;

// The normal equations summed block by block from the reference residuals, as cme.cc did.
Evaluation Reference(const Problem& p, const Isometry3& T, Loss loss, double k) {
  Evaluation e;
  const auto add = [&](const Block& b) {
    if (!b.valid) {
      e.cost += Rho(loss, k, kInvalidErrorPx * kInvalidErrorPx);
      return;
    }
    const double sq = b.r.head(b.dim).squaredNorm();
    e.cost += Rho(loss, k, sq);
    const double w = IrlsWeight(loss, k, std::sqrt(sq));
    const Eigen::Matrix<double, Eigen::Dynamic, 6> J = b.J.topRows(b.dim);
    e.H += w * J.transpose() * J;
    e.g += w * J.transpose() * b.r.head(b.dim);
    e.weighted_ss += w * sq;
    e.rows += b.dim;
  };
  for (size_t i = 0; i < p.points.size(); ++i) {
    if (!p.point_active[i]) continue;
    Block b = PointBlock(p.points[i], T, p.focal_px, true);
    b.r *= p.point_inv_sigma[i];
    b.J *= p.point_inv_sigma[i];
    add(b);
    if (p.depth_bf_px_m > 0.0 && p.point_depth_m[i] > 0.0) {
      Block d = DepthBlock(p.points[i], p.point_depth_m[i], T, p.depth_bf_px_m, true);
      d.r *= p.point_inv_sigma[i];
      d.J *= p.point_inv_sigma[i];
      add(d);
    }
  }
  return e;
}

Problem RandomProblem(std::mt19937* rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(0.5, 5.0), unit(0.0, 1.0);
  Problem p;
  p.focal_px = 520.0;
  p.depth_bf_px_m = 40.0;
  for (int i = 0; i < n; ++i) {
    PreparedPoint pt;
    const double pz = z(*rng);
    const double py = u(*rng);
    pt.X = Vec3(u(*rng), py, pz);
    if (i % 17 == 0) pt.X.z() = -pt.X.z();  // behind the camera: invalid blocks
    const double my = 0.5 * u(*rng);
    pt.m = Vec2(0.5 * u(*rng), my);
    p.points.push_back(pt);
    p.point_ids.push_back(i);
    p.point_inv_sigma.push_back(1.0 / std::pow(1.2, i % 4));
    p.point_depth_m.push_back(i % 5 == 0 ? 0.0 : z(*rng));  // every fifth without depth
    p.point_active.push_back(i % 11 == 0 ? 0 : 1);
  }
  return p;
}

TEST(CmePointPass, AgreesWithTheReferenceBlocks) {
  std::mt19937 rng(7);
  for (const Loss loss : {Loss::kCauchy, Loss::kHuber, Loss::kNone}) {
    for (int trial = 0; trial < 5; ++trial) {
      Problem p = RandomProblem(&rng, 300);
      if (trial == 4) p.depth_bf_px_m = 0.0;  // no depth term at all
      std::uniform_real_distribution<double> u(-0.1, 0.1);
      const double tz = u(rng);
      const double ty = u(rng);
      const double tx = u(rng);
      const double angle = u(rng);
      const Isometry3 T =
          MakeIsometry(Quat(Eigen::AngleAxisd(angle, Vec3(0.3, 1.0, -0.2).normalized())), Vec3(tx, ty, tz));
      const double k = 1.5;
      const Evaluation ref = Reference(p, T, loss, k);
      Evaluation fast;
      AddPointBlocks(p, T, loss, k, true, &fast);
      EXPECT_NEAR(fast.cost, ref.cost, 1e-9 * std::max(1.0, ref.cost));
      EXPECT_NEAR(fast.weighted_ss, ref.weighted_ss, 1e-9 * std::max(1.0, ref.weighted_ss));
      EXPECT_EQ(fast.rows, ref.rows);
      EXPECT_LT((fast.H - ref.H).norm(), 1e-9 * ref.H.norm());
      EXPECT_LT((fast.g - ref.g).norm(), 1e-9 * std::max(1.0, ref.g.norm()));
      EXPECT_TRUE(fast.H.isApprox(fast.H.transpose()));
      // The cost-only pass gives the same cost and leaves the normal equations alone.
      Evaluation cost_only;
      AddPointBlocks(p, T, loss, k, false, &cost_only);
      EXPECT_NEAR(cost_only.cost, ref.cost, 1e-9 * std::max(1.0, ref.cost));
      EXPECT_EQ(cost_only.rows, 0);
      EXPECT_TRUE(cost_only.H.isZero());
    }
  }
}

TEST(CmePointPass, AddsToWhatTheEvaluationHolds) {
  std::mt19937 rng(3);
  const Problem p = RandomProblem(&rng, 50);
  const Isometry3 T = Isometry3::Identity();
  Evaluation once;
  AddPointBlocks(p, T, Loss::kCauchy, 1.5, true, &once);
  Evaluation twice = once;
  AddPointBlocks(p, T, Loss::kCauchy, 1.5, true, &twice);
  EXPECT_NEAR(twice.cost, 2.0 * once.cost, 1e-9 * once.cost);
  EXPECT_LT((twice.H - 2.0 * once.H).norm(), 1e-9 * once.H.norm());
  EXPECT_EQ(twice.rows, 2 * once.rows);
}

}  // namespace
}  // namespace mmvo
