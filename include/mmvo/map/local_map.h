// The local map of the current origin: keyframes (bounded count) and the landmarks they observe.
//
// A new keyframe's features are associated with existing landmarks first — the matches found when
// its frame was tracked against the map, then duplicates found by projecting the covisible
// keyframes' landmarks into it (fusion, both ways) — and only its unmatched depth-valid features
// create new landmarks. Covisibility between keyframes is the number of landmarks they share.
// Culling (ORB-SLAM2's MapPointCulling): landmarks with a poor found / predicted-visible ratio, and
// landmarks still seen by too few keyframes some keyframes after their creation, leave; when the
// map holds more than max_keyframes keyframes the oldest leaves, with the landmarks only it saw.
//
// Thread-safety: not thread-safe; the tracker's thread owns it (bundle adjustment works on a copy
// of the window, see window_ba.h).
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/map/landmark.h"
#include "mmvo/map/map_options.h"
#include "mmvo/map/projection_search.h"

namespace mmvo {

// What a frame that becomes a keyframe hands to the map.
struct NewKeyframe {
  int id = -1;  // frame index
  double timestamp_s = 0.0;
  Isometry3 T_origin_kf = Isometry3::Identity();
  const FrameFeatures* features = nullptr;
  const std::vector<std::vector<Vec3>>* points_kf = nullptr;  // depth back-projection (z = 0: none)
  std::vector<LandmarkMatch> matches;                         // its inlier landmark matches from tracking
  int gyro_from = -1;                                         // the IMU's rotation from keyframe gyro_from (-1: none)
  RotationPrior gyro;                                         // ... to this one (MapKeyframe::gyro)
};

// An older keyframe at the place of the newest one, brought back into the map (map reuse): its
// features and depth points, laid out as the map's keyframes' (the same point sets), and the
// verified correspondences between its features and the newest keyframe's.
struct AnchorKeyframe {
  int id = -1;  // its frame index
  double timestamp_s = 0.0;
  Isometry3 T_origin_kf = Isometry3::Identity();
  FrameFeatures features;                                  // point sets only
  std::vector<std::vector<Vec3>> points_kf;                // per feature, all with depth
  int keyframe_id = -1;                                    // the newest keyframe it was verified against
  std::vector<std::pair<FeatureRef, FeatureRef>> matches;  // (its feature, the newest keyframe's feature)
};

struct AnchorInsertionReport {
  bool added = false;  // false: it is in the map already, or the keyframe it was verified against is not
  int merged = 0;      // the newest keyframe's landmarks merged into the anchor's
  int associated = 0;  // features of the newest keyframe without a landmark that observe the anchor's
  int created = 0;     // landmarks from the anchor's features
  int fused = 0;       // duplicates merged with the neighbours' landmarks
};

struct KeyframeInsertionReport {
  int associated = 0;          // features associated with existing landmarks from tracking
  int created = 0;             // new landmarks
  int fused = 0;               // duplicate landmarks merged
  int added_observations = 0;  // observations added by fusion
  int culled = 0;              // landmarks removed by culling
  int removed_keyframes = 0;   // keyframes beyond max_keyframes
};

// The keyframes and landmarks a frame is tracked against (see LocalMap::Window).
struct LocalWindow {
  std::vector<int> keyframes;              // the reference keyframe first
  std::vector<const Landmark*> landmarks;  // valid until the map's revision changes
};

class LocalMap {
 public:
  LocalMap(const MapOptions& options, const PinholeCamera& camera, const PyramidScale& pyramid);

  void Clear();
  KeyframeInsertionReport AddKeyframe(const NewKeyframe& keyframe);
  // Map reuse: the anchor comes back into the map (it leaves it again as any keyframe does, by
  // insertion order). Its landmarks keep their positions where they merge with the newest
  // keyframe's: the older map holds. Culling waits for the next AddKeyframe. Throws InvalidInput
  // when its features, points and descriptors differ in count; matches naming features it or the
  // newest keyframe does not have are skipped.
  AnchorInsertionReport AddAnchor(const AnchorKeyframe& anchor);

