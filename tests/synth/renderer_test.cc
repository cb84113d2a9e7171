#include "mmvo/synth/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/core/timing.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/synth/sensor_model.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/synth/trajectory.h"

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

bool OnEdge(const cv::Mat& surface, int u, int v) {
  const int id = surface.at<int>(v, u);
  for (const auto& d : {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
    const int uu = std::clamp(u + d.x, 0, surface.cols - 1), vv = std::clamp(v + d.y, 0, surface.rows - 1);
    if (surface.at<int>(vv, uu) != id) return true;
  }
  return false;
}

// Checks pixels whose ray hits the wall x = 0 against an independent ray-plane intersection.
void CheckWallPixels(const Scene& scene, const PinholeCamera& cam, const Isometry3& T, int* checked) {
  const Renderer renderer(scene, cam);
  const CleanImages img = renderer.Render(T);
  SensorOptions exact;
  exact.noise = false;
  const cv::Mat raw = SensorModel(exact, cam.depth_scale()).Depth(img.depth_m, 1);
  double color_error = 0.0, shifted_error = 0.0;
  int n = 0;
  for (int v = 4; v < cam.height() - 4; v += 13) {
    for (int u = 4; u < cam.width() - 4; u += 17) {
      if (img.surface.at<int>(v, u) != 0 || OnEdge(img.surface, u, v)) continue;  // room face x = 0
      const Vec3 ray_cam = cam.BackProject(Vec2(u, v), 1.0);
      const Vec3 d = T.linear() * ray_cam;
      const double t = -T.translation().x() / d.x();
      const Vec3 p_world = T.translation() + t * d;
      ASSERT_NEAR(p_world.x(), 0.0, 1e-12);
      Vec2 px;
      ASSERT_TRUE(cam.Project(T.inverse() * p_world, &px));
      EXPECT_NEAR(px.x(), u, 1e-6);
      EXPECT_NEAR(px.y(), v, 1e-6);
      const double z = (T.inverse() * p_world).z();
      EXPECT_NEAR(img.depth_m.at<float>(v, u), z, 2e-6 * z) << u << "," << v;
      EXPECT_LE(std::fabs(raw.at<uint16_t>(v, u) / cam.depth_scale() - z), 0.5 / cam.depth_scale() + 1e-6);
      // The colour there is the scene's colour of that very point.
      SurfaceHit hit;
      hit.face = 0;
      hit.point = p_world;
      hit.normal = Vec3(1, 0, 0);
      const double footprint = z / (ray_cam.norm() * cam.options().fx) / std::max(std::fabs(d.normalized().x()), 0.2);
      const cv::Vec3f want = scene.Radiance(hit, footprint);
      color_error += cv::norm(img.color.at<cv::Vec3f>(v, u) - want);
      shifted_error += cv::norm(img.color.at<cv::Vec3f>(v, u + 3) - want);
      ++n;
    }
  }
  ASSERT_GT(n, 50);
  *checked += n;
  EXPECT_LT(color_error / n, 1e-4);
  EXPECT_GT(shifted_error / n, 100 * color_error / n + 0.01);  // the check can tell pixels apart
}

TEST(Renderer, WallPointsRenderWhereTheCameraProjectsThem) {
  const Scene scene(3);
  int checked = 0;
  const Isometry3 T = LookAt(Vec3(3.0, 3.0, 1.4), Vec3(0.0, 3.6, 1.2));
  CheckWallPixels(scene, SyntheticCamera(), T, &checked);
  // Same with a distorted camera (the IndoorMCD front calibration).
  CheckWallPixels(scene, LoadCamera(test::SourceDir() + "/config/cameras/indoormcd_front.yaml"), T, &checked);
  std::cout << "checked " << checked << " wall pixels\n";
}

TEST(Renderer, TileCullingGivesTheSameSurfacesAsTestingEveryBox) {
  const Scene scene(1);
  const PinholeCamera cam = SyntheticCamera();
  RenderOptions ro;
  ro.antialias = false;
  const Renderer renderer(scene, cam, ro);
  for (const char* type : {"handheld", "planar"}) {
    TrajectoryOptions to;
    to.type = type;
    const SyntheticTrajectory traj(to, 0.0);
    for (double t = 0.0; t < 60.0; t += 6.1) {
      const Isometry3 T = traj.Pose(t);
      const CleanImages img = renderer.Render(T);
      for (int v = 0; v < cam.height(); v += 5) {
        for (int u = 0; u < cam.width(); u += 7) {
          SurfaceHit hit;
          ASSERT_TRUE(scene.Intersect(T.translation(), T.linear() * cam.BackProject(Vec2(u, v), 1.0), &hit));
          ASSERT_EQ(img.surface.at<int>(v, u), 8 * (hit.primitive + 1) + hit.face)
              << type << " t=" << t << " px " << u << "," << v;
        }
      }
    }
  }
}

TEST(Renderer, AntialiasingChangesOnlyEdgePixels) {
  const Scene scene(1);
  RenderOptions off;
  off.antialias = false;
  const Isometry3 T = LookAt(Vec3(2.5, 2.0, 1.5), Vec3(0.2, 1.6, 0.9));  // the book shelf
  const CleanImages a = Renderer(scene, SyntheticCamera()).Render(T);
  const CleanImages b = Renderer(scene, SyntheticCamera(), off).Render(T);
  int changed = 0;
  for (int v = 0; v < a.color.rows; ++v) {
    for (int u = 0; u < a.color.cols; ++u) {
      const bool differs = cv::norm(a.color.at<cv::Vec3f>(v, u) - b.color.at<cv::Vec3f>(v, u)) > 0;
      if (differs) {
        ++changed;
        ASSERT_TRUE(OnEdge(b.surface, u, v)) << u << "," << v;
      }
    }
  }
  EXPECT_GT(changed, 1000);
  EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0.0);  // depth keeps the centre sample
}

