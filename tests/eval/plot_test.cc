#include "mmvo/eval/plot.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/test_support.h"
#include "eval/eval_test_util.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

EvaluationResult Loop() {
  Trajectory gt, est;
  for (int k = 0; k < 120; ++k) {
    const double a = k * 0.05;
    gt.push_back({k / 30.0, test::Se3(test::RotZ(a * 57.3), Vec3(std::cos(a), 0.5 * std::sin(a), 0.02 * a))});
    est.push_back({k / 30.0, test::Trans(std::cos(a) + 0.01 * std::sin(7 * a), 0.5 * std::sin(a), 0.0)});
  }
  EstimateTrajectory e = SingleOrigin(est);
  e.origins = {{0, 0, 70}, {1, 70, 120}};
  EvalOptions o;
  o.rpe_delta = "10f";
  return EvaluateTrajectory(gt, e, o);
}

TEST(Plot, WritesAPngOfTheExpectedSize) {
  const std::string path = test::MakeTempDir("plot") + "/eval.png";
  WriteEvaluationPlot(path, Loop());
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1200);
  EXPECT_EQ(img.rows, 600);
  EXPECT_EQ(img.channels(), 3);
  // White background with something drawn in both halves.
  EXPECT_EQ(img.at<cv::Vec3b>(2, 2), cv::Vec3b(255, 255, 255));
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gray(cv::Rect(0, 0, 600, 600)) < 128), 500);
  EXPECT_GT(cv::countNonZero(gray(cv::Rect(600, 0, 600, 600)) < 200), 500);
}

TEST(Plot, UnwritablePathNamesThePath) {
  const std::string path = test::MakeTempDir("plot") + "/no/such/folder/eval.png";
  try {
    WriteEvaluationPlot(path, Loop());
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Plot, CustomSizeAndTitle) {
  PlotOptions o;
  o.width_px = 800;
  o.height_px = 400;
  o.title = "fr1/xyz";
  const cv::Mat img = RenderEvaluationPlot(Loop(), o);
  EXPECT_EQ(img.size(), cv::Size(800, 400));
  o.width_px = 100;
  EXPECT_THROW(RenderEvaluationPlot(Loop(), o), InvalidInput);
}

}  // namespace
}  // namespace mmvo
