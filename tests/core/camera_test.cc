#include "mmvo/core/camera.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/io/camera_file.h"

namespace mmvo {
namespace {

TEST(Camera, ProjectMatchesOpenCv) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::vector<cv::Point3d> pts{{0.1, -0.2, 1.5}, {-0.4, 0.3, 2.0}, {0.0, 0.0, 1.0}, {0.5, 0.35, 1.2}};
  std::vector<cv::Point2d> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(cam.K()), cam.DistCoeffs(), cv_px);
  for (size_t i = 0; i < pts.size(); ++i) {
    Vec2 px;
    ASSERT_TRUE(cam.Project(Vec3(pts[i].x, pts[i].y, pts[i].z), &px));
    EXPECT_NEAR(px.x(), cv_px[i].x, 1e-9);
    EXPECT_NEAR(px.y(), cv_px[i].y, 1e-9);
  }
}

TEST(Camera, BackProjectInvertsProject) {
  const PinholeCamera cam(test::TumFr1Camera());
  for (double u = 10; u < 640; u += 90) {
    for (double v = 10; v < 480; v += 70) {
      const Vec3 p = cam.BackProject(Vec2(u, v), 2.5);
      EXPECT_DOUBLE_EQ(p.z(), 2.5);
      Vec2 px;
      ASSERT_TRUE(cam.Project(p, &px));
      EXPECT_NEAR(px.x(), u, 1e-6);
      EXPECT_NEAR(px.y(), v, 1e-6);
    }
  }
}

TEST(Camera, UndistortMatchesOpenCv) {
  const PinholeCamera cam(test::TumFr1Camera());
  std::vector<cv::Point2d> in{{20, 30}, {320, 240}, {600, 450}, {100, 400}}, out;
  cv::undistortPoints(in, out, cv::Mat(cam.K()), cam.DistCoeffs(), cv::noArray(), cv::Mat(cam.K()));
  for (size_t i = 0; i < in.size(); ++i) {
    const Vec2 u = cam.Undistort(Vec2(in[i].x, in[i].y));
    EXPECT_NEAR(u.x(), out[i].x, 0.05);  // OpenCV iterates a fixed 5 times; ours converges
    EXPECT_NEAR(u.y(), out[i].y, 0.05);
    const Vec2 d = cam.Distort(u);
    EXPECT_NEAR(d.x(), in[i].x, 1e-6);
    EXPECT_NEAR(d.y(), in[i].y, 1e-6);
  }
}

TEST(Camera, PointBehindCameraDoesNotProject) {
  const PinholeCamera cam;
  Vec2 px;
  EXPECT_FALSE(cam.Project(Vec3(0, 0, -1), &px));
  EXPECT_FALSE(cam.Project(Vec3(0, 0, 0), &px));
}

TEST(Camera, InvalidOptionsNameTheKey) {
  CameraOptions o;
  o.fx = -1;
  try {
    PinholeCamera cam(o);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos) << e.what();
  }
}

TEST(Camera, LoadsShippedCameraFiles) {
  for (const char* name : {"tum_fr1", "tum_fr2", "tum_fr3", "indoormcd_front"}) {
    const PinholeCamera cam = LoadCamera(test::SourceDir() + "/config/cameras/" + name + ".yaml");
    EXPECT_EQ(cam.width(), 640);
    EXPECT_EQ(cam.height(), 480);
  }
  const PinholeCamera fr1 = LoadCamera(test::SourceDir() + "/config/cameras/tum_fr1.yaml");
  EXPECT_DOUBLE_EQ(fr1.options().fx, 517.3);
  EXPECT_DOUBLE_EQ(fr1.options().k3, 1.1633);
  EXPECT_DOUBLE_EQ(fr1.depth_scale(), 5000.0);
}

TEST(Camera, CameraFileWithUnknownKeyIsRejected) {
  const std::string dir = test::MakeTempDir("camera");
  test::WriteFile(dir + "/cam.yaml", "camera:\n  fx: 500\n  focal: 3\n");
  try {
    LoadCamera(dir + "/cam.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("camera.focal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cam.yaml"), std::string::npos) << e.what();
  }
}

TEST(Camera, ImplausibleCalibrationsAreNamedErrors) {
  struct Case {
    std::function<void(CameraOptions*)> change;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](CameraOptions* o) { o->fx = 1e-30; }, "fx = 1e-30 px is not within"},
      {[](CameraOptions* o) { o->fy = 1e6; }, "fy = 1e+06 px is not within"},
      {[](CameraOptions* o) { o->fy = 1200; }, "differ by more than a factor 2"},
      {[](CameraOptions* o) { o->skew = 100; }, "skew = 100 px"},
      {[](CameraOptions* o) { o->k1 = 50; }, "radial distortion"},
      {[](CameraOptions* o) { o->k1 = -3; }, "radial distortion"},
      {[](CameraOptions* o) { o->p1 = 0.5; }, "tangential distortion"},
      {[](CameraOptions* o) { o->depth_scale = 1e-9; }, "depth_scale = 1e-09"},
      {[](CameraOptions* o) { o->readout_ms = 999; }, "readout_ms = 999"},
      {[](CameraOptions* o) { o->cx = 900; }, "principal point (cx, cy) = (900, 239.5) lies outside the 640x480 image"},
  };
  for (const Case& c : cases) {
    CameraOptions o;
    c.change(&o);
    try {
      o.Validate();
      ADD_FAILURE() << "accepted: " << c.expected;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

TEST(Camera, EveryShippedCameraFilePassesThePlausibilityBounds) {
  for (const auto& entry : std::filesystem::directory_iterator(test::SourceDir() + "/config/cameras")) {
    EXPECT_NO_THROW(LoadCamera(entry.path().string())) << entry.path();
  }
}

TEST(Camera, EqualityComparesEveryField) {
  const CameraOptions a;
  for (const auto& change : std::vector<std::function<void(CameraOptions*)>>{
           [](CameraOptions* o) { o->skew = 1; }, [](CameraOptions* o) { o->readout_ms = 10; },
           [](CameraOptions* o) { o->timestamp_row = 0; }, [](CameraOptions* o) { o->k3 = 0.1; },
           [](CameraOptions* o) { o->depth_scale = 1000; }, [](CameraOptions* o) { o->name = "x"; }}) {
    CameraOptions b = a;
    change(&b);
    EXPECT_TRUE(a != b);
  }
  EXPECT_TRUE(a == CameraOptions());
}

TEST(Camera, ACameraFileThatIsADirectoryOrDeviceIsRefusedAsSuch) {
  const std::string dir = test::MakeTempDir("camera");
  try {
    LoadCamera(dir);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadCamera("/dev/zero"), IoError);
}

}  // namespace
}  // namespace mmvo
