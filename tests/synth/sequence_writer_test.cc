#include "mmvo/synth/sequence_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/test_support.h"
#include "io/text_lines.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<DataLine> DataLines(const std::string& path, int skip = 0) {
  std::vector<DataLine> out;
  ForEachDataLine(path, skip, [&](const DataLine& l) { out.push_back(l); });
  return out;
}

void ExpectPoseNear(const Isometry3& a, const Isometry3& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 2e-7);
  EXPECT_LT(RotationAngle(Isometry3(a.inverse() * b)), 1e-6);
}

SyntheticOptions Small(const std::string& layout, int frames) {
  SyntheticOptions o;
  ApplyLayoutDefaults(layout, &o);
  o.frames = frames;
  return o;
}

TEST(SequenceWriter, TumLayout) {
  const std::string dir = test::MakeTempDir("synth-tum");
  SyntheticSequence seq(Small("tum", 4));
  int reported = 0;
  WriteSequence("tum", seq, dir, {}, [&](int done, int total) {
    EXPECT_EQ(total, 4);
    reported = done;
  });
  EXPECT_EQ(reported, 4);

  const std::vector<std::string> rgb = Lines(dir + "/rgb.txt");
  ASSERT_EQ(rgb.size(), 7u);
  EXPECT_EQ(rgb[0], "# color images");
  EXPECT_EQ(rgb[2], "# timestamp filename");
  EXPECT_EQ(rgb[3], "1000.000000 rgb/1000.000000.png");
  EXPECT_EQ(rgb[4], "1000.033333 rgb/1000.033333.png");
  const std::vector<DataLine> depth = DataLines(dir + "/depth.txt");
  ASSERT_EQ(depth.size(), 4u);
  EXPECT_EQ(depth[0].number, 4);                 // after three '#' lines
  EXPECT_EQ(depth[1].fields[0], "1000.029333");  // 4 ms before the colour image
  EXPECT_EQ(depth[1].fields[1], "depth/1000.029333.png");

  RgbdFrame frame;
  seq.RenderFrame(1, &frame);
  const cv::Mat color = cv::imread(dir + "/rgb/1000.033333.png", cv::IMREAD_UNCHANGED);
  const cv::Mat depth_png = cv::imread(dir + "/depth/1000.029333.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(color.type(), CV_8UC3);
  ASSERT_EQ(depth_png.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(color, frame.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(depth_png, frame.depth_raw, cv::NORM_INF), 0.0);  // 5000 units per metre

  const Trajectory gt = ReadTumTrajectory(dir + "/groundtruth.txt");
  ASSERT_EQ(Lines(dir + "/groundtruth.txt")[2], "# timestamp tx ty tz qx qy qz qw");
  EXPECT_NEAR(gt.front().timestamp_s, 999.95, 1e-9);
  EXPECT_NEAR(gt.back().timestamp_s, 1000.15, 1e-9);
  ASSERT_EQ(gt.size(), 21u);  // 100 Hz
  for (const StampedPose& p : gt) ExpectPoseNear(p.T_world_cam, seq.trajectory().Pose(p.timestamp_s));

  const std::vector<DataLine> acc = DataLines(dir + "/accelerometer.txt");
  const std::vector<DataLine> imu = DataLines(dir + "/imu.txt");
  EXPECT_EQ(Lines(dir + "/accelerometer.txt")[2], "# timestamp ax ay az");
  EXPECT_EQ(Lines(dir + "/imu.txt")[0], "# timestamp gx gy gz ax ay az");
  ASSERT_EQ(acc.size(), seq.Imu().size());
  ASSERT_EQ(imu.size(), seq.Imu().size());
  for (size_t i = 0; i < imu.size(); i += 17) {
    const std::vector<double> a = ParseNumbers(acc[i], 4), g = ParseNumbers(imu[i], 7);
    const ImuSample& s = seq.Imu()[i];
    EXPECT_NEAR(a[0], s.timestamp_s, 1e-6);
    EXPECT_NEAR(g[0], s.timestamp_s, 1e-6);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a[1 + k], s.accel_m_s2[k], 1e-6);
      EXPECT_NEAR(g[1 + k], s.gyro_rad_s[k], 1e-9);
      EXPECT_NEAR(g[4 + k], s.accel_m_s2[k], 1e-9);
    }
  }
  const PinholeCamera cam = LoadCamera(dir + "/camera.yaml");
  EXPECT_EQ(cam.options().fx, 525.0);
  EXPECT_EQ(cam.options().cx, 319.5);
  EXPECT_EQ(cam.depth_scale(), 5000.0);
  // The effective options load back.
  SyntheticOptions back;
  ApplyYamlFile(dir + "/synthetic.yaml", VisitOf(&back), "synthetic");
  EXPECT_EQ(back.frames, 4);
  EXPECT_EQ(back.trajectory.type, "handheld");
}

