#include "mmvo/io/tum_dataset.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

#include "io/sequence_fixture.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::MessageOf;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string MakeTum(const std::string& tag) {
  const std::string dir = test::MakeTempDir(tag);
  test::WriteTumSequence(dir, test::TumColorStamps(), test::TumDepthStamps());
  return dir;
}

std::string OpenError(const std::string& dir) {
  return MessageOf<IoError>([&] { OpenTumSequence(dir, DatasetOptions{}, 5000.0); });
}

TEST(TumDataset, AssociatesAndDropsColourWithoutDepth) {
  const std::string dir = MakeTum("tum-assoc");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  ASSERT_EQ(reader->NumFrames(), 4);  // colour 10.066 has no depth within 0.02 s
  const std::vector<double> t = reader->FrameTimestamps();
  const std::vector<double> expected{10.000, 10.033, 10.100, 10.133};
  ASSERT_EQ(t.size(), expected.size());
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], expected[i], 1e-9);
  EXPECT_EQ(reader->Name(), std::filesystem::path(dir).filename().string());
}

TEST(TumDataset, KeepsUnpairedColourWithoutDepthWhenAsked) {
  const std::string dir = MakeTum("tum-keep");
  DatasetOptions keep;
  keep.unpaired_color = "keep";
  const auto reader = OpenTumSequence(dir, keep, 5000.0);
  ASSERT_EQ(reader->NumFrames(), 5);
  const std::vector<double> expected{10.000, 10.033, 10.066, 10.100, 10.133};
  const std::vector<double> t = reader->FrameTimestamps();
  ASSERT_EQ(t.size(), expected.size());
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], expected[i], 1e-9);
  RgbdFrame f;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(reader->Next(&f).status, ReadStatus::kOk);
    EXPECT_EQ(f.color.empty(), false);
    EXPECT_EQ(f.depth_raw.empty(), i == 2) << "frame " << i;
  }
}

TEST(TumDataset, AssociationDiffIsConfigurable) {
  const std::string dir = MakeTum("tum-diff");
  DatasetOptions tight;
  tight.max_association_diff_s = 0.004;  // keeps only the 0.002 s pairs
  const auto reader = OpenTumSequence(dir, tight, 5000.0);
  const std::vector<double> t = reader->FrameTimestamps();
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[0], 10.033, 1e-9);
  EXPECT_NEAR(t[1], 10.133, 1e-9);

  // At 0.03 s colour 10.066 could reach depth 10.095 (0.029 s), but colour 10.100 is closer to it
  // (0.005 s) and association is one-to-one, so the count stays 4.
  DatasetOptions loose;
  loose.max_association_diff_s = 0.03;
  EXPECT_EQ(OpenTumSequence(dir, loose, 5000.0)->NumFrames(), 4);
}

TEST(TumDataset, StreamsFramesInOrderWithDepthScale) {
  const std::string dir = MakeTum("tum-stream");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  const std::vector<double> color_t{10.000, 10.033, 10.100, 10.133};
  const std::vector<double> depth_t{10.005, 10.035, 10.095, 10.131};
  for (int i = 0; i < 4; ++i) {
    RgbdFrame f;
    const ReadResult r = reader->Next(&f);
    ASSERT_EQ(r.status, ReadStatus::kOk) << r.error;
    EXPECT_EQ(f.index, i);
    EXPECT_NEAR(f.timestamp_s, color_t[i], 1e-9);
    EXPECT_NEAR(f.depth_timestamp_s, depth_t[i], 1e-9);
    EXPECT_EQ(f.color.type(), CV_8UC3);
    EXPECT_EQ(f.depth_raw.type(), CV_16UC1);
    EXPECT_EQ(f.color.cols, test::kWidth);
    EXPECT_EQ(f.color.rows, test::kHeight);
    EXPECT_DOUBLE_EQ(f.depth_scale, 5000.0);
    EXPECT_NEAR(f.DepthAt(10, 20), (1000.0 + 100.0 * i) / 5000.0, 1e-12);  // 0.20, 0.22, 0.24, 0.26 m
    // Colour frame 2 (10.066) is skipped, so streamed frames 2 and 3 are colour images 3 and 4.
    const int color_index = i < 2 ? i : i + 1;
    EXPECT_EQ(f.color.at<cv::Vec3b>(0, 0), test::TestColor(color_index).at<cv::Vec3b>(0, 0));
    EXPECT_TRUE(Contains(f.color_path, "rgb/" + test::StampName(color_t[i]) + ".png")) << f.color_path;
  }
  RgbdFrame f;
  EXPECT_EQ(reader->Next(&f).status, ReadStatus::kEnd);
  EXPECT_EQ(reader->Next(&f).status, ReadStatus::kEnd);
}

