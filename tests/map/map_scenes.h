// Test scenes for the map module: 3D points with their own 256-bit descriptors, seen from camera
// poses as point features (octave 0, exact projections, a few descriptor bits flipped per view)
// with exact depth. The camera is the synthetic one (ideal pinhole, 640x480).
#pragma once

#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/features/types.h"
#include "mmvo/map/local_map.h"

namespace mmvo::test {

inline PinholeCamera SceneCamera() {
  CameraOptions o;
  o.width = 640;
  o.height = 480;
  o.fx = o.fy = 525.0;
  o.cx = 319.5;
  o.cy = 239.5;
  return PinholeCamera(o);
}

struct PointScene {
  std::vector<Vec3> points;          // origin frame [m]
  std::vector<cv::Mat> descriptors;  // 1x32 CV_8U each
};

// `n` points spread over a 4 m x 3 m wall region 2.5-3.5 m in front of the origin camera.
inline PointScene MakePointScene(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2.0, 2.0), y(-1.5, 1.5), z(2.5, 3.5);
  std::uniform_int_distribution<int> byte(0, 255);
  PointScene s;
  for (int i = 0; i < n; ++i) {
    const double pz = z(rng);  // one draw per statement, z first: the same scene with every compiler
    const double py = y(rng);
    const double px = x(rng);
    s.points.emplace_back(px, py, pz);
    cv::Mat d(1, 32, CV_8U);
    for (int b = 0; b < 32; ++b) d.at<uchar>(0, b) = static_cast<uchar>(byte(rng));
    s.descriptors.push_back(d);
  }
  return s;
}

// One view: features (one "orb" set) of the points inside the image, in point order; `point_of`
// maps feature -> scene point. Points with `hidden[i]` set are left out.
struct View {
  FrameFeatures features;
  std::vector<std::vector<Vec3>> points_cam;
  std::vector<int> point_of;
  Isometry3 T_origin_cam = Isometry3::Identity();
};

inline View MakeView(const PointScene& s, const Isometry3& T_origin_cam, const PinholeCamera& camera, unsigned seed,
                     const std::vector<char>& hidden = {}, int flipped_bits = 6) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bit(0, 255);
  View v;
  v.T_origin_cam = T_origin_cam;
  PointFeatures set;
  set.detector = "orb";
  std::vector<Vec3> pts;
  const Isometry3 T_cam_origin = T_origin_cam.inverse();
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < s.points.size(); ++i) {
    if (!hidden.empty() && hidden[i]) continue;
    const Vec3 p = T_cam_origin * s.points[i];
    Vec2 px;
    if (!camera.Project(p, &px) || !camera.InImage(px, 2.0)) continue;
    set.keypoints.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()), 31.f, -1.f, 1.f, 0);
    cv::Mat d = s.descriptors[i].clone();
    for (int k = 0; k < flipped_bits; ++k) {
      const int b = bit(rng);
      d.at<uchar>(0, b / 8) ^= static_cast<uchar>(1u << (b % 8));
    }
    rows.push_back(d);
    pts.push_back(p);
    v.point_of.push_back(static_cast<int>(i));
  }
  cv::vconcat(rows, set.descriptors);
  v.features.points.push_back(set);
  v.points_cam.push_back(pts);
  return v;
}

inline Isometry3 Translation(double x, double y, double z) {
  Isometry3 T = Isometry3::Identity();
  T.translation() = Vec3(x, y, z);
  return T;
}

inline NewKeyframe AsKeyframe(const View& v, int id, std::vector<LandmarkMatch> matches = {}) {
  NewKeyframe k;
  k.id = id;
  k.timestamp_s = id / 30.0;
  k.T_origin_kf = v.T_origin_cam;
  k.features = &v.features;
  k.points_kf = &v.points_cam;
  k.matches = std::move(matches);
  return k;
}

}  // namespace mmvo::test
