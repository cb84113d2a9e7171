// The `lsd` detector on rendered views of the synthetic room: segments found along the edges of
// the furniture boxes and of the room itself must lie on the projections of those 3D edges.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "features/line_scenes.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/line_detector.h"
#include "mmvo/synth/renderer.h"
#include "mmvo/synth/scene.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

// Camera at `eye` looking at `target`, image "up" towards world +z.
Isometry3 LookAt(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized();
  const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
  Isometry3 T = Isometry3::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// The 12 edges of an axis-aligned box.
std::vector<std::pair<Vec3, Vec3>> BoxEdges(const Vec3& lo, const Vec3& hi) {
  std::vector<std::pair<Vec3, Vec3>> edges;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int i = 0; i < 4; ++i) {
      Vec3 p = lo, q = lo;
      p[a] = q[a] = (i & 1) ? hi[a] : lo[a];
      p[b] = q[b] = (i & 2) ? hi[b] : lo[b];
      q[axis] = hi[axis];
      edges.emplace_back(p, q);
    }
  }
  return edges;
}

// The visible image of each 3D edge: the longest run of samples that project inside the image
// and are not hidden (the nearest depth around the pixel is the edge's own), if at least
// `min_length_px` long. Pinhole without distortion, so every run is a straight segment.
std::vector<test::TrueEdge> VisibleEdges(const Scene& scene, const PinholeCamera& cam, const Isometry3& T_world_cam,
                                         const cv::Mat& depth_m, double min_length_px) {
  std::vector<std::pair<Vec3, Vec3>> edges = BoxEdges(Vec3::Zero(), scene.RoomSize());
  for (const SceneBox& box : scene.boxes()) {
    const auto e = BoxEdges(box.min, box.max);
    edges.insert(edges.end(), e.begin(), e.end());
  }
  const Isometry3 T_cam_world = T_world_cam.inverse();
  std::vector<test::TrueEdge> visible;
  constexpr int kSamples = 400;
  for (const auto& [p, q] : edges) {
    int run_start = -1, best_start = -1, best_end = -1;
    std::vector<Vec2> px(kSamples + 1);
    for (int i = 0; i <= kSamples + 1; ++i) {
      bool ok = false;
      if (i <= kSamples) {
        const Vec3 c = T_cam_world * (p + (q - p) * (static_cast<double>(i) / kSamples));
        if (c.z() > 0.1 && cam.Project(c, &px[i]) && cam.InImage(px[i], 3.0)) {
          const int u = static_cast<int>(std::lround(px[i].x())), v = static_cast<int>(std::lround(px[i].y()));
          double nearest = 1e9;
          for (int dv = -1; dv <= 1; ++dv) {
            for (int du = -1; du <= 1; ++du)
              nearest = std::min(nearest, static_cast<double>(depth_m.at<float>(v + dv, u + du)));
          }
          ok = std::abs(nearest - c.z()) < 0.01 * c.z() + 0.005;
        }
      }
      if (ok && run_start < 0) run_start = i;
      if (!ok && run_start >= 0) {
        if (best_start < 0 || i - 1 - run_start > best_end - best_start) {
          best_start = run_start;
          best_end = i - 1;
        }
        run_start = -1;
      }
    }
    if (best_start < 0) continue;
    const test::TrueEdge e{{px[best_start].x(), px[best_start].y()}, {px[best_end].x(), px[best_end].y()}};
    if (std::hypot(e.b.x - e.a.x, e.b.y - e.a.y) >= min_length_px) visible.push_back(e);
  }
  return visible;
}

cv::Mat ToGray(const cv::Mat& color, uint64_t seed) {
  cv::Mat grey_f, grey;
  cv::cvtColor(color, grey_f, cv::COLOR_BGR2GRAY);
  grey_f.convertTo(grey, CV_8U, 255.0);
  cv::Mat noise(grey.size(), CV_16SC1);
  cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 2);
  cv::add(grey, noise, grey, cv::noArray(), CV_8U);
  return grey;
}

