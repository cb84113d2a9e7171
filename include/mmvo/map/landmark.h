// The local map's data: landmarks (3D points in the coordinates of the current origin) and the
// keyframes that observe them. Plain structs; LocalMap (local_map.h) keeps them consistent.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/pose.h"
#include "mmvo/estimation/rotation_prior.h"
#include "mmvo/features/types.h"

namespace mmvo {

// Feature `feature` of point set `set` (one set per detector) of a keyframe or frame.
struct FeatureRef {
  int set = -1;
  int feature = -1;
  bool operator==(const FeatureRef& o) const { return set == o.set && feature == o.feature; }
};

struct LandmarkObservation {
  int keyframe_id = -1;
  FeatureRef feature;
};

// ORB-SLAM2's scale pyramid: the range of distances at which a point can be detected again and
// the pyramid level it will be found at follow from where and at which level it was seen first.
struct PyramidScale {
  double scale_factor = 1.2;  // features.orb.scale_factor
  int levels = 8;             // features.orb.levels
};

struct Landmark {
  int id = -1;
  int set = -1;                  // the point set (detector) its features belong to
  Vec3 p_origin = Vec3::Zero();  // [m], current origin
  cv::Mat descriptor;            // 1 row: the observation descriptor with the least median distance to the others
  std::vector<LandmarkObservation> observations;  // by keyframe id, at most one per keyframe
  int created_keyframe = -1;                      // keyframe id (frame index) it was created in
  int keyframes_since_creation = 0;               // keyframes added to the map after it
  int visible = 1;                                // frames it was predicted visible in (its creation counts)
  int found = 1;                                  // ... and matched as an inlier
  Vec3 normal = Vec3::UnitZ();                    // mean viewing direction (unit, origin frame)
  double min_distance_m = 0.0;                    // distances at which the detector can find it again [m]
  double max_distance_m = 0.0;

  double FoundRatio() const { return visible > 0 ? static_cast<double>(found) / visible : 0.0; }
  // Pyramid level it is expected at from `distance_m` away, clamped to the pyramid.
  int PredictLevel(double distance_m, const PyramidScale& pyramid) const;
  bool ObservedBy(int keyframe_id) const;
};

struct MapKeyframe {
  int id = -1;  // frame index
  double timestamp_s = 0.0;
  Isometry3 T_origin_kf = Isometry3::Identity();
  FrameFeatures features;                      // point sets only (keypoints and descriptors)
  std::vector<std::vector<Vec3>> points_kf;    // depth back-projection per feature (z = 0: none)
  std::vector<std::vector<Vec2>> normalised;   // per feature: undistorted normalised image coordinates
  std::vector<std::vector<int>> landmark_ids;  // per feature: the landmark it observes (-1: none)
  // The gyro's rotation from keyframe gyro_from (an earlier one; -1: none) to this one, for the
  // window BA: a prior on R_from_kf (this keyframe's camera in the earlier one's).
  int gyro_from = -1;
  RotationPrior gyro;
  long inserted = 0;    // insertion order into the map: the first inserted leaves first
  bool anchor = false;  // an older keyframe brought back by map reuse (LocalMap::AddAnchor)

  int LandmarkAt(const FeatureRef& f) const { return landmark_ids[f.set][f.feature]; }
  int NumLandmarks() const;
};

// A landmark matched to a feature of a frame.
struct LandmarkMatch {
  int landmark_id = -1;
  FeatureRef feature;
  int distance = 0;  // Hamming [bits]
};

}  // namespace mmvo