TEST(TumDataset, OtherDepthScaleIsStoredInFrames) {
  const std::string dir = MakeTum("tum-scale");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 1000.0);
  RgbdFrame f;
  ASSERT_EQ(reader->Next(&f).status, ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(f.depth_scale, 1000.0);
  EXPECT_NEAR(f.DepthAt(0, 0), 1.0, 1e-12);  // raw 1000 at 1000 units/m
  EXPECT_THROW(OpenTumSequence(dir, DatasetOptions{}, 0.0), InvalidInput);
}

TEST(TumDataset, ImagesAreReadOnlyInNext) {
  const std::string dir = MakeTum("tum-lazy");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  // Removing an image after opening must only affect that frame.
  std::filesystem::remove(dir + "/rgb/" + test::StampName(10.033) + ".png");
  RgbdFrame f;
  EXPECT_EQ(reader->Next(&f).status, ReadStatus::kOk);
  const ReadResult r = reader->Next(&f);
  EXPECT_EQ(r.status, ReadStatus::kCorrupt);
  EXPECT_TRUE(Contains(r.error, "rgb/10.033000.png")) << r.error;
  EXPECT_TRUE(Contains(r.error, "missing")) << r.error;
  EXPECT_EQ(f.index, 1);
  EXPECT_NEAR(f.timestamp_s, 10.033, 1e-9);
  EXPECT_TRUE(f.color.empty());
  ASSERT_EQ(reader->Next(&f).status, ReadStatus::kOk);
  EXPECT_EQ(f.index, 2);
}

TEST(TumDataset, GroundTruthAndAccelerometer) {
  const std::string dir = MakeTum("tum-gt");
  EXPECT_TRUE(OpenTumSequence(dir, DatasetOptions{}, 5000.0)->GroundTruth().empty());
  EXPECT_TRUE(OpenTumSequence(dir, DatasetOptions{}, 5000.0)->Imu().empty());
  test::WriteFile(dir + "/groundtruth.txt",
                  "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
                  "9.99 1.0 2.0 3.0 0 0 0 1\n10.01 1.1 2.0 3.0 0 0 0.7071068 0.7071068\n10.03 1.2 2.0 3.0 0 0 0 1\n");
  test::WriteFile(dir + "/accelerometer.txt",
                  "# accelerometer data\n# timestamp ax ay az\n10.000 0.1 9.8 -0.2\n10.002 0.2 9.7 -0.3\n");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  const Trajectory& gt = reader->GroundTruth();
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_NEAR(gt[1].timestamp_s, 10.01, 1e-9);
  EXPECT_NEAR(gt[1].T_world_cam.translation().x(), 1.1, 1e-9);
  EXPECT_NEAR(RotationAngle(gt[1].T_world_cam), 1.5707963267948966, 1e-6);  // 90 deg about z
  const ImuSamples& imu = reader->Imu();
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_TRUE(imu[1].has_accel);
  EXPECT_FALSE(imu[1].has_gyro);
  EXPECT_NEAR(imu[1].timestamp_s, 10.002, 1e-9);
  EXPECT_NEAR(imu[1].accel_m_s2.y(), 9.7, 1e-12);
  EXPECT_EQ(reader->CalibrationFile(), "");
}

TEST(TumDataset, ImuTxtPreferredAndCalibrationFound) {
  const std::string dir = MakeTum("tum-imu");
  test::WriteFile(dir + "/accelerometer.txt", "10.000 0.1 9.8 -0.2\n");
  test::WriteFile(dir + "/imu.txt",
                  "# timestamp_s gx gy gz ax ay az\n10.0 0.01 0.02 0.03 0 9.81 0\n"
                  "10.005 0.04 0.05 0.06 0 9.80 0\n10.010 0.07 0.08 0.09 0 9.79 0\n");
  test::WriteFile(dir + "/camera.yaml", "camera:\n  fx: 500\n");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  ASSERT_EQ(reader->Imu().size(), 3u);
  EXPECT_TRUE(reader->Imu()[2].has_gyro);
  EXPECT_NEAR(reader->Imu()[2].gyro_rad_s.z(), 0.09, 1e-12);
  EXPECT_EQ(reader->CalibrationFile(), (std::filesystem::path(dir) / "camera.yaml").string());
}