  // Quality record: landmarks predicted visible in a frame, and those found there as inliers.
  void MarkVisible(const std::vector<int>& landmark_ids);
  void MarkFound(const std::vector<LandmarkMatch>& matches);

  // Keyframes sharing at least min_covisible_landmarks landmarks with `keyframe_id`, most shared
  // first (ties: the newer first), as (keyframe id, shared landmarks).
  std::vector<std::pair<int, int>> Covisibility(int keyframe_id) const;
  // The reference keyframe and its most covisible keyframes, at most local_keyframes.
  std::vector<int> LocalKeyframes(int reference_id) const;
  // Landmarks observed by any of the keyframes, each once, by landmark id.
  std::vector<const Landmark*> LandmarksOf(const std::vector<int>& keyframe_ids) const;
  // LocalKeyframes(reference_id) and their landmarks.
  LocalWindow Window(int reference_id) const;
  // Changes with every change of keyframes, landmarks, observations, poses or positions (not with
  // the quality records): a LocalWindow of the same revision is still the map's.
  long revision() const { return revision_; }

  const Landmark* FindLandmark(int id) const;
  const MapKeyframe* FindKeyframe(int id) const;
  const std::map<int, MapKeyframe>& keyframes() const { return keyframes_; }
  const std::map<int, Landmark>& landmarks() const { return landmarks_; }

  // Refinements (bundle adjustment): new poses and positions; the landmark's viewing geometry follows.
  void SetKeyframePose(int keyframe_id, const Isometry3& T_origin_kf);
  void SetLandmarkPosition(int landmark_id, const Vec3& p_origin);
  // Drops one observation (a BA outlier); a landmark left without observations leaves the map.
  void EraseObservation(int landmark_id, int keyframe_id);
  // Recomputes the viewing direction and distance range after positions or poses changed.
  void UpdateGeometry(int landmark_id);

  const MapOptions& options() const { return options_; }
  const PyramidScale& pyramid() const { return pyramid_; }

 private:
  void AddObservation(Landmark* lm, MapKeyframe* kf, const FeatureRef& f);
  void EraseLandmark(int landmark_id);
  void Merge(int keep_id, int drop_id);
  void UpdateDescriptor(Landmark* lm);
  // How many of a landmark's `count` newest observations its descriptor is chosen from.
  size_t DescriptorWindow(size_t count) const;
  void CreateLandmark(MapKeyframe* kf, const FeatureRef& f);
  // A new map keyframe `id` with its features (association tables empty) and fusion grid.
  MapKeyframe* InsertKeyframe(int id, double timestamp_s, const Isometry3& T_origin_kf,
                              const std::vector<PointFeatures>& points,
                              const std::vector<std::vector<Vec3>>& points_kf);
  bool Mapped(const MapKeyframe& kf, size_t set) const;  // whether the set's detector makes landmarks
  // New landmarks from the keyframe's depth-valid features without one (of the mapped detectors).
  int CreateUnmatched(MapKeyframe* kf);
  // Duplicates between the keyframe and its most covisible ones (plus `also`, if >= 0): its
  // landmarks into them, theirs into it.
  void FuseWithNeighbours(MapKeyframe* kf, int also, KeyframeInsertionReport* report);
  int Fuse(const std::vector<const Landmark*>& landmarks, MapKeyframe* target, KeyframeInsertionReport* report);
  int Cull();
  void RemoveOldestKeyframe();

  MapOptions options_;
  PinholeCamera camera_;
  PyramidScale pyramid_;
  std::map<int, MapKeyframe> keyframes_;
  std::map<int, FeatureGrid> grids_;  // per keyframe, for fusion
  std::map<int, Landmark> landmarks_;
  int next_landmark_id_ = 0;
  long next_inserted_ = 0;
  long revision_ = 0;
  // UpdateDescriptor's scratch (reused: it runs for every landmark a keyframe touches).
  std::vector<const uchar*> descriptor_rows_;
  std::vector<int> descriptor_distances_;
};

}  // namespace mmvo
