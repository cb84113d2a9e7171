#include "mmvo/io/indoormcd_dataset.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "io/sequence_fixture.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;
using test::MessageOf;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Colour at 0.966666667, 1.033333333, 1.1, 1.166666667 s; depth 0.966, 1.034, 1.101, 1.2 s: the last
// colour image is 0.033 s from any depth. "966666667" sorts after "1033333333" as text, so only a
// numeric sort gives the right order. Depth image k has raw value 2000 + 500 k.
const std::vector<uint64_t> kColorNs{1033333333, 966666667, 1166666667, 1100000000};
const std::vector<uint64_t> kDepthNs{966000000, 1034000000, 1101000000, 1200000000};

std::string MakeMcd(const std::string& tag, const std::string& depth_dir = "depth") {
  const std::string dir = test::MakeTempDir(tag) + "/mcd_hcd_nosync_s1r00";
  for (size_t i = 0; i < kColorNs.size(); ++i) {
    test::WriteImage(dir + "/front/rgb/" + std::to_string(kColorNs[i]) + ".png", test::TestColor(static_cast<int>(i)));
  }
  for (size_t k = 0; k < kDepthNs.size(); ++k) {
    test::WriteImage(dir + "/front/" + depth_dir + "/" + std::to_string(kDepthNs[k]) + ".png",
                     test::TestDepth(static_cast<uint16_t>(2000 + 500 * k)));
  }
  test::WriteFile(dir + "/gt.txt",
                  "Vicon ground truth, front camera\ntimestamp tx ty tz qx qy qz qw\n"
                  "0.95 0.1 0.2 0.3 0 0 0 1\n1.00 0.2 0.2 0.3 0 0 0 1\n1.05 0.3 0.2 0.3 0 0 0 1\n");
  return dir;
}

std::string OpenError(const std::string& dir, const DatasetOptions& o = {}) {
  return MessageOf<IoError>([&] { OpenIndoorMcdSequence(dir, o, 1000.0); });
}

TEST(IndoorMcdDataset, ReadsLayoutWithNanosecondNames) {
  const std::string dir = MakeMcd("mcd-layout");
  const auto reader = OpenIndoorMcdSequence(dir, DatasetOptions{}, 1000.0);
  EXPECT_EQ(reader->Name(), "mcd_hcd_nosync_s1r00");
  const std::vector<double> t = reader->FrameTimestamps();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0], 0.966666667, 1e-12);
  EXPECT_NEAR(t[1], 1.033333333, 1e-12);
  EXPECT_NEAR(t[2], 1.1, 1e-12);

  const std::vector<int> color_written_as{1, 0, 3};  // position in kColorNs of each frame
  for (int i = 0; i < 3; ++i) {
    RgbdFrame f;
    const ReadResult r = reader->Next(&f);
    ASSERT_EQ(r.status, ReadStatus::kOk) << r.error;
    EXPECT_NEAR(f.depth_timestamp_s, kDepthNs[i] * 1e-9, 1e-12);
    EXPECT_DOUBLE_EQ(f.depth_scale, 1000.0);
    EXPECT_NEAR(f.DepthAt(3, 4), (2000.0 + 500.0 * i) / 1000.0, 1e-12);  // 2.0, 2.5, 3.0 m
    EXPECT_EQ(f.color.at<cv::Vec3b>(0, 0), test::TestColor(color_written_as[i]).at<cv::Vec3b>(0, 0));
  }
  RgbdFrame f;
  EXPECT_EQ(reader->Next(&f).status, ReadStatus::kEnd);

  const Trajectory& gt = reader->GroundTruth();  // two header lines skipped
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_NEAR(gt[2].timestamp_s, 1.05, 1e-12);
  EXPECT_NEAR(gt[2].T_world_cam.translation().x(), 0.3, 1e-12);
  EXPECT_TRUE(reader->Imu().empty());
  EXPECT_EQ(reader->CalibrationFile(), "");
}