TEST(TumDataset, IndexErrorsNameFileAndLine) {
  const std::string missing = test::MakeTempDir("tum-missing") + "/no_such_sequence";
  std::string e = OpenError(missing);
  EXPECT_TRUE(Contains(e, missing + ": TUM RGB-D sequence folder not found")) << e;

  const std::string dir = MakeTum("tum-err");
  std::filesystem::remove(dir + "/rgb.txt");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, dir + "/rgb.txt: TUM image list not found")) << e;

  test::WriteFile(dir + "/rgb.txt", "# c\n10.0 rgb/a.png\n10.1\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "rgb.txt:3: expected 2 fields (timestamp filename), found 1")) << e;

  test::WriteFile(dir + "/rgb.txt", "10.0 rgb/a.png\nten rgb/b.png\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "rgb.txt:2: field 1 'ten' is not a number")) << e;

  test::WriteFile(dir + "/rgb.txt", "10.0 rgb/a.png\n10.1 rgb/b.png\n");
  test::WriteFile(dir + "/depth.txt", "# d\n10.0 depth/a.png\n10.0 depth/b.png\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "depth.txt:3: timestamp 10.0 does not increase")) << e;

  test::WriteFile(dir + "/depth.txt", "20.0 depth/a.png\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "no colour image of " + dir + "/rgb.txt (2 listed) has a depth image")) << e;
}

TEST(TumDataset, MalformedOptionalFilesAreErrors) {
  const std::string dir = MakeTum("tum-opt-err");
  test::WriteFile(dir + "/groundtruth.txt", "# gt\n10.0 0 0 0 0 0 0 1\n10.1 0 0 0 0 0 1\n");
  std::string e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "groundtruth.txt:3: expected 8 fields, found 7")) << e;
  std::filesystem::remove(dir + "/groundtruth.txt");

  test::WriteFile(dir + "/accelerometer.txt", "10.0 0 9.8 0\n10.1 0 9.8\n");
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "accelerometer.txt:2: expected 4 fields, found 3")) << e;
}

TEST(TumDataset, AnOptionalFileThatIsADirectoryOrFifoIsAnErrorNotAbsent) {
  const std::string dir = MakeTum("tum-dir-imu");
  std::filesystem::create_directory(dir + "/imu.txt");
  std::string e = OpenError(dir);
  EXPECT_TRUE(Contains(e, dir + "/imu.txt: IMU file is a directory")) << e;
  std::filesystem::remove(dir + "/imu.txt");
  ASSERT_EQ(::mkfifo((dir + "/groundtruth.txt").c_str(), 0600), 0);
  e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "groundtruth.txt: ground truth is a FIFO")) << e;
}

TEST(TumDataset, TimestampsOutsideThePlausibleRangeAreNamed) {
  const std::string dir = MakeTum("tum-1e300");
  test::WriteFile(dir + "/rgb.txt", "10.0 rgb/a.png\n1e300 rgb/b.png\n");
  const std::string e = OpenError(dir);
  EXPECT_TRUE(Contains(e, "rgb.txt:2: timestamp '1e300' is outside the plausible range")) << e;
}

TEST(TumDataset, InputFilesListEveryFileRead) {
  const std::string dir = MakeTum("tum-inputs");
  test::WriteFile(dir + "/groundtruth.txt", "10.0 0 0 0 0 0 0 1\n");
  const auto reader = OpenTumSequence(dir, DatasetOptions{}, 5000.0);
  const std::vector<std::string> files = reader->InputFiles();
  for (const std::string& f : {dir + "/rgb.txt", dir + "/depth.txt", dir + "/groundtruth.txt"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), f), files.end()) << f;
  }
  EXPECT_EQ(files.size(), 3u + 2u * static_cast<size_t>(reader->NumFrames()));
}

}  // namespace
}  // namespace mmvo
