#include "mmvo/synth/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

SensorOptions NoNoise() {
  SensorOptions o;
  o.noise = false;
  return o;
}

TEST(SensorModel, DepthWithoutNoiseIsExactToTheQuantisation) {
  const SensorModel model(NoNoise(), 5000.0);
  cv::Mat depth(48, 64, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) depth.at<float>(v, u) = 0.31f + 0.0017f * (v * 64 + u);
  }
  const cv::Mat raw = model.Depth(depth, 1);
  ASSERT_EQ(raw.type(), CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const double z = depth.at<float>(v, u);
      const uint16_t r = raw.at<uint16_t>(v, u);
      if (z > 6.0) {
        EXPECT_EQ(r, 0) << z;
      } else {
        EXPECT_LE(std::fabs(r / 5000.0 - z), 0.5 / 5000.0 + 1e-7) << z;
      }
    }
  }
}

TEST(SensorModel, OutOfRangeDepthIsMissing) {
  SensorOptions o;
  o.depth_dropout = 0.0;
  const SensorModel model(o, 1000.0);
  for (float z : {0.1f, 0.29f, 6.01f, 9.0f}) {
    const cv::Mat raw = model.Depth(cv::Mat(8, 8, CV_32FC1, cv::Scalar(z)), 3);
    EXPECT_EQ(cv::countNonZero(raw), 0) << z;
  }
  EXPECT_EQ(cv::countNonZero(model.Depth(cv::Mat(8, 8, CV_32FC1, cv::Scalar(2.0f)), 3)), 64);
}

TEST(SensorModel, DepthNoiseFollowsSigmaOfZ) {
  SensorOptions o;
  o.depth_dropout = 0.0;
  const SensorModel model(o, 5000.0);
  for (double z : {0.8, 1.5, 3.0, 4.5, 5.8}) {
    const cv::Mat raw = model.Depth(cv::Mat(200, 200, CV_32FC1, cv::Scalar(z)), 11);
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < raw.rows * raw.cols; ++i) {
      const double e = raw.at<uint16_t>(i) / 5000.0 - z;
      sum += e;
      sum2 += e * e;
    }
    const double n = raw.total(), mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
    const double want = o.DepthSigma(z);
    std::cout << "z " << z << " m: sigma " << sigma * 1000 << " mm (model " << want * 1000 << " mm)\n";
    EXPECT_NEAR(sigma, want, 0.2 * want);
    EXPECT_LT(std::fabs(mean), 0.05 * want + 1e-4);
  }
  EXPECT_NEAR(o.DepthSigma(0.4), 0.0012, 1e-12);
  EXPECT_NEAR(o.DepthSigma(3.4), 0.0012 + 0.0019 * 9.0, 1e-12);
}

TEST(SensorModel, DropoutAndEdgeHoles) {
  SensorOptions o;
  o.depth_dropout = 0.05;
  o.depth_edge_hole_px = 0;
  const SensorModel drop(o, 5000.0);
  const cv::Mat raw = drop.Depth(cv::Mat(300, 300, CV_32FC1, cv::Scalar(2.0f)), 5);
  EXPECT_NEAR(1.0 - cv::countNonZero(raw) / 90000.0, 0.05, 0.005);

  o.depth_dropout = 0.0;
  o.depth_edge_hole_px = 2;
  const SensorModel edges(o, 5000.0);
  cv::Mat step(20, 40, CV_32FC1, cv::Scalar(1.0f));
  step.colRange(20, 40).setTo(2.0f);  // background on the right
  const cv::Mat holes = edges.Depth(step, 5);
  cv::Mat flipped;
  cv::flip(step, flipped, 1);  // background on the left: the band goes left from u = 19
  const cv::Mat holes_left = edges.Depth(flipped, 5);
  EXPECT_EQ(holes_left.at<uint16_t>(3, 18), 0);
  EXPECT_EQ(holes_left.at<uint16_t>(3, 19), 0);
  EXPECT_GT(holes_left.at<uint16_t>(3, 17), 0);
  EXPECT_GT(holes_left.at<uint16_t>(3, 20), 0);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) {
      // A 2 px band on the far side of the jump (u = 20, 21) loses depth; the rest keeps it.
      const bool hole = holes.at<uint16_t>(v, u) == 0;
      EXPECT_EQ(hole, u == 20 || u == 21) << "u=" << u << " v=" << v;
    }
  }
}

TEST(SensorModel, ColourNoiseAndGain) {
  SensorOptions o;
  o.color_sigma = 3.0;
  const SensorModel model(o, 5000.0);
  const cv::Mat clean(200, 200, CV_32FC3, cv::Scalar(0.4f, 0.5f, 0.6f));
  const cv::Mat noisy = model.Color(clean, 1.0, 9);
  ASSERT_EQ(noisy.type(), CV_8UC3);
  cv::Scalar mean, stddev;
  cv::meanStdDev(noisy, mean, stddev);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean[c], 255.0 * (0.4 + 0.1 * c), 0.2);
    EXPECT_NEAR(stddev[c], 3.0, 0.3);
  }
  const cv::Mat bright = SensorModel(NoNoise(), 5000.0).Color(clean, 1.8, 9);
  EXPECT_EQ(bright.at<cv::Vec3b>(0, 0), cv::Vec3b(184, 230, 255));  // 0.6 * 1.8 saturates
}

TEST(SensorModel, SameSeedSameImageOtherSeedOtherNoise) {
  const SensorModel model(SensorOptions{}, 5000.0);
  const cv::Mat depth(60, 80, CV_32FC1, cv::Scalar(2.5f));
  const cv::Mat color(60, 80, CV_32FC3, cv::Scalar(0.3f, 0.3f, 0.3f));
  EXPECT_EQ(cv::norm(model.Depth(depth, 4), model.Depth(depth, 4), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(model.Color(color, 1.0, 4), model.Color(color, 1.0, 4), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(model.Depth(depth, 4), model.Depth(depth, 5), cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(model.Color(color, 1.0, 4), model.Color(color, 1.0, 5), cv::NORM_L1), 0.0);
}

TEST(SensorModel, InvalidOptionsNameTheKey) {
  SensorOptions o;
  o.max_range_m = 0.2;
  try {
    o.Validate();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.max_range_m"), std::string::npos) << e.what();
  }
  o = SensorOptions{};
  o.depth_dropout = 1.5;
  try {
    SensorModel model(o, 5000.0);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("depth_dropout"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SensorModel(SensorOptions{}, 5000.0).Depth(cv::Mat(4, 4, CV_16UC1), 1), InvalidInput);
}

}  // namespace
}  // namespace mmvo
