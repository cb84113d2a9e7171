#include "mmvo/estimation/cme.h"

#include <spdlog/spdlog.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "estimation/cme_problem.h"
#include "estimation/cme_residuals.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/estimation/observation.h"

namespace mmvo {

namespace {

using cme_internal::Block;
using cme_internal::Mat6;
using cme_internal::Vec6;

using cme_internal::Evaluation;
using cme_internal::IrlsWeight;
using cme_internal::kInvalidErrorPx;
using cme_internal::Loss;
using cme_internal::ParseLoss;
using cme_internal::Problem;
using cme_internal::Rho;

Problem Prepare(const CmeOptions& o, const CmeInput& in, const PinholeCamera& camera) {
  if (in.points_source.size() != in.pixels_target.size()) {
    throw InvalidInput("RefinePoseCme: " + std::to_string(in.points_source.size()) + " points but " +
                       std::to_string(in.pixels_target.size()) + " pixels");
  }
  if (!in.point_sigma_px.empty() && in.point_sigma_px.size() != in.points_source.size()) {
    throw InvalidInput("RefinePoseCme: " + std::to_string(in.point_sigma_px.size()) + " point sigmas for " +
                       std::to_string(in.points_source.size()) + " points");
  }
  if (!in.depth_target_m.empty() && in.depth_target_m.size() != in.points_source.size()) {
    throw InvalidInput("RefinePoseCme: " + std::to_string(in.depth_target_m.size()) + " target depths for " +
                       std::to_string(in.points_source.size()) + " points");
  }
  for (const double sigma : in.point_sigma_px) {
    if (!(sigma > 0.0)) throw InvalidInput("RefinePoseCme: point sigmas must be positive");
  }
  Problem p;
  p.focal_px = 0.5 * (camera.options().fx + camera.options().fy);
  p.orientation = o.line_residual == "orientation";
  p.line_weight = o.line_weight;
  p.depth_bf_px_m = o.depth_bf_px_m;
  p.rotation_prior = in.rotation_prior;
  if (p.rotation_prior.enabled &&
      !(p.rotation_prior.sqrt_information.allFinite() && p.rotation_prior.R_target_source.allFinite())) {
    throw InvalidInput("RefinePoseCme: the rotation prior is not finite");
  }
  for (size_t i = 0; i < in.points_source.size(); ++i) {
    p.points.push_back(cme_internal::PreparePoint(camera, in.points_source[i], in.pixels_target[i]));
    p.point_ids.push_back(static_cast<int>(i));
    p.point_inv_sigma.push_back(in.point_sigma_px.empty() ? 1.0 : 1.0 / in.point_sigma_px[i]);
    p.point_depth_m.push_back(in.depth_target_m.empty() ? 0.0 : in.depth_target_m[i]);
  }
  for (size_t i = 0; i < in.lines.size(); ++i) {
    cme_internal::PreparedLine l;
    if (!cme_internal::PrepareLine(camera, in.lines[i], &l)) continue;
    p.lines.push_back(l);
    p.line_ids.push_back(static_cast<int>(i));
  }
  p.point_active.assign(p.points.size(), 1);
  p.line_active.assign(p.lines.size(), 1);
  return p;
}

// A point block in units of its observation's standard deviation (times 1 px): a keypoint
// detected at pyramid level k is located to scale_factor^k px, so its residual counts that much less.
Block PointBlockAt(const Problem& p, size_t i, const Isometry3& T, bool jac) {
  Block b = cme_internal::PointBlock(p.points[i], T, p.focal_px, jac);
  const double s = p.point_inv_sigma[i];
  if (s != 1.0) {
    b.r *= s;
    if (jac) b.J *= s;
  }
  return b;
}

Block LineBlock(const Problem& p, size_t i, const Isometry3& T, bool jac) {
  return p.orientation ? cme_internal::LineOrientationBlock(p.lines[i], T, p.focal_px, jac)
                       : cme_internal::LineDistanceBlock(p.lines[i], T, p.focal_px, jac);
}

// Calls f(block, weight) for every active line block and the rotation prior's rows at T: the
// blocks after the points' (AddPointBlocks).
template <class F>
void ForEachOtherBlock(const Problem& p, const Isometry3& T, bool jac, F&& f) {
  if (p.line_weight > 0.0) {
    for (size_t i = 0; i < p.lines.size(); ++i) {
      if (p.line_active[i]) f(LineBlock(p, i, T, jac), p.line_weight);
    }
  }
  if (p.rotation_prior.enabled) {
    // d Log(Exp(phi) R R_prior^T) / d phi ~ I near the prior (first order).
    const Vec3 e =
        p.rotation_prior.sqrt_information * LogSO3(T.linear() * p.rotation_prior.R_target_source.transpose());
    for (int k = 0; k < 3; ++k) {
      Block b;
      b.dim = 1;
      b.valid = true;
      b.robust = false;
      b.r(0) = e(k);
      if (jac) b.J.block<1, 3>(0, 3) = p.rotation_prior.sqrt_information.row(k);
      f(b, 1.0);
    }
  }
}

// A block's share of the robust cost (an invalid block is charged kInvalidErrorPx).
double BlockCost(const Block& b, double w, Loss loss, double k) {
  const double s = b.valid ? b.r.head(b.dim).squaredNorm() : kInvalidErrorPx * kInvalidErrorPx;
  return w * (b.robust ? Rho(loss, k, s) : s);
}

double Cost(const Problem& p, const Isometry3& T, Loss loss, double k) {
  Evaluation e;
  cme_internal::AddPointBlocks(p, T, loss, k, false, &e);
  ForEachOtherBlock(p, T, false, [&](const Block& b, double w) { e.cost += BlockCost(b, w, loss, k); });
  return e.cost;
}

// One pass at T: LM needs the cost of a candidate and, once it is accepted, its normal equations;
// computing both together (instead of a cost pass, then a Jacobian pass over the same blocks) does
// one pass per LM step instead of two, at the price of Jacobians for rejected candidates, and leaves
// Summarise() nothing to recompute. Same values as the separate passes (same block order); measured
// on 723 points with depth, 9 iterations: 0.88 ms against 1.13 ms a refinement.
void Evaluate(const Problem& p, const Isometry3& T, Loss loss, double k, Evaluation* out) {
  Evaluation& e = *out;
  e = Evaluation{};
  cme_internal::AddPointBlocks(p, T, loss, k, true, &e);
  ForEachOtherBlock(p, T, true, [&](const Block& b, double w) {
    e.cost += BlockCost(b, w, loss, k);
    if (!b.valid) return;
    const double norm = b.r.head(b.dim).norm();
    const double wi = w * (b.robust ? IrlsWeight(loss, k, norm) : 1.0);
    // Fixed-size products for the two block sizes (a runtime-sized J goes through Eigen's general
    // matrix product: measured 5 % of a full_map replay).
    if (b.dim == 2) {
      e.H.noalias() += wi * b.J.transpose() * b.J;
      e.g.noalias() += wi * b.J.transpose() * b.r;
    } else {
      const Vec6 j = b.J.row(0).transpose();
      e.H.noalias() += (wi * j) * j.transpose();
      e.g.noalias() += (wi * b.r(0)) * j;
    }
    e.weighted_ss += wi * norm * norm;
    e.rows += b.dim;
  });
}

struct PassResult {
  int iterations = 0;
  bool converged = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// Levenberg–Marquardt with IRLS weights recomputed at every accepted estimate. A step is accepted
// only when it lowers the robust cost, so the iteration is monotone in the cost it reports.
// `at_T` receives the evaluation at the final estimate.
PassResult RunPass(const Problem& p, const CmeOptions& o, Loss loss, double k, Isometry3* T, Evaluation* at_T) {
  PassResult res;
  Evaluation current, candidate_eval;
  Evaluate(p, *T, loss, k, &current);
  res.initial_cost = current.cost;
  double lambda = o.initial_lambda;
  while (res.iterations < o.max_iterations) {
    ++res.iterations;
    const Mat6& H = current.H;
    Mat6 A = H;
    // Damping relative to the diagonal, with a floor so that an unobserved direction stays solvable.
    const double floor = 1e-12 * std::max(1.0, H.diagonal().maxCoeff());
    for (int d = 0; d < 6; ++d) A(d, d) += lambda * std::max(H(d, d), floor) + floor;
    const Vec6 xi = A.ldlt().solve(-current.g);
    if (!xi.allFinite()) break;
    const Isometry3 candidate = cme_internal::Retract(xi, *T);
    Evaluate(p, candidate, loss, k, &candidate_eval);
    if (candidate_eval.cost < current.cost) {
      const double decrease = (current.cost - candidate_eval.cost) / std::max(current.cost, 1e-300);
      *T = candidate;
      std::swap(current, candidate_eval);
      lambda = std::max(lambda / 3.0, 1e-12);
      if (xi.norm() < o.min_step_norm || decrease < o.min_relative_decrease) {
        res.converged = true;
        break;
      }
    } else {
      if (xi.norm() < o.min_step_norm) {  // no better point within numerical reach
        res.converged = true;
        break;
      }
      lambda *= 4.0;
      if (lambda > 1e12) break;
    }
  }
  res.final_cost = current.cost;
  *at_T = current;
  return res;
}

// Fills statistics, inlier lists and the covariance of the report at T (`at_T`: the evaluation at
// T). Returns false when JᵀWJ is singular (the pose is not determined by the data).
bool Summarise(const Problem& p, const CmeOptions& o, const Isometry3& T, const Evaluation& at_T, CmeReport* r) {
  double sp = 0.0, sl = 0.0;
  int rows_p = 0, rows_l = 0;
  r->inlier_points.clear();
  r->inlier_lines.clear();
  for (size_t i = 0; i < p.points.size(); ++i) {
    if (!p.point_active[i]) continue;
    const Block b = PointBlockAt(p, i, T, false);
    if (!b.valid || b.r.norm() > o.inlier_threshold_px) continue;
    sp += b.r.squaredNorm();
    rows_p += 2;
    r->inlier_points.push_back(p.point_ids[i]);
  }
  for (size_t i = 0; i < p.lines.size(); ++i) {
    if (!p.line_active[i]) continue;
    const Block b = LineBlock(p, i, T, false);
    if (!b.valid || b.r.head(b.dim).norm() > o.inlier_threshold_px) continue;
    sl += b.r.head(b.dim).squaredNorm();
    rows_l += b.dim;
    r->inlier_lines.push_back(p.line_ids[i]);
  }
  r->num_inlier_points = static_cast<int>(r->inlier_points.size());
  r->num_inlier_lines = static_cast<int>(r->inlier_lines.size());
  r->point_rmse_px = rows_p > 0 ? std::sqrt(sp / rows_p) : 0.0;
  r->line_rmse_px = rows_l > 0 ? std::sqrt(sl / rows_l) : 0.0;

  // sigma² from the IRLS-weighted residuals; H in px² per (m, rad)², so Sigma in (m, rad)².
  const Mat6& H = at_T.H;
  const double sigma2 = at_T.rows > 6 ? at_T.weighted_ss / (at_T.rows - 6) : 0.0;
  Eigen::SelfAdjointEigenSolver<Mat6> eig(H);
  if (eig.info() == Eigen::Success && eig.eigenvalues()(0) > 1e-9 * std::max(1.0, eig.eigenvalues()(5))) {
    r->covariance = sigma2 * H.inverse();
    return true;
  }
  r->covariance.setZero();
  return false;
}

bool EnoughData(const Problem& p, const CmeOptions& o, CmeReport* r) {
  r->num_points = static_cast<int>(std::count(p.point_active.begin(), p.point_active.end(), 1));
  r->num_lines = o.line_weight > 0.0 ? static_cast<int>(std::count(p.line_active.begin(), p.line_active.end(), 1)) : 0;
  if (r->num_points >= o.min_points || r->num_lines >= o.min_lines) return true;
  r->failure = "too few correspondences: " + std::to_string(r->num_points) + " points (min_points " +
               std::to_string(o.min_points) + ") and " + std::to_string(r->num_lines) + " usable lines (min_lines " +
               std::to_string(o.min_lines) + ")";
  return false;
}

// Final checks shared by both arrangements; on success stores the pose.
bool Finish(const Problem& p, const CmeOptions& o, const Isometry3& T, const Evaluation& at_T, Isometry3* out,
            CmeReport* r) {
  if (!T.matrix().allFinite()) {
    r->failure = "refinement diverged (non-finite pose)";
    return false;
  }
  const bool determined = Summarise(p, o, T, at_T, r);
  if (r->num_inlier_points < o.min_points && r->num_inlier_lines < o.min_lines) {
    r->failure = "too few inliers after refinement: " + std::to_string(r->num_inlier_points) + " points, " +
                 std::to_string(r->num_inlier_lines) + " lines";
    return false;
  }
  if (!determined) {
    r->failure = "degenerate geometry: JᵀWJ is singular";
    return false;
  }
  *out = T;
  r->success = true;
  return true;
}

}  // namespace

bool RefinePoseCme(const CmeOptions& options, const CmeInput& input, const PinholeCamera& camera,
                   Isometry3* T_target_source, CmeReport* report) {
  *report = CmeReport{};
  report->mode = "refine";
  const Loss loss = ParseLoss(options.loss);
  const double k = options.loss_scale_px;
  const Problem p = Prepare(options, input, camera);
  if (!EnoughData(p, options, report)) return false;
  Isometry3 T = *T_target_source;
  Evaluation at_T;
  const PassResult pass = RunPass(p, options, loss, k, &T, &at_T);
  report->iterations = pass.iterations;
  report->converged = pass.converged;
  report->initial_cost = pass.initial_cost;
  report->final_cost = pass.final_cost;
  return Finish(p, options, T, at_T, T_target_source, report);
}

namespace {

// The gated refinement of RefinePoseGated on a prepared problem, from *T (the pose the wide pass
// starts at); r->initial_cost is the final loss's cost at that start over the gated blocks.
bool GatedRefinement(Problem& p, const CmeOptions& o, double gate_px, Isometry3* T, Isometry3* out, CmeReport* r) {
  const Loss loss = ParseLoss(o.loss);
  const double k = o.loss_scale_px;
  // With no robust loss the wide pass is still a plain LS pass; gating does the outlier work.
  const double k_wide = k * o.wide_scale_factor;
  const Isometry3 T_start = *T;
  Evaluation at_T;
  const PassResult wide = RunPass(p, o, loss, k_wide, T, &at_T);
  for (size_t i = 0; i < p.points.size(); ++i) {
    const Block b = PointBlockAt(p, i, *T, false);
    p.point_active[i] = b.valid && b.r.norm() <= gate_px;
  }
  for (size_t i = 0; i < p.lines.size(); ++i) {
    const Block b = LineBlock(p, i, *T, false);
    p.line_active[i] = b.valid && b.r.head(b.dim).norm() <= gate_px;
  }
  CmeReport gated;
  if (!EnoughData(p, o, &gated)) {
    r->failure = "after gating: " + gated.failure;
    return false;
  }
  // Over the gated set and the final loss, so that it compares with final_cost.
  r->initial_cost = Cost(p, T_start, loss, k);
  const PassResult fine = RunPass(p, o, loss, k, T, &at_T);
  r->iterations = wide.iterations + fine.iterations;
  r->converged = fine.converged;
  r->final_cost = fine.final_cost;
  r->num_points = gated.num_points;
  r->num_lines = gated.num_lines;
  return Finish(p, o, *T, at_T, out, r);
}

// The thesis's §6 suggestion: points and lines decide the inlier set together, started from the
// better of the motion prior and the PnP pose at the wide scale.
bool JointEstimate(const CmeOptions& o, const CmeInput& input, const PinholeCamera& camera, const Isometry3& prior,
                   const Isometry3* pnp_pose, Isometry3* out, CmeReport* r) {
  const Loss loss = ParseLoss(o.loss);
  const double k_wide = o.loss_scale_px * o.wide_scale_factor;
  Problem p = Prepare(o, input, camera);
  if (!EnoughData(p, o, r)) return false;
  Isometry3 T = prior;
  r->started_from_prior = true;
  if (pnp_pose != nullptr && Cost(p, *pnp_pose, loss, k_wide) <= Cost(p, prior, loss, k_wide)) {
    T = *pnp_pose;
    r->started_from_prior = false;
  }
  return GatedRefinement(p, o, o.gate_px, &T, out, r);
}

}  // namespace

bool RefinePoseGated(const CmeOptions& options, double gate_px, const CmeInput& input, const PinholeCamera& camera,
                     Isometry3* T_target_source, CmeReport* report) {
  *report = CmeReport{};
  report->mode = "gated";
  Problem p = Prepare(options, input, camera);
  if (!EnoughData(p, options, report)) return false;
  Isometry3 T = *T_target_source;
  return GatedRefinement(p, options, gate_px, &T, T_target_source, report);
}

double PointSigmaPx(const CmeOptions& options, double scale_factor, int octave) {
  return options.octave_sigmas ? OctaveSigmaPx(scale_factor, octave) : 1.0;
}

CmeInput CmeInput::WithPoints(const std::vector<int>& indices) const {
  CmeInput subset;
  subset.lines = lines;
  subset.rotation_prior = rotation_prior;
  for (const int i : indices) {
    subset.points_source.push_back(points_source[i]);
    subset.pixels_target.push_back(pixels_target[i]);
    if (!point_sigma_px.empty()) subset.point_sigma_px.push_back(point_sigma_px[i]);
    if (!depth_target_m.empty()) subset.depth_target_m.push_back(depth_target_m[i]);
  }
  return subset;
}

bool EstimatePoseCme(const CmeOptions& options, const PnpRansacOptions& pnp_options, const CmeInput& input,
                     const PinholeCamera& camera, const Isometry3& T_target_source_prior, Isometry3* T_target_source,
                     CmeReport* report, PnpReport* pnp_report) {
  *report = CmeReport{};
  report->mode = options.mode;
  Isometry3 T_pnp = T_target_source_prior;
  const bool pnp_ok = EstimatePosePnpRansac(pnp_options, input.points_source, input.pixels_target, camera,
                                            T_target_source_prior, &T_pnp, pnp_report);
  if (!options.enabled) {
    report->failure = "disabled";
    if (pnp_ok) *T_target_source = T_pnp;
    return pnp_ok;
  }
  bool ok = false;
  if (options.mode == "joint") {
    ok = JointEstimate(options, input, camera, T_target_source_prior, pnp_ok ? &T_pnp : nullptr, T_target_source,
                       report);
  } else {
    if (!pnp_ok) {
      report->failure = "PnP-RANSAC failed: " + pnp_report->failure;
      return false;
    }
    const CmeInput subset = input.WithPoints(pnp_report->inliers);
    Isometry3 T = T_pnp;
    ok = RefinePoseCme(options, subset, camera, &T, report);
    report->mode = options.mode;
    if (ok) {
      *T_target_source = T;
      for (int& i : report->inlier_points) i = pnp_report->inliers[i];  // back to input indices
    }
  }
  if (!ok && pnp_ok) {
    Logger("tracking")->debug("CME ({}) failed: {}; keeping the PnP pose", options.mode, report->failure);
    *T_target_source = T_pnp;
    return true;
  }
  return ok;
}

}  // namespace mmvo