// ORB features of one view and how many of the 4×4 image cells hold at least 3 of them.
void CountOrb(const Renderer& renderer, const SensorModel& sensor, const Isometry3& T, int* features, int* covered) {
  static const cv::Ptr<cv::ORB> orb = cv::ORB::create(500);
  cv::Mat gray;
  cv::cvtColor(sensor.Color(renderer.Render(T).color, 1.0, 1), gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  orb->detect(gray, keypoints);
  int cells[16] = {0};
  for (const auto& k : keypoints) {
    ++cells[static_cast<int>(k.pt.y / 120) * 4 + static_cast<int>(k.pt.x / 160)];
  }
  *features = static_cast<int>(keypoints.size());
  *covered = static_cast<int>(std::count_if(cells, cells + 16, [](int c) { return c >= 3; }));
}

TEST(Renderer, OrbFindsManyWellSpreadFeaturesEverywhere) {
  const Scene scene(1);
  const Renderer renderer(scene, SyntheticCamera());
  const SensorModel sensor(SensorOptions{}, 5000.0);
  int views = 0, fewest = 1000, fewest_cells = 16;
  auto check = [&](const Isometry3& T, const std::string& what) {
    int features = 0, covered = 0;
    CountOrb(renderer, sensor, T, &features, &covered);
    std::cout << what << ": " << features << " ORB features, " << covered << "/16 image cells with >= 3\n";
    EXPECT_GE(features, 300) << what;
    EXPECT_GE(covered, 8) << what;
    fewest = std::min(fewest, features);
    fewest_cells = std::min(fewest_cells, covered);
    ++views;
  };
  for (const char* type : {"handheld", "planar"}) {
    TrajectoryOptions to;
    to.type = type;
    const SyntheticTrajectory traj(to, 0.0);
    for (double t = 0.0; t < 80.0; t += 8.0) check(traj.Pose(t), type + std::string(" t=") + std::to_string(t));
  }
  // Anywhere in the room, 0.5 m from walls and furniture, looking anywhere between 60° down and up.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (views < 30) {
    // One draw per statement, z first (argument order is unspecified in C++; GCC's order): the same
    // views with every compiler.
    const double ez = unit(rng) * Scene::kRoomZ;
    const double ey = unit(rng) * Scene::kRoomY;
    const Vec3 eye(unit(rng) * Scene::kRoomX, ey, ez);
    if (!scene.IsFree(eye, 0.5, 0.5)) continue;
    const double yaw = 6.2832 * unit(rng), pitch = (unit(rng) - 0.5) * 2.0944;
    const Vec3 dir(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), std::sin(pitch));
    std::ostringstream what;
    what << "random view from (" << eye.transpose() << ") yaw " << yaw << " pitch " << pitch;
    check(LookAt(eye, eye + dir), what.str());
  }
  std::cout << views << " views: fewest features " << fewest << ", fewest covered cells " << fewest_cells << "\n";
}

