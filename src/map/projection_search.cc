#include "mmvo/map/projection_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/hal/hal.hpp>

namespace mmvo {

namespace {

// d(pixel)/d(xi) of a camera-frame point for the left perturbation p <- ExpSO3(phi) p + rho
// (normalised coordinates times the focal length; distortion is a small correction here).
Eigen::Matrix<double, 2, 6> PixelJacobian(const Vec3& p, double focal_px) {
  const double iz = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> P;
  P << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  Eigen::Matrix<double, 3, 6> D;
  D.leftCols<3>().setIdentity();
  D.rightCols<3>() = -Skew(p);
  return focal_px * P * D;
}

}  // namespace

int DescriptorDistance(const cv::Mat& a, const cv::Mat& b) {
  return cv::hal::normHamming(a.ptr<uchar>(0), b.ptr<uchar>(0), a.cols);
}

int Landmark::PredictLevel(double distance_m, const PyramidScale& pyramid) const {
  if (!(distance_m > 0.0) || !(max_distance_m > 0.0)) return 0;
  const int level = static_cast<int>(std::ceil(std::log(max_distance_m / distance_m) / std::log(pyramid.scale_factor)));
  return std::clamp(level, 0, pyramid.levels - 1);
}

bool Landmark::ObservedBy(int keyframe_id) const {
  return std::any_of(observations.begin(), observations.end(),
                     [&](const LandmarkObservation& o) { return o.keyframe_id == keyframe_id; });
}

int MapKeyframe::NumLandmarks() const {
  int n = 0;
  for (const auto& set : landmark_ids)
    n += static_cast<int>(std::count_if(set.begin(), set.end(), [](int id) { return id >= 0; }));
  return n;
}

FeatureGrid::FeatureGrid(const FrameFeatures& features, int width_px, int height_px, double cell_px)
    : cell_px_(cell_px),
      cols_(std::max(1, static_cast<int>(std::ceil(width_px / cell_px)))),
      rows_(std::max(1, static_cast<int>(std::ceil(height_px / cell_px)))) {
  cells_.resize(features.points.size());
  for (size_t s = 0; s < features.points.size(); ++s) {
    cells_[s].assign(static_cast<size_t>(cols_ * rows_), {});
    const auto& kps = features.points[s].keypoints;
    for (size_t i = 0; i < kps.size(); ++i) {
      const int c = std::clamp(static_cast<int>(kps[i].pt.x / cell_px_), 0, cols_ - 1);
      const int r = std::clamp(static_cast<int>(kps[i].pt.y / cell_px_), 0, rows_ - 1);
      cells_[s][r * cols_ + c].push_back(static_cast<int>(i));
    }
  }
}

void FeatureGrid::Query(const FrameFeatures& features, int set, const Vec2& px, double radius_px, int min_level,
                        int max_level, std::vector<int>* out) const {
  if (set < 0 || set >= static_cast<int>(cells_.size())) return;
  const int c0 = std::max(0, static_cast<int>(std::floor((px.x() - radius_px) / cell_px_)));
  const int c1 = std::min(cols_ - 1, static_cast<int>(std::floor((px.x() + radius_px) / cell_px_)));
  const int r0 = std::max(0, static_cast<int>(std::floor((px.y() - radius_px) / cell_px_)));
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::floor((px.y() + radius_px) / cell_px_)));
  const auto& kps = features.points[set].keypoints;
  const double r2 = radius_px * radius_px;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      for (const int i : cells_[set][r * cols_ + c]) {
        const cv::KeyPoint& k = kps[i];
        if (k.octave < min_level || k.octave > max_level) continue;
        const double dx = k.pt.x - px.x(), dy = k.pt.y - px.y();
        if (dx * dx + dy * dy <= r2) out->push_back(i);
      }
    }
  }
}