class LsdRoom : public testing::TestWithParam<std::string> {};

TEST_P(LsdRoom, SegmentsOnFurnitureEdgesLieOnTheirProjections) {
  const Scene scene(1);
  const PinholeCamera cam = SyntheticCamera();
  const Renderer renderer(scene, cam);
  FeatureOptions o;
  o.lsd.variant = GetParam();
  auto detector = CreateLineDetector("lsd", o);
  // Views of the cabinets by the y = 0 wall, the tall cabinet at x = 6, the table, the shelf at x = 0.
  const std::vector<std::pair<Vec3, Vec3>> views{{{3.0, 2.5, 1.5}, {2.0, 0.25, 0.6}},
                                                 {{3.5, 2.0, 1.4}, {5.7, 2.1, 1.0}},
                                                 {{3.0, 2.5, 1.5}, {4.3, 4.3, 0.7}},
                                                 {{3.0, 2.2, 1.3}, {0.2, 1.8, 1.0}}};
  int on_edges = 0, covered = 0, visible_edges = 0;
  std::vector<double> perp, angle;
  int within = 0;
  double max_perp = 0, max_angle = 0;
  for (size_t view = 0; view < views.size(); ++view) {
    const Isometry3 T = LookAt(views[view].first, views[view].second);
    const CleanImages img = renderer.Render(T);
    const cv::Mat gray = ToGray(img.color, view + 1);
    const std::vector<test::TrueEdge> edges = VisibleEdges(scene, cam, T, img.depth_m, 40.0);
    visible_edges += static_cast<int>(edges.size());
    LineFeatures lines;
    detector->Detect(gray, &lines);
    std::vector<double> coverage(edges.size(), 0.0);
    for (const auto& k : lines.keylines) {
      if (k.lineLength < 30) continue;
      const int e = test::EdgeOf(edges, k, 3.0, 5.0);
      if (e < 0) continue;  // texture, posters, books: no ground truth
      ++on_edges;
      const cv::Point2d p = test::StartOf(k), q = test::EndOf(k);
      max_perp = std::max({max_perp, test::LineDistance(edges[e], p), test::LineDistance(edges[e], q)});
      max_angle = std::max(max_angle, test::AngleDiffDeg(edges[e], p, q));
      coverage[e] += test::Coverage(edges[e], p, q);
      const double err = std::max(test::LineDistance(edges[e], p), test::LineDistance(edges[e], q));
      perp.push_back(err);
      angle.push_back(test::AngleDiffDeg(edges[e], p, q));
      within += err <= 1.0 && angle.back() <= 1.0;
    }
    for (double c : coverage) covered += c > 0.5;
  }
  auto pct = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(p * (v.size() - 1))];
  };
  std::printf(
      "lsd %-8s room: %d visible 3D edges >= 40 px, %d covered > 50%%; %d segments on them, "
      "perpendicular median %.3f p90 %.3f max %.3f px, angle median %.3f p90 %.3f max %.3f deg; %d within 1 px and 1 "
      "deg\n",
      GetParam().c_str(), visible_edges, covered, on_edges, pct(perp, 0.5), pct(perp, 0.9), max_perp, pct(angle, 0.5),
      pct(angle, 0.9), max_angle, within);
  // The painted cabinets have 2 mm door gaps and grooves at their edges and the books bands, so
  // the image edge next to a box edge can sit a pixel or two off the geometric one; a detector
  // that locks onto those (any of the variants does) makes the tail. The drawn-edge test in
  // line_detector_test.cc holds every segment to 1 px and 1 deg.
  EXPECT_GE(on_edges, 40);
  EXPECT_GE(covered, 40);
  EXPECT_LE(pct(perp, 0.5), 0.5);
  EXPECT_LE(pct(angle, 0.5), 0.5);
  EXPECT_GE(within, 0.6 * on_edges);
}

INSTANTIATE_TEST_SUITE_P(AllVariants, LsdRoom, testing::Values("grow", "half_res", "faithful"));

}  // namespace
}  // namespace mmvo