TEST(Renderer, RenderTime) {
  const Scene scene(1);
  const Renderer renderer(scene, SyntheticCamera());
  const SensorModel sensor(SensorOptions{}, 5000.0);
  TrajectoryOptions to;
  const SyntheticTrajectory traj(to, 0.0);
  CleanImages img;
  cv::Mat color, depth;
  std::vector<double> render_ms, total_ms;
  for (int i = 0; i < 20; ++i) {
    const Stopwatch watch;
    renderer.Render(traj.Pose(0.5 * i), &img);
    render_ms.push_back(watch.ElapsedMs());
    sensor.Color(img.color, 1.0, i, &color);
    sensor.Depth(img.depth_m, i, &depth);
    total_ms.push_back(watch.ElapsedMs());
  }
  std::cout << "640x480 render: median " << Percentile(render_ms, 50) << " ms, min "
            << *std::min_element(render_ms.begin(), render_ms.end()) << " ms; with sensor model: median "
            << Percentile(total_ms, 50) << " ms (" << cv::getNumThreads() << " threads)\n";
  // Printed, not asserted (speed is the benchmarks' to measure; sanitizer builds are 5x slower).
  EXPECT_GT(Percentile(total_ms, 50), 0.0);
}

TEST(Renderer, SamePoseSameImageAndCameraOutsideTheRoomThrows) {
  const Scene scene(1);
  const Renderer renderer(scene, SyntheticCamera());
  const Isometry3 T = LookAt(Vec3(3.0, 2.0, 1.2), Vec3(5.0, 4.0, 0.8));
  const CleanImages a = renderer.Render(T), b = renderer.Render(T);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0.0);
  try {
    renderer.Render(LookAt(Vec3(7.0, 2.0, 1.2), Vec3(3.0, 2.0, 1.2)));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("outside the room"), std::string::npos) << e.what();
  }
}

// A rolling-shutter render takes each row from its own pose: with every row at pose A except a band
// at pose B, the band's rows equal the rows of a plain render from B and the others those from A
// (antialiasing off: it looks at the neighbouring rows). All rows at one pose give the plain render.
TEST(Renderer, ARollingShutterRenderTakesEachRowFromItsOwnPose) {
  const Scene scene(1);
  RenderOptions no_aa;
  no_aa.antialias = false;
  const Renderer renderer(scene, SyntheticCamera(), no_aa);
  const Isometry3 A = LookAt(Vec3(3.0, 2.0, 1.2), Vec3(5.0, 4.0, 0.8));
  const Isometry3 B = LookAt(Vec3(3.1, 2.05, 1.25), Vec3(5.0, 3.6, 1.0));
  std::vector<Isometry3> rows(480, A);
  for (int v = 200; v < 260; ++v) rows[v] = B;
  CleanImages mixed;
  renderer.Render(rows, &mixed);
  const CleanImages a = renderer.Render(A), b = renderer.Render(B);
  EXPECT_EQ(cv::norm(mixed.color.rowRange(200, 260), b.color.rowRange(200, 260), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(mixed.depth_m.rowRange(200, 260), b.depth_m.rowRange(200, 260), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(mixed.color.rowRange(0, 200), a.color.rowRange(0, 200), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(mixed.color.rowRange(260, 480), a.color.rowRange(260, 480), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.color.rowRange(200, 260), b.color.rowRange(200, 260), cv::NORM_INF), 0.1);

  const Renderer aa(scene, SyntheticCamera());
  CleanImages same;
  aa.Render(std::vector<Isometry3>(480, A), &same);
  EXPECT_EQ(cv::norm(same.color, aa.Render(A).color, cv::NORM_INF), 0.0);
  EXPECT_THROW(renderer.Render(std::vector<Isometry3>(479, A), &same), InvalidInput);
}

}  // namespace
}  // namespace mmvo
