#include "mmvo/synth/synthetic_sequence.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/io/camera_file.h"

namespace mmvo {
namespace {

SyntheticOptions Small(int frames = 8) {
  SyntheticOptions o;
  o.frames = frames;
  return o;
}

double Sharpness(const cv::Mat& color) {
  cv::Mat gray, lap;
  cv::cvtColor(color, gray, cv::COLOR_BGR2GRAY);
  cv::Laplacian(gray, lap, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0];
}

TEST(SyntheticSequence, ReadsLikeASequence) {
  SyntheticSequence seq(Small(5));
  EXPECT_EQ(seq.Name(), "synthetic_handheld_seed1");
  EXPECT_EQ(seq.NumFrames(), 5);
  EXPECT_EQ(seq.CalibrationFile(), "");
  const std::vector<double> stamps = seq.FrameTimestamps();
  ASSERT_EQ(stamps.size(), 5u);
  ASSERT_EQ(seq.GroundTruth().size(), 5u);
  RgbdFrame frame;
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(seq.Next(&frame).status, ReadStatus::kOk);
    EXPECT_EQ(frame.index, i);
    EXPECT_EQ(frame.timestamp_s, stamps[i]);
    EXPECT_EQ(frame.depth_timestamp_s, stamps[i]);
    EXPECT_NEAR(stamps[i], 1000.0 + i / 30.0, 1e-6);
    EXPECT_EQ(frame.color.type(), CV_8UC3);
    EXPECT_EQ(frame.depth_raw.type(), CV_16UC1);
    EXPECT_EQ(frame.color.size(), cv::Size(640, 480));
    EXPECT_EQ(frame.depth_scale, 5000.0);
    EXPECT_GT(cv::countNonZero(frame.depth_raw), 0.9 * 640 * 480);
    EXPECT_EQ(seq.GroundTruth()[i].timestamp_s, stamps[i]);
    const Isometry3 T = seq.trajectory().Pose(stamps[i]);
    EXPECT_TRUE(seq.GroundTruth()[i].T_world_cam.isApprox(T, 1e-12));
  }
  EXPECT_EQ(seq.Next(&frame).status, ReadStatus::kEnd);
  seq.Rewind();
  ASSERT_EQ(seq.Next(&frame).status, ReadStatus::kOk);
  EXPECT_EQ(frame.index, 0);
  // The IMU starts imu.lead_in_s (1 s) before the first frame and ends 0.1 s after the last, at 200 Hz.
  ASSERT_FALSE(seq.Imu().empty());
  EXPECT_NEAR(seq.Imu().front().timestamp_s, stamps.front() - 1.0, 1e-9);
  EXPECT_GE(seq.Imu().back().timestamp_s, stamps.back() + 0.095);
  EXPECT_NEAR(seq.Imu()[1].timestamp_s - seq.Imu()[0].timestamp_s, 0.005, 1e-9);
}

TEST(SyntheticSequence, SameSeedSameImagesOtherSeedOtherImages) {
  SyntheticSequence a(Small()), b(Small());
  SyntheticOptions other = Small();
  other.seed = 2;
  SyntheticSequence c(other);
  RgbdFrame fa, fb, fc;
  for (int i : {0, 5}) {
    a.RenderFrame(i, &fa);
    b.RenderFrame(i, &fb);
    c.RenderFrame(i, &fc);
    EXPECT_EQ(cv::norm(fa.color, fb.color, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fa.depth_raw, fb.depth_raw, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(fa.color, fc.color, cv::NORM_L1) / fa.color.total(), 5.0);
  }
  // Rendering order does not matter: frame 5 after frame 0 equals frame 5 alone.
  SyntheticSequence d(Small());
  d.RenderFrame(5, &fb);
  EXPECT_EQ(cv::norm(fa.color, fb.color, cv::NORM_INF), 0.0);
}

TEST(SyntheticSequence, BlackFramesAndExposureJumps) {
  SyntheticOptions o = Small(6);
  o.sensor.noise = false;
  o.black_frames = {"1", "3-4"};
  o.exposure_jumps.frames = {"2"};
  o.exposure_jumps.gain = 0.5;
  SyntheticSequence seq(o);
  o.black_frames.clear();
  o.exposure_jumps.frames.clear();
  SyntheticSequence plain(o);
  RgbdFrame f, p;
  for (int i : {1, 3, 4}) {
    seq.RenderFrame(i, &f);
    plain.RenderFrame(i, &p);
    EXPECT_EQ(cv::countNonZero(f.color.reshape(1)), 0) << i;
    EXPECT_EQ(cv::norm(f.depth_raw, p.depth_raw, cv::NORM_INF), 0.0) << "depth is kept";
  }
  seq.RenderFrame(2, &f);
  plain.RenderFrame(2, &p);
  const double ratio = cv::mean(f.color)[1] / cv::mean(p.color)[1];
  EXPECT_NEAR(ratio, 0.5, 0.01);

  o.black_frames = {"0"};
  o.black_frames_zero_depth = true;
  SyntheticSequence zero(o);
  zero.RenderFrame(0, &f);
  EXPECT_EQ(cv::countNonZero(f.depth_raw), 0);
}

TEST(SyntheticSequence, PeriodicExposureJumps) {
  SyntheticOptions o = Small(12);
  o.sensor.noise = false;
  o.exposure_jumps.period_frames = 5;
  o.exposure_jumps.duration_frames = 2;
  o.exposure_jumps.gain = 2.0;
  SyntheticSequence seq(o);
  o.exposure_jumps.period_frames = 0;
  SyntheticSequence plain(o);
  RgbdFrame f, p;
  for (int i = 0; i < 12; ++i) {
    seq.RenderFrame(i, &f);
    plain.RenderFrame(i, &p);
    const bool jump = i == 5 || i == 6 || i == 10 || i == 11;
    EXPECT_EQ(cv::norm(f.color, p.color, cv::NORM_INF) > 0, jump) << i;
  }
}

TEST(SyntheticSequence, MotionBlurSoftensTheImage) {
  SyntheticOptions o = Small(3);
  o.sensor.noise = false;
  o.trajectory.speed_scale = 2.0;
  SyntheticSequence sharp(o);
  o.motion_blur.enabled = true;
  o.motion_blur.exposure_s = 0.03;
  SyntheticSequence blurred(o);
  RgbdFrame a, b;
  sharp.RenderFrame(1, &a);
  blurred.RenderFrame(1, &b);
  std::cout << "sharpness (Laplacian sigma): " << Sharpness(a.color) << " sharp, " << Sharpness(b.color)
            << " blurred\n";
  EXPECT_LT(Sharpness(b.color), 0.8 * Sharpness(a.color));
  EXPECT_EQ(cv::norm(a.depth_raw, b.depth_raw, cv::NORM_INF), 0.0);  // depth is not blurred
  // Blurred around the same pose: the images still agree on average.
  EXPECT_LT(cv::norm(a.color, b.color, cv::NORM_L1) / a.color.total() / 3.0, 25.0);
}

TEST(SyntheticSequence, FactoryCameraAndErrors) {
  const std::unique_ptr<SequenceReader> reader = MakeSyntheticSequence(Small(2));
  EXPECT_EQ(reader->NumFrames(), 2);
  const PinholeCamera shipped = LoadCamera(test::SourceDir() + "/config/cameras/synthetic.yaml");
  const PinholeCamera cam = SyntheticCamera();
  EXPECT_EQ(cam.options().fx, shipped.options().fx);
  EXPECT_EQ(cam.options().fy, shipped.options().fy);
  EXPECT_EQ(cam.options().cx, shipped.options().cx);
  EXPECT_EQ(cam.options().cy, shipped.options().cy);
  EXPECT_EQ(cam.width(), shipped.width());
  EXPECT_EQ(cam.height(), shipped.height());
  EXPECT_EQ(cam.depth_scale(), shipped.depth_scale());
  EXPECT_FALSE(cam.HasDistortion());

  SyntheticOptions bad = Small(10);
  bad.black_frames = {"12"};
  try {
    SyntheticSequence seq(bad);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic.black_frames"), std::string::npos) << e.what();
  }
  SyntheticSequence seq(Small(2));
  RgbdFrame f;
  EXPECT_THROW(seq.RenderFrame(2, &f), InvalidInput);
}

}  // namespace
}  // namespace mmvo
