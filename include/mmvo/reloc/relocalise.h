// Relocalisation (tracker.reloc): a frame that could not be tracked is located against the keyframe
// database — candidates by place similarity, each verified geometrically: its depth-valid points
// matched to the frame's features by descriptor, PnP-RANSAC (P3P + Levenberg–Marquardt on the
// inliers), then a depth check against the frame's own depth image. Free function: options in,
// report out; deterministic (seeded RANSAC, candidates in a fixed order).
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"
#include "mmvo/features/types.h"
#include "mmvo/reloc/keyframe_database.h"
#include "mmvo/reloc/place_descriptor.h"
#include "mmvo/reloc/reloc_options.h"

namespace mmvo {

struct RelocQuery {
  const FrameFeatures* features = nullptr;  // the frame's point features (their descriptors, pixels)
  const RgbdFrame* frame = nullptr;         // its depth image, for the depth check
  cv::Mat place;                            // its place descriptor
  OriginFilter origins;                     // the origins to relocalise in (default: any)
  // Keyframes (frame indices, sorted) that are no candidates: map reuse skips those in its map.
  std::vector<int> skip_keyframes;
};

// A PnP inlier of the verified candidate: feature `feature` of the frame's point set `set`, and
// the candidate's point `point` (index into DatabaseKeyframe::points_kf).
struct RelocInlier {
  int set = -1;
  int feature = -1;
  int point = -1;
};

// One candidate's verification.
struct RelocCandidateReport {
  int id = -1;  // keyframe (frame index)
  int origin = -1;
  double similarity = 0.0;
  int matches = 0;
  int inliers = 0;
  double depth_agreement = 0.0;  // share of checked points whose depth agrees (see RelocOptions)
  int depth_checked = 0;
  std::string failure;  // empty when it verified
};

struct RelocReport {
  bool success = false;
  int candidates = 0;                       // keyframes similar enough to try (before the cap)
  std::vector<RelocCandidateReport> tried;  // in the order tried; the last one verified on success
  int keyframe_index = -1;                  // the keyframe it relocalised against (frame index)
  size_t entry = 0;                         // ... its index in the database
  int origin = -1;                          // ... and its origin
  Isometry3 T_origin_cam = Isometry3::Identity();
  // Its covariance from the inliers' reprojection (their RMSE as the pixel sigma, at least 0.5 px):
  // xi = (rho [m], phi [rad]) with the true T_cam_origin = exp(xi) * estimate (as FrameResult's).
  Eigen::Matrix<double, 6, 6> covariance_cam = Eigen::Matrix<double, 6, 6>::Zero();
  int inliers = 0;
  std::vector<RelocInlier> inlier_matches;  // the verified candidate's PnP inliers
  double inlier_rmse_px = 0.0;
  double ms = 0.0;
  std::string failure;  // why not, when !success
};

RelocReport Relocalise(const RelocOptions& options, const KeyframeDatabase& database, const PlaceDescriptor& place,
                       const RelocQuery& query, const PinholeCamera& camera);

}  // namespace mmvo
