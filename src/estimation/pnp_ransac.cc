#include "mmvo/estimation/pnp_ransac.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "estimation/p3p.h"
#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void PnpRansacOptions::Visit(OptionVisitor& v) {
  v.Field("max_iterations", &max_iterations, "RANSAC iteration cap", Range::AtLeast(1));
  v.Field("sample_first", &sample_first, "hypotheses from the first N correspondences (0: all)", Range::AtLeast(0));
  v.Field("max_reprojection_px", &max_reprojection_px, "inlier threshold [px]", Range::Positive());
  v.Field("confidence", &confidence, "RANSAC confidence", Range{0.0, 1.0, true});
  v.Field("min_inliers", &min_inliers, "minimum inliers for a pose", Range::AtLeast(4));
  v.Field("seed", &seed, "RANSAC seed", Range::NonNegative());
  v.Field("use_prior_hypothesis", &use_prior_hypothesis, "score the motion prior as a hypothesis");
  v.Field("refine_iterations", &refine_iterations, "inlier re-selection + LM rounds", Range::Closed(0, 10));
}

void PnpRansacOptions::Validate() const {
  PnpRansacOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.pnp");
}

namespace {

// Correspondences in the normalised image plane of the target camera; errors are scaled back to
// pixels with the mean focal length, which is exact for the threshold test up to distortion.
struct NormalisedProblem {
  const std::vector<Vec3>& points;  // the source points, as given
  std::vector<Vec2> normalised;
  double focal_px = 1.0;
};

// Squared reprojection error in pixels; infinity for points behind the camera.
double SquaredErrorPx(const NormalisedProblem& p, const Isometry3& T, size_t i) {
  const Vec3 q = T * p.points[i];
  if (q.z() <= 1e-6) return std::numeric_limits<double>::infinity();
  const double dx = q.x() / q.z() - p.normalised[i].x();
  const double dy = q.y() / q.z() - p.normalised[i].y();
  return (dx * dx + dy * dy) * p.focal_px * p.focal_px;
}

std::vector<int> Inliers(const NormalisedProblem& p, const Isometry3& T, double threshold_px) {
  std::vector<int> out;
  const double t2 = threshold_px * threshold_px;
  for (size_t i = 0; i < p.points.size(); ++i) {
    if (SquaredErrorPx(p, T, i) <= t2) out.push_back(static_cast<int>(i));
  }
  return out;
}

// Whether T has more than `count` inliers: stops as soon as the answer is known (most hypotheses
// are wrong and lose after a few more misses than the best one had), which the full count decides
// the same way.
bool MoreInliersThan(const NormalisedProblem& p, const Isometry3& T, double threshold_px, size_t count) {
  const size_t total = p.points.size();
  if (total <= count) return false;
  const double t2 = threshold_px * threshold_px;
  size_t inliers = 0, misses_left = total - count;  // a hypothesis with this many misses cannot win
  for (size_t i = 0; i < total; ++i) {
    if (SquaredErrorPx(p, T, i) <= t2) {
      if (++inliers > count) return true;
    } else if (--misses_left == 0) {
      return false;
    }
  }
  return false;
}

// Levenberg-Marquardt on the inliers' squared reprojection errors in the normalised image plane
// (the cost of cv::solvePnPRefineLM; 20 iterations or a step below 1e-10 as its termination),
// with the analytic Jacobian of a left perturbation T <- Exp(w, v) T.
bool RefineOnInliers(const NormalisedProblem& p, const std::vector<int>& inliers, Isometry3* T_io) {
  if (inliers.size() < 4) return false;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const auto cost = [&](const Isometry3& T) {
    double c = 0.0;
    for (const int i : inliers) {
      const Vec3 q = T * p.points[i];
      if (q.z() <= 1e-9) return std::numeric_limits<double>::infinity();
      const double dx = q.x() / q.z() - p.normalised[i].x(), dy = q.y() / q.z() - p.normalised[i].y();
      c += dx * dx + dy * dy;
    }
    return c;
  };
  Isometry3 T = *T_io;
  double current = cost(T);
  if (!std::isfinite(current)) return false;
  double lambda = 1e-3;
  for (int iteration = 0; iteration < 20; ++iteration) {
    Mat6 H = Mat6::Zero();
    Vec6 g = Vec6::Zero();
    for (const int i : inliers) {
      const Vec3 q = T * p.points[i];
      const double iz = 1.0 / q.z(), x = q.x() * iz, y = q.y() * iz;
      const Eigen::Vector2d r(x - p.normalised[i].x(), y - p.normalised[i].y());
      // d(x, y)/dq, then dq/d(w, v) = [-[q]x  I].
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << iz, 0.0, -x * iz, 0.0, iz, -y * iz;
      Eigen::Matrix<double, 2, 6> J;
      J.leftCols<3>() = -dproj * Skew(q);
      J.rightCols<3>() = dproj;
      H.noalias() += J.transpose() * J;
      g.noalias() += J.transpose() * r;
    }
    bool stepped = false;
    for (int attempt = 0; attempt < 10 && !stepped; ++attempt) {
      Mat6 A = H;
      A.diagonal() *= 1.0 + lambda;
      const Vec6 delta = -A.ldlt().solve(g);
      if (!delta.allFinite()) return false;
      Isometry3 next = Isometry3::Identity();
      const Mat3 dR = ExpSO3(delta.head<3>());
      next.linear() = dR * T.linear();
      next.translation() = dR * T.translation() + delta.tail<3>();
      const double c = cost(next);
      if (c < current) {
        T = next;
        current = c;
        lambda = std::max(lambda * 0.1, 1e-12);
        stepped = true;
        if (delta.norm() < 1e-10) {
          *T_io = T;
          return T.matrix().allFinite();
        }
      } else {
        lambda *= 10.0;
      }
    }
    if (!stepped) break;  // no step lowers the cost: at the minimum (to round-off)
  }
  if (!T.matrix().allFinite()) return false;
  *T_io = T;
  return true;
}

int RequiredIterations(double confidence, double inlier_ratio, int sample_size, int cap) {
  const double w = std::pow(std::clamp(inlier_ratio, 1e-6, 1.0), sample_size);
  if (w >= 1.0 - 1e-12) return 1;
  const double n = std::log(1.0 - confidence) / std::log(1.0 - w);
  return static_cast<int>(std::min<double>(cap, std::ceil(n)));
}

}  // namespace