TEST(SequenceWriter, IndoorMcdLayout) {
  const std::string dir = test::MakeTempDir("synth-mcd") + "/mcd_synth_s1r00";
  SyntheticOptions o = Small("indoormcd", 3);
  EXPECT_EQ(o.fps, 15.0);
  EXPECT_EQ(o.depth_scale, 1000.0);
  o.trajectory.type = "planar";
  SyntheticSequence seq(o);
  WriteSequence("indoormcd", seq, dir);

  RgbdFrame frame;
  seq.RenderFrame(2, &frame);
  EXPECT_NEAR(frame.timestamp_s, 1000.133333, 1e-9);
  const std::string name = "1000133333000.png";  // integer nanoseconds
  const cv::Mat color = cv::imread(dir + "/front/rgb/" + name, cv::IMREAD_UNCHANGED);
  const cv::Mat depth = cv::imread(dir + "/front/depth/" + name, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(color.type(), CV_8UC3);
  ASSERT_EQ(depth.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(color, frame.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(depth, frame.depth_raw, cv::NORM_INF), 0.0);
  // Millimetres: the planar camera sees surfaces 0.5-6 m away.
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_GT(hi, 2000.0);
  EXPECT_LE(hi, 6000.0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/front/rgb"), fs::directory_iterator{}), 3);

  const std::vector<std::string> gt_lines = Lines(dir + "/gt.txt");
  EXPECT_EQ(gt_lines[1], "# timestamp tx ty tz qx qy qz qw");
  TrajectoryReadOptions ro;
  ro.skip_header_lines = 2;
  const Trajectory gt = ReadTumTrajectory(dir + "/gt.txt", ro);
  ASSERT_EQ(gt.size(), 24u);  // 999.95 ... 1000.18 at 100 Hz
  for (const StampedPose& p : gt) ExpectPoseNear(p.T_world_cam, seq.trajectory().Pose(p.timestamp_s));

  EXPECT_EQ(Lines(dir + "/imu.txt")[0], "# timestamp_s gx gy gz ax ay az");
  const std::vector<DataLine> imu = DataLines(dir + "/imu.txt");
  ASSERT_EQ(imu.size(), seq.Imu().size());
  EXPECT_EQ(ParseNumbers(imu[0], 7).size(), 7u);
  const PinholeCamera cam = LoadCamera(dir + "/front/camera.yaml");
  EXPECT_EQ(cam.depth_scale(), 1000.0);
  EXPECT_EQ(cam.options().fy, 525.0);
}

TEST(SequenceWriter, ConvertsDepthScaleAndFrameStampGroundTruth) {
  const std::string dir = test::MakeTempDir("synth-conv");
  SyntheticOptions o = Small("tum", 2);  // 5000 units per metre, written as millimetres
  o.sensor.noise = false;
  SyntheticSequence seq(o);
  SequenceWriteOptions w;
  w.groundtruth_rate_hz = 0.0;
  WriteIndoorMcd(seq, dir, w);
  RgbdFrame frame;
  seq.RenderFrame(0, &frame);
  const cv::Mat mm = cv::imread(dir + "/front/depth/1000000000000.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  cv::Mat expected;
  frame.depth_raw.convertTo(expected, CV_32F, 0.2);
  cv::Mat got;
  mm.convertTo(got, CV_32F);
  EXPECT_LE(cv::norm(got, expected, cv::NORM_INF), 0.5 + 1e-3);
  TrajectoryReadOptions ro;
  ro.skip_header_lines = 2;
  const Trajectory gt = ReadTumTrajectory(dir + "/gt.txt", ro);
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_NEAR(gt[1].timestamp_s, 1000.033333, 1e-9);
}

TEST(SequenceWriter, ErrorsNameTheFileOrTheLayout) {
  const std::string base = test::MakeTempDir("synth-err");
  test::WriteFile(base + "/blocker", "not a folder");
  SyntheticSequence seq(Small("tum", 1));
  try {
    WriteTumRgbd(seq, base + "/blocker", {});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(base + "/blocker"), std::string::npos) << e.what();
  }
  try {
    WriteSequence("kitti", seq, base + "/x");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'kitti'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tum, indoormcd"), std::string::npos) << e.what();
  }
  SyntheticOptions o;
  EXPECT_THROW(ApplyLayoutDefaults("euroc", &o), ConfigError);
  EXPECT_THROW(FolderLayout("euroc"), ConfigError);
}

TEST(SequenceWriter, AFolderLayoutBundlesItsDefaultsCheckAndWriter) {
  const SequenceLayout layout = FolderLayout("indoormcd");
  SyntheticOptions o;
  o.frames = 2;
  layout.apply_defaults(&o);
  EXPECT_EQ(o.fps, 15.0);
  const std::string dir = test::MakeTempDir("layout-mcd");
  layout.check_destination(dir, false);
  SyntheticSequence seq(o);
  int reported = 0;
  layout.write(seq, dir, [&](int done, int) { reported = done; });
  EXPECT_EQ(reported, 2);
  EXPECT_TRUE(std::filesystem::exists(dir + "/gt.txt"));
  EXPECT_THROW(layout.check_destination(dir, false), InvalidInput);  // no longer empty
  layout.check_destination(dir, true);
}

}  // namespace
}  // namespace mmvo
