#include "mmvo/reloc/relocalise.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "mmvo/core/timing.h"
#include "mmvo/estimation/pnp_ransac.h"
#include "mmvo/features/matcher.h"

namespace mmvo {
namespace {

// The frame's point features as one target matrix for the matcher, with each row's pixel.
struct Targets {
  cv::Mat descriptors;
  std::vector<Vec2> pixels;
  std::vector<std::pair<int, int>> features;  // per row: (point set, feature)
};

Targets GatherTargets(const FrameFeatures& features, const cv::Mat& like) {
  Targets t;
  std::vector<cv::Mat> rows;
  for (size_t s = 0; s < features.points.size(); ++s) {
    const PointFeatures& set = features.points[s];
    if (set.descriptors.empty() || set.descriptors.type() != like.type() || set.descriptors.cols != like.cols) {
      continue;
    }
    rows.push_back(set.descriptors);
    for (size_t i = 0; i < set.keypoints.size(); ++i) {
      t.pixels.emplace_back(set.keypoints[i].pt.x, set.keypoints[i].pt.y);
      t.features.emplace_back(static_cast<int>(s), static_cast<int>(i));
    }
  }
  if (!rows.empty()) cv::vconcat(rows, t.descriptors);
  return t;
}

// The depth check of a pose T_cam_kf: the keyframe's points against the frame's measured depth.
// A point that projects where the frame measures about its depth agrees; one the frame measures
// well behind (it should hide what the frame sees) contradicts; one the frame measures in front of
// is occluded and says nothing.
double DepthAgreement(const DatabaseKeyframe& kf, const Isometry3& T_cam_kf, const RgbdFrame& frame,
                      const PinholeCamera& camera, double tolerance_m, int* checked) {
  int agree = 0, contradict = 0;
  for (const Vec3& p : kf.points_kf) {
    const Vec3 q = T_cam_kf * p;
    Vec2 px;
    if (q.z() <= 0.0 || !camera.Project(q, &px) || !camera.InImage(px, 1.0)) continue;
    const double d = frame.DepthAt(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
    if (d <= 0.0) continue;
    const double tol = tolerance_m * std::max(1.0, q.z());
    if (std::abs(d - q.z()) <= tol) {
      ++agree;
    } else if (d > q.z()) {
      ++contradict;
    }
  }
  *checked = agree + contradict;
  return *checked > 0 ? static_cast<double>(agree) / *checked : 0.0;
}

// Gauss-Newton covariance of T_cam_kf from the inliers: pixel residuals against a perturbation
// exp(xi) of the camera pose, p' = p + rho - [p]x phi (undistorted pinhole Jacobian).
Eigen::Matrix<double, 6, 6> InlierCovariance(const std::vector<Vec3>& points, const std::vector<int>& inliers,
                                             const Isometry3& T_cam_kf, const PinholeCamera& camera, double sigma_px) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  const cv::Matx33d K = camera.K();
  for (const int i : inliers) {
    const Vec3 p = T_cam_kf * points[i];
    if (p.z() <= 0.0) continue;
    const double iz = 1.0 / p.z();
    Eigen::Matrix<double, 2, 3> du_dp;
    du_dp << K(0, 0) * iz, 0.0, -K(0, 0) * p.x() * iz * iz, 0.0, K(1, 1) * iz, -K(1, 1) * p.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> dp_dxi;
    dp_dxi.leftCols<3>().setIdentity();
    dp_dxi.rightCols<3>() = -Skew(p);
    const Eigen::Matrix<double, 2, 6> J = du_dp * dp_dxi;
    H += J.transpose() * J;
  }
  const double s2 = sigma_px * sigma_px;
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
  if (!lu.isInvertible()) return Eigen::Matrix<double, 6, 6>::Zero();
  return s2 * lu.inverse();
}

}  // namespace

RelocReport Relocalise(const RelocOptions& options, const KeyframeDatabase& database, const PlaceDescriptor& place,
                       const RelocQuery& query, const PinholeCamera& camera) {
  const Stopwatch sw;
  RelocReport report;
  const auto similarity = [&](const cv::Mat& a, const cv::Mat& b) { return place.Similarity(a, b); };
  std::vector<PlaceCandidate> candidates =
      database.Query(query.place, query.origins, -1, options.min_similarity, similarity);
  if (!query.skip_keyframes.empty()) {
    const std::vector<int>& skip = query.skip_keyframes;
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                    [&](const PlaceCandidate& c) {
                                      return std::binary_search(skip.begin(), skip.end(),
                                                                database.entries()[c.index].id);
                                    }),
                     candidates.end());
  }
  report.candidates = static_cast<int>(candidates.size());
  if (candidates.empty()) {
    report.failure = database.size() == 0 ? "empty keyframe database" : "no keyframe of a similar place";
    report.ms = sw.ElapsedMs();
    return report;
  }
  if (static_cast<int>(candidates.size()) > options.max_candidates) candidates.resize(options.max_candidates);

  MatcherOptions mo;
  mo.method = "brute_force";
  mo.ratio = options.ratio;
  mo.max_distance = options.max_distance;
  mo.unique_source = true;
  const std::unique_ptr<DescriptorMatcher> matcher = CreateMatcher(mo);
  PnpRansacOptions po;
  po.max_iterations = options.ransac_iterations;
  po.max_reprojection_px = options.max_reprojection_px;
  po.min_inliers = options.min_inliers;
  po.seed = options.seed;
  po.use_prior_hypothesis = false;  // no prior worth scoring: the frame is lost

  // The frame's targets, gathered again only for a candidate of another descriptor type or width.
  Targets targets;
  int targets_type = -1, targets_cols = -1;
  for (const PlaceCandidate& c : candidates) {
    const DatabaseKeyframe& kf = database.entries()[c.index];
    RelocCandidateReport cr;
    cr.id = kf.id;
    cr.origin = kf.origin;
    cr.similarity = c.similarity;
    if (kf.descriptors.type() != targets_type || kf.descriptors.cols != targets_cols) {
      targets = GatherTargets(*query.features, kf.descriptors);
      targets_type = kf.descriptors.type();
      targets_cols = kf.descriptors.cols;
    }
    if (targets.pixels.empty() || kf.points_kf.empty()) {
      cr.failure = targets.pixels.empty() ? "the frame has no point features" : "the keyframe has no 3D points";
      report.tried.push_back(cr);
      continue;
    }
    matcher->SetSource(kf.descriptors);
    const std::vector<FeatureMatch> matches = matcher->Match(targets.descriptors);
    cr.matches = static_cast<int>(matches.size());
    if (cr.matches < options.min_inliers) {
      cr.failure = "too few descriptor matches";
      report.tried.push_back(cr);
      continue;
    }
    std::vector<Vec3> points;
    std::vector<Vec2> pixels;
    points.reserve(matches.size());
    pixels.reserve(matches.size());
    for (const FeatureMatch& m : matches) {
      points.push_back(kf.points_kf[m.source]);
      pixels.push_back(targets.pixels[m.target]);
    }
    Isometry3 T_cam_kf = Isometry3::Identity();
    PnpReport pnp;
    const bool ok = EstimatePosePnpRansac(po, points, pixels, camera, Isometry3::Identity(), &T_cam_kf, &pnp);
    cr.inliers = pnp.num_inliers;
    if (!ok) {
      cr.failure = "PnP-RANSAC: " + pnp.failure;
    } else if (pnp.num_inliers < options.min_inlier_ratio * cr.matches) {
      cr.failure = "too small a share of inliers";
    } else {
      cr.depth_agreement =
          query.frame ? DepthAgreement(kf, T_cam_kf, *query.frame, camera, options.depth_tolerance_m, &cr.depth_checked)
                      : 0.0;
      if (cr.depth_agreement < options.min_depth_agreement) cr.failure = "the frame's depth disagrees";
    }
    report.tried.push_back(cr);
    if (!cr.failure.empty()) continue;
    report.success = true;
    report.keyframe_index = kf.id;
    report.entry = static_cast<size_t>(c.index);
    report.origin = kf.origin;
    report.T_origin_cam = kf.T_origin_kf * T_cam_kf.inverse();
    report.inliers = pnp.num_inliers;
    report.inlier_matches.reserve(pnp.inliers.size());
    for (const int i : pnp.inliers) {
      const FeatureMatch& m = matches[static_cast<size_t>(i)];
      const auto& [set, feature] = targets.features[m.target];
      report.inlier_matches.push_back({set, feature, m.source});
    }
    report.inlier_rmse_px = pnp.inlier_rmse_px;
    report.covariance_cam = InlierCovariance(points, pnp.inliers, T_cam_kf, camera, std::max(0.5, pnp.inlier_rmse_px));
    break;
  }
  if (!report.success) report.failure = "no candidate verified (" + report.tried.back().failure + ")";
  report.ms = sw.ElapsedMs();
  return report;
}

}  // namespace mmvo