bool EstimatePosePnpRansac(const PnpRansacOptions& options, const std::vector<Vec3>& points_source,
                           const std::vector<Vec2>& pixels_target, const PinholeCamera& camera,
                           const Isometry3& T_target_source_prior, Isometry3* T_target_source, PnpReport* report) {
  if (points_source.size() != pixels_target.size()) {
    throw InvalidInput("EstimatePosePnpRansac: points and pixels differ in number");
  }
  *report = PnpReport{};
  const int n = static_cast<int>(points_source.size());
  report->num_correspondences = n;
  if (n < 4) {
    report->failure = "fewer than 4 correspondences";
    return false;
  }

  NormalisedProblem prob{points_source, {}, 0.5 * (camera.options().fx + camera.options().fy)};
  prob.normalised.reserve(n);
  for (const Vec2& px : pixels_target) prob.normalised.push_back(camera.Normalise(px));

  Isometry3 best = T_target_source_prior;
  std::vector<int> best_inliers;
  if (options.use_prior_hypothesis) {
    best_inliers = Inliers(prob, best, options.max_reprojection_px);
    report->prior_was_best = true;
  }

  std::mt19937 rng(static_cast<uint32_t>(options.seed));
  const int pool = options.sample_first >= 4 ? std::min(n, options.sample_first) : n;
  std::uniform_int_distribution<int> pick(0, pool - 1);
  int needed = options.max_iterations;
  int it = 0;
  for (; it < needed; ++it) {
    int idx[4];
    for (int k = 0; k < 4; ++k) {
      bool fresh;
      do {
        idx[k] = pick(rng);
        fresh = std::find(idx, idx + k, idx[k]) == idx + k;
      } while (!fresh);
    }
    // The pose from the first three, chosen among P3P's solutions by the fourth.
    Vec3 x[3], y[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = prob.points[idx[k]];
      y[k] = prob.normalised[idx[k]].homogeneous();
    }
    Isometry3 solutions[4];
    const int num_solutions = p3p_internal::SolveP3P(x, y, solutions);
    if (num_solutions == 0) continue;
    int chosen = 0;
    double chosen_error = std::numeric_limits<double>::infinity();
    for (int k = 0; k < num_solutions; ++k) {
      const double e = SquaredErrorPx(prob, solutions[k], idx[3]);
      if (e < chosen_error) {
        chosen_error = e;
        chosen = k;
      }
    }
    const Isometry3& T = solutions[chosen];
    // Counted first: only a better hypothesis collects its inliers.
    if (!MoreInliersThan(prob, T, options.max_reprojection_px, best_inliers.size())) continue;
    best_inliers = Inliers(prob, T, options.max_reprojection_px);
    best = T;
    report->prior_was_best = false;
    // Samples come from the pool: its inlier ratio decides how many more are needed.
    const auto in_pool = std::count_if(best_inliers.begin(), best_inliers.end(), [&](int i) { return i < pool; });
    needed = RequiredIterations(options.confidence, double(in_pool) / pool, 4, options.max_iterations);
  }
  report->iterations = it;

  if (static_cast<int>(best_inliers.size()) < options.min_inliers) {
    report->failure =
        "no consensus: best hypothesis has " + std::to_string(best_inliers.size()) + " inliers of " + std::to_string(n);
    report->num_inliers = static_cast<int>(best_inliers.size());
    return false;
  }
  for (int round = 0; round < options.refine_iterations; ++round) {
    Isometry3 refined = best;
    if (!RefineOnInliers(prob, best_inliers, &refined)) break;
    std::vector<int> inl = Inliers(prob, refined, options.max_reprojection_px);
    if (inl.size() < best_inliers.size() * 0.9) break;  // refinement drifted away; keep the sample pose
    best = refined;
    const bool same = inl == best_inliers;
    best_inliers = std::move(inl);
    if (same) break;
  }
  if (static_cast<int>(best_inliers.size()) < options.min_inliers) {
    report->failure = "too few inliers after refinement";
    report->num_inliers = static_cast<int>(best_inliers.size());
    return false;
  }
  double sum = 0.0;
  for (int i : best_inliers) sum += SquaredErrorPx(prob, best, i);
  report->inlier_rmse_px = std::sqrt(sum / best_inliers.size());
  report->num_inliers = static_cast<int>(best_inliers.size());
  report->inliers = std::move(best_inliers);
  report->success = true;
  *T_target_source = best;
  return true;
}

}  // namespace mmvo
