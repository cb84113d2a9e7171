// Internal: a keyframe — the matching source — with its features, their 3D points from depth and
// a matcher per point set whose search structure is built once, when the keyframe is made.
#pragma once

#include <memory>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/features/matcher.h"
#include "mmvo/features/types.h"
#include "mmvo/map/landmark.h"
#include "mmvo/tracking/tracker_options.h"

namespace mmvo {

// A line segment in 3D, in its frame's camera frame [m]; valid = false when the depth along it
// does not support a straight 3D segment.
struct Segment3 {
  Vec3 start = Vec3::Zero();
  Vec3 end = Vec3::Zero();
  bool valid = false;
};

struct Keyframe {
  int frame_index = -1;
  double timestamp_s = 0.0;
  Isometry3 T_origin_kf = Isometry3::Identity();
  FrameFeatures features;
  // Per point set and keypoint: the point in the keyframe's camera frame [m]; z = 0 when the depth
  // there is missing or unreliable.
  std::vector<std::vector<Vec3>> points_kf;
  std::vector<std::vector<Segment3>> lines_kf;                    // per line set and keyline (BackProjectLines)
  std::vector<std::unique_ptr<DescriptorMatcher>> matchers;       // one per point set, source = this keyframe
  std::vector<std::unique_ptr<DescriptorMatcher>> line_matchers;  // one per line set
  int num_valid_points = 0;
};

// Depth [m] at the pixel nearest to `px` when valid, in range and not on a depth edge (3x3 spread);
// 0 otherwise (or without a depth image).
double ReliableDepthAt(const RgbdFrame& frame, const cv::Point2f& px, const DepthOptions& options);

// Back-projects the keypoints with the frame's depth. Depth is taken at the keypoint's pixel and
// rejected when missing, out of range or spread over the 3x3 neighbourhood (depth edges).
// Without `map_size_fallbacks`, keypoints flagged in PointFeatures::size_fallback get none.
std::vector<std::vector<Vec3>> BackProjectFeatures(const FrameFeatures& features, const RgbdFrame& frame,
                                                   const PinholeCamera& camera, const DepthOptions& options,
                                                   bool map_size_fallbacks, int* num_valid);

// Back-projects the line segments: depth is sampled at `LineDepthOptions`-many points along each
// segment (at an occluding edge the nearer side of the segment is taken: the edge belongs to the
// occluding surface); the segment is valid when enough samples have depth, they span at least half
// the segment and lie on one 3D line. Endpoints are the outermost valid samples (CME needs only
// two points on the 3D line, not the detector's endpoints, which are unstable along the line).
std::vector<std::vector<Segment3>> BackProjectLines(const FrameFeatures& features, const RgbdFrame& frame,
                                                    const PinholeCamera& camera, const DepthOptions& options,
                                                    int* num_valid);

// What a frame leaves behind so that it can become a keyframe now or later (two-stage selection).
struct KeyframeCandidate {
  int frame_index = -1;
  double timestamp_s = 0.0;
  Isometry3 T_origin_cam = Isometry3::Identity();
  FrameFeatures features;
  std::vector<std::vector<Vec3>> points;     // BackProjectFeatures of the frame
  std::vector<std::vector<Segment3>> lines;  // BackProjectLines of the frame
  int num_valid_points = 0;
  int correspondences = -1;                // with the keyframe it was tracked against (-1: none)
  std::vector<LandmarkMatch> map_matches;  // its landmark inliers when tracked against the local map
  cv::Mat place;                           // its place descriptor (tracker.reloc; empty without)
};

std::shared_ptr<const Keyframe> MakeKeyframe(const KeyframeCandidate& candidate, const MatcherOptions& matcher,
                                             const MatcherOptions& line_matcher);

}  // namespace mmvo