namespace {

// What one landmark found, before features are assigned: whether it is in view, and its best
// candidate (feature index, -1: none) with the descriptor distance.
struct Probe {
  bool in_view = false;
  int best_i = -1;
  int best = 0;
};

struct SearchContext {
  const FrameFeatures* features = nullptr;
  const ProjectionSearchInput* in = nullptr;
  const PinholeCamera* camera = nullptr;
  const PyramidScale* pyramid = nullptr;
  const MapSearchOptions* o = nullptr;
  Vec3 center = Vec3::Zero();
  double min_view_cos = 1.0, focal_px = 1.0, margin_px = 0.0;
  bool with_covariance = false;
};

Probe ProbeLandmark(const SearchContext& c, const Landmark& lm, std::vector<int>* candidates) {
  Probe out;
  const FrameFeatures& features = *c.features;
  const ProjectionSearchInput& in = *c.in;
  const PinholeCamera& camera = *c.camera;
  const MapSearchOptions& o = *c.o;
  if (lm.set < 0 || lm.set >= static_cast<int>(features.points.size())) return out;
  const Vec3 p = in.T_cam_origin * lm.p_origin;
  if (p.z() <= 0.0) return out;
  const Vec2 u = camera.ProjectUndistorted(p);
  if (u.x() < -c.margin_px || u.y() < -c.margin_px || u.x() > camera.width() + c.margin_px ||
      u.y() > camera.height() + c.margin_px) {
    return out;
  }
  Vec2 px;
  if (!camera.Project(p, &px) || !camera.InImage(px)) return out;
  const Vec3 ray = lm.p_origin - c.center;
  const double dist = ray.norm();
  // ORB-SLAM2 allows 20 % beyond the scale-invariance range: the range is itself an estimate.
  if (dist < 0.8 * lm.min_distance_m || dist > 1.2 * lm.max_distance_m) return out;
  if (ray.dot(lm.normal) < c.min_view_cos * dist) return out;
  out.in_view = true;
  const int level = lm.PredictLevel(dist, *c.pyramid);
  double radius = o.radius_px * std::pow(c.pyramid->scale_factor, level);
  if (c.with_covariance) {
    const Eigen::Matrix<double, 2, 6> J = PixelJacobian(p, c.focal_px);
    radius += o.pose_sigmas * std::sqrt(std::max(0.0, (J * *in.covariance * J.transpose()).trace()));
  }
  radius = std::min(radius, o.max_radius_px);
  candidates->clear();
  in.grid->Query(features, lm.set, px, radius, level - o.level_window, level + o.level_window, candidates);
  int best = std::numeric_limits<int>::max(), second = std::numeric_limits<int>::max(), best_i = -1;
  const cv::Mat& descs = features.points[lm.set].descriptors;
  for (const int i : *candidates) {
    if (in.taken && (*in.taken)[lm.set][i]) continue;
    const int d = cv::hal::normHamming(lm.descriptor.ptr<uchar>(0), descs.ptr<uchar>(i), descs.cols);
    if (d < best) {
      second = best;
      best = d;
      best_i = i;
    } else if (d < second) {
      second = d;
    }
  }
  if (best_i < 0 || best > in.max_descriptor_distance) return out;
  if (second != std::numeric_limits<int>::max() && best > o.ratio * second) return out;
  out.best_i = best_i;
  out.best = best;
  return out;
}

}  // namespace

std::vector<LandmarkMatch> SearchByProjection(const std::vector<const Landmark*>& landmarks,
                                              const ProjectionSearchInput& in, const PinholeCamera& camera,
                                              const PyramidScale& pyramid, const MapSearchOptions& o,
                                              ProjectionSearchReport* report) {
  const FrameFeatures& features = *in.features;
  SearchContext c;
  c.features = &features;
  c.in = &in;
  c.camera = &camera;
  c.pyramid = &pyramid;
  c.o = &o;
  c.center = in.T_cam_origin.inverse().translation();
  c.min_view_cos = std::cos(DegToRad(o.max_view_angle_deg));
  c.focal_px = 0.5 * (camera.options().fx + camera.options().fy);
  // The undistorted projection must fall near the image before distortion is applied: far outside
  // it the polynomial model folds back into the image.
  c.margin_px = 0.25 * std::max(camera.width(), camera.height());
  c.with_covariance = in.covariance != nullptr && in.covariance->trace() > 0.0;
  // Each landmark's projection and best feature are independent of the others': probed in chunks
  // (concurrently with run_jobs); then the features are assigned in landmark order.
  constexpr size_t kChunk = 256;
  const size_t n = landmarks.size();
  std::vector<Probe> probes(n);
  RunAll(in.run_jobs, (n + kChunk - 1) / kChunk, [&](size_t chunk) {
    std::vector<int> candidates;
    for (size_t k = chunk * kChunk; k < std::min(n, (chunk + 1) * kChunk); ++k)
      probes[k] = ProbeLandmark(c, *landmarks[k], &candidates);
  });
  // Best landmark per feature so far: (distance, index into the result).
  std::vector<std::vector<int>> owner(features.points.size());
  for (size_t s = 0; s < features.points.size(); ++s) owner[s].assign(features.points[s].keypoints.size(), -1);
  std::vector<LandmarkMatch> matches;
  for (size_t k = 0; k < n; ++k) {
    const Probe& pr = probes[k];
    const Landmark* lm = landmarks[k];
    if (pr.in_view && report) report->in_view.push_back(lm->id);
    if (pr.best_i < 0) continue;
    int& slot = owner[lm->set][pr.best_i];
    if (slot >= 0) {
      if (matches[slot].distance <= pr.best) continue;
      matches[slot].landmark_id = lm->id;  // this landmark describes the feature better
      matches[slot].distance = pr.best;
      continue;
    }
    slot = static_cast<int>(matches.size());
    matches.push_back({lm->id, {lm->set, pr.best_i}, pr.best});
  }
  return matches;
}

}  // namespace mmvo
