#include "mmvo/tracking/pnp_ransac.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "tracking/p3p.h"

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
  std::vector<cv::Point3d> points;
  std::vector<cv::Point2d> normalised;
  double focal_px = 1.0;
};

void ToCv(const Isometry3& T, cv::Mat* rvec, cv::Mat* tvec) {
  cv::Mat R;
  cv::eigen2cv(Mat3(T.linear()), R);
  cv::Rodrigues(R, *rvec);
  const Vec3 t = T.translation();
  *tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
}

Isometry3 FromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Mat3 Re;
  cv::cv2eigen(R, Re);
  Isometry3 T = Isometry3::Identity();
  T.linear() = Re;
  T.translation() = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return T;
}

// Squared reprojection error in pixels; infinity for points behind the camera.
double SquaredErrorPx(const NormalisedProblem& p, const Isometry3& T, size_t i) {
  const Vec3 q = T * Vec3(p.points[i].x, p.points[i].y, p.points[i].z);
  if (q.z() <= 1e-6) return std::numeric_limits<double>::infinity();
  const double dx = q.x() / q.z() - p.normalised[i].x;
  const double dy = q.y() / q.z() - p.normalised[i].y;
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

size_t CountInliers(const NormalisedProblem& p, const Isometry3& T, double threshold_px) {
  const double t2 = threshold_px * threshold_px;
  size_t n = 0;
  for (size_t i = 0; i < p.points.size(); ++i) n += SquaredErrorPx(p, T, i) <= t2;
  return n;
}

bool RefineOnInliers(const NormalisedProblem& p, const std::vector<int>& inliers, Isometry3* T) {
  if (inliers.size() < 4) return false;
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (int i : inliers) {
    obj.push_back(p.points[i]);
    img.push_back(p.normalised[i]);
  }
  cv::Mat rvec, tvec;
  ToCv(*T, &rvec, &tvec);
  cv::solvePnPRefineLM(obj, img, cv::Matx33d::eye(), cv::noArray(), rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 1e-10));
  const Isometry3 refined = FromCv(rvec, tvec);
  if (!refined.matrix().allFinite()) return false;
  *T = refined;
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
                           const Isometry3& T_target_source_prior, Isometry3* T_target_source,
                           PnpReport* report) {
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

  NormalisedProblem prob;
  prob.focal_px = 0.5 * (camera.options().fx + camera.options().fy);
  const auto& o = camera.options();
  for (int i = 0; i < n; ++i) {
    const Vec2 u = camera.Undistort(pixels_target[i]);
    const double yn = (u.y() - o.cy) / o.fy;
    prob.normalised.emplace_back((u.x() - o.cx - o.skew * yn) / o.fx, yn);
    prob.points.emplace_back(points_source[i].x(), points_source[i].y(), points_source[i].z());
  }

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
      x[k] = Vec3(prob.points[idx[k]].x, prob.points[idx[k]].y, prob.points[idx[k]].z);
      y[k] = Vec3(prob.normalised[idx[k]].x, prob.normalised[idx[k]].y, 1.0);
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
    if (CountInliers(prob, T, options.max_reprojection_px) <= best_inliers.size()) continue;
    best_inliers = Inliers(prob, T, options.max_reprojection_px);
    best = T;
    report->prior_was_best = false;
    // Samples come from the pool: its inlier ratio decides how many more are needed.
    const auto in_pool = std::count_if(best_inliers.begin(), best_inliers.end(), [&](int i) { return i < pool; });
    needed = RequiredIterations(options.confidence, double(in_pool) / pool, 4, options.max_iterations);
  }
  report->iterations = it;

  if (static_cast<int>(best_inliers.size()) < options.min_inliers) {
    report->failure = "no consensus: best hypothesis has " + std::to_string(best_inliers.size()) +
                      " inliers of " + std::to_string(n);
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