TEST(IndoorMcdDataset, ImuCalibrationAndConfiguredNames) {
  const std::string dir = MakeMcd("mcd-imu", "aligned_depth");
  test::WriteFile(dir + "/imu.txt",
                  "# timestamp_s gx gy gz ax ay az\n0.950 0.1 0.2 0.3 0.0 9.81 0.1\n"
                  "0.954 0.4 0.5 0.6 0.1 9.80 0.2\n");
  test::WriteFile(dir + "/front/camera.yaml", "camera:\n  fx: 601.2\n");
  DatasetOptions o;
  o.indoormcd_depth_dir = "aligned_depth";
  const auto reader = OpenIndoorMcdSequence(dir, o, 1000.0);
  EXPECT_EQ(reader->NumFrames(), 3);
  ASSERT_EQ(reader->Imu().size(), 2u);
  EXPECT_TRUE(reader->Imu()[1].has_gyro);
  EXPECT_TRUE(reader->Imu()[1].has_accel);
  EXPECT_NEAR(reader->Imu()[1].gyro_rad_s.y(), 0.5, 1e-12);
  EXPECT_NEAR(reader->Imu()[1].accel_m_s2.z(), 0.2, 1e-12);
  EXPECT_EQ(reader->CalibrationFile(), (fs::path(dir) / "front" / "camera.yaml").string());

  // Explicit relative paths are taken from the sequence folder.
  fs::rename(dir + "/imu.txt", dir + "/imu_250hz.txt");
  test::WriteFile(dir + "/calib/front.yaml", "camera:\n  fx: 601.2\n");
  o.indoormcd_imu_file = "imu_250hz.txt";
  o.indoormcd_calibration = "calib/front.yaml";
  const auto r2 = OpenIndoorMcdSequence(dir, o, 1000.0);
  EXPECT_EQ(r2->Imu().size(), 2u);
  EXPECT_EQ(r2->CalibrationFile(), (fs::path(dir) / "calib/front.yaml").string());

  o.indoormcd_calibration = "calib/left.yaml";
  const std::string e = OpenError(dir, o);
  EXPECT_EQ(e, dir + "/calib/left.yaml: calibration file (dataset.indoormcd_calibration) not found");
}

TEST(IndoorMcdDataset, MissingGroundTruthIsEmpty) {
  const std::string dir = MakeMcd("mcd-nogt");
  fs::remove(dir + "/gt.txt");
  EXPECT_TRUE(OpenIndoorMcdSequence(dir, DatasetOptions{}, 1000.0)->GroundTruth().empty());
}

TEST(IndoorMcdDataset, ErrorsNameTheExpectedPath) {
  const std::string dir = MakeMcd("mcd-err");
  std::string e = OpenError(dir + "_missing");
  EXPECT_EQ(e, dir + "_missing: IndoorMCD sequence folder not found");

  DatasetOptions left;
  left.indoormcd_camera = "left";
  e = OpenError(dir, left);
  EXPECT_EQ(e, dir + "/left: IndoorMCD camera folder (dataset.indoormcd_camera) not found");

  DatasetOptions other_depth;
  other_depth.indoormcd_depth_dir = "aligned_depth";
  e = OpenError(dir, other_depth);
  EXPECT_EQ(e, dir + "/front/aligned_depth: IndoorMCD depth folder (dataset.indoormcd_depth_dir) not found");

  test::WriteImage(dir + "/front/rgb/frame_0001.png", test::TestColor(0));
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, dir + "/front/rgb/frame_0001.png: image file name is not an integer timestamp")) << e;
  fs::remove(dir + "/front/rgb/frame_0001.png");

  test::WriteImage(dir + "/front/rgb/0966666667.png", test::TestColor(0));  // same stamp as 966666667.png
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "966666667.png: same timestamp as ")) << e;
  fs::remove(dir + "/front/rgb/0966666667.png");

  test::WriteFile(dir + "/gt.txt", "header 1\nheader 2\n0.95 0.1 0.2 0.3 0 0 0 1\n0.90 0.1 0.2 0.3 0 0 0 1\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, dir + "/gt.txt:4: timestamp 0.90 does not increase")) << e;
  DatasetOptions no_header;
  no_header.indoormcd_gt_header_lines = 0;
  e = OpenError(dir, no_header);
  EXPECT_TRUE(Contains(e, dir + "/gt.txt:1: expected 8 fields, found 2")) << e;
  fs::remove(dir + "/gt.txt");

  test::WriteFile(dir + "/imu.txt", "# timestamp_s gx gy gz ax ay az\n0.95 0 0 0 0 9.8 0\n0.96 0 0 0 0 9.8\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, dir + "/imu.txt:3: expected 7 fields, found 6")) << e;
  fs::remove(dir + "/imu.txt");

  fs::remove_all(dir + "/front/rgb");
  e = OpenError(dir);
  EXPECT_EQ(e, dir + "/front/rgb: IndoorMCD colour folder (dataset.indoormcd_color_dir) not found");
  fs::create_directories(dir + "/front/rgb");
  e = OpenError(dir);
  EXPECT_EQ(e, dir + "/front/rgb: no <timestamp_ns>.png images in folder");
}

TEST(IndoorMcdDataset, LargeNanosecondStampsKeepMicroseconds) {
  const std::string dir = test::MakeTempDir("mcd-ns");
  test::WriteImage(dir + "/1650000000123456789.png", test::TestColor(0));
  test::WriteImage(dir + "/1650000000190123456.png", test::TestColor(1));
  test::WriteFile(dir + "/notes.txt", "ignored: not a .png\n");
  const std::vector<StampedFile> files = ListNanosecondImages(dir);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_NEAR(files[0].timestamp_s - 1650000000.0, 0.123456789, 1e-6);
  EXPECT_NEAR(files[1].timestamp_s - files[0].timestamp_s, 0.066666667, 1e-6);
  EXPECT_EQ(files[1].path, dir + "/1650000000190123456.png");
}

}  // namespace
}  // namespace mmvo
