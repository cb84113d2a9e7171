// Test helpers of the reloc tests: views (a frame, its true pose, its features) and the keyframe
// database entry of a view at its true pose.
#pragma once

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/features/extractor.h"
#include "mmvo/reloc/keyframe_database.h"
#include "mmvo/reloc/place_descriptor.h"

namespace mmvo::test {

struct RelocView {
  RgbdFrame frame;  // deep copies of the images
  Isometry3 T_world_cam = Isometry3::Identity();
  FrameFeatures features;
};

inline RelocView MakeView(const RgbdFrame& f, const Isometry3& T_world_cam, FeatureExtractor* extractor) {
  RelocView v;
  v.frame = f;
  v.frame.color = f.color.clone();
  v.frame.depth_raw = f.depth_raw.clone();
  v.T_world_cam = T_world_cam;
  cv::Mat gray;
  cv::cvtColor(f.color, gray, cv::COLOR_BGR2GRAY);
  v.features = extractor->Extract(gray);
  return v;
}

// The view as a keyframe of origin 0 (= the world) at its true pose: every point feature with depth.
inline DatabaseKeyframe EntryOf(const RelocView& v, const PlaceDescriptor& place, const PinholeCamera& camera) {
  DatabaseKeyframe e;
  e.id = v.frame.index;
  e.origin = 0;
  e.T_origin_kf = v.T_world_cam;
  e.place = place.Describe(v.frame.color);
  std::vector<cv::Mat> rows;
  for (const PointFeatures& set : v.features.points) {
    for (size_t i = 0; i < set.keypoints.size(); ++i) {
      const cv::Point2f& p = set.keypoints[i].pt;
      const double d = v.frame.DepthAt(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
      if (d <= 0.0) continue;
      rows.push_back(set.descriptors.row(static_cast<int>(i)));
      e.points_kf.push_back(camera.BackProject(Vec2(p.x, p.y), d));
      e.octaves.push_back(set.keypoints[i].octave);
    }
  }
  if (!rows.empty()) cv::vconcat(rows, e.descriptors);
  return e;
}

inline double AngleDeg(const Isometry3& a, const Isometry3& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}

}  // namespace mmvo::test
