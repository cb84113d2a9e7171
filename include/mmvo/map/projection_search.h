// Search by projection (ORB-SLAM2's SearchByProjection): landmarks are projected with a pose into
// an image, and each takes the feature of its own point set, near its projection and near its
// predicted pyramid level, whose descriptor is closest — if that is close enough and unambiguous.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/jobs.h"
#include "mmvo/core/pose.h"
#include "mmvo/features/types.h"
#include "mmvo/map/landmark.h"
#include "mmvo/map/map_options.h"

namespace mmvo {

// The point features of one image in buckets of cell_px, per set, for radius queries.
class FeatureGrid {
 public:
  FeatureGrid() = default;
  FeatureGrid(const FrameFeatures& features, int width_px, int height_px, double cell_px = 16.0);

  // Appends to *out the features of `set` within `radius_px` of `px` whose octave is in
  // [min_level, max_level].
  void Query(const FrameFeatures& features, int set, const Vec2& px, double radius_px, int min_level, int max_level,
             std::vector<int>* out) const;

 private:
  double cell_px_ = 16.0;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<std::vector<int>>> cells_;  // [set][row * cols + col] -> feature indices
};

struct ProjectionSearchInput {
  const FrameFeatures* features = nullptr;
  const FeatureGrid* grid = nullptr;
  Isometry3 T_cam_origin = Isometry3::Identity();
  // Covariance of the pose as the left perturbation (rho [m], phi [rad]) of T_cam_origin (CME's
  // report); null or zero: only the level radius.
  const PoseCovariance* covariance = nullptr;
  int max_descriptor_distance = 100;  // [bits]
  // Features that may not be matched (e.g. already matched): same shape as features->points, 1 = taken.
  const std::vector<std::vector<unsigned char>>* taken = nullptr;
  // Projects and compares the landmarks in chunks on these threads (null: on the caller's); the
  // matches are the same either way.
  const RunJobs* run_jobs = nullptr;
};

struct ProjectionSearchReport {
  std::vector<int> in_view;  // landmarks inside the image, distance range and viewing cone
};

// At most one landmark per feature (the closer descriptor wins). Deterministic: the order of
// `landmarks` decides only ties.
std::vector<LandmarkMatch> SearchByProjection(const std::vector<const Landmark*>& landmarks,
                                              const ProjectionSearchInput& input, const PinholeCamera& camera,
                                              const PyramidScale& pyramid, const MapSearchOptions& options,
                                              ProjectionSearchReport* report);

// Hamming distance of two 1-row binary descriptors of the same width [bits].
int DescriptorDistance(const cv::Mat& a, const cv::Mat& b);

}  // namespace mmvo
