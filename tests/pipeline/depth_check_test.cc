// A run's depth: whether any frame had usable depth, and why none had.
#include "pipeline/depth_check.h"

#include <gtest/gtest.h>

namespace mmvo {
namespace {

RgbdFrame Depth(uint16_t raw, double scale = 5000.0) {
  RgbdFrame f;
  f.depth_raw = cv::Mat(48, 64, CV_16UC1, cv::Scalar(raw));
  f.depth_scale = scale;
  return f;
}

TEST(DepthCheck, GoodDepthHasNoProblem) {
  DepthCheck c;
  c.Add(Depth(0));
  c.Add(Depth(7500));  // 1.5 m
  EXPECT_EQ(c.valid_frames(), 1);
  EXPECT_EQ(c.Problem(), "");
}

TEST(DepthCheck, AllZeroOrSaturatedSaysSo) {
  DepthCheck zero;
  for (int k = 0; k < 3; ++k) zero.Add(Depth(0));
  EXPECT_NE(zero.Problem().find("no frame has usable depth (3 depth images): 100% of the pixels are 0"),
            std::string::npos)
      << zero.Problem();
  DepthCheck saturated;
  saturated.Add(Depth(65535));
  EXPECT_NE(saturated.Problem().find("100% saturated (65535)"), std::string::npos) << saturated.Problem();
}

TEST(DepthCheck, AnAbsurdDepthScaleIsNamed) {
  DepthCheck c;
  c.Add(Depth(7500, 1e-3));  // 7.5 million metres
  EXPECT_NE(c.Problem().find("the camera's depth_scale is likely wrong"), std::string::npos) << c.Problem();
}

TEST(DepthCheck, FramesWithoutDepthSaySo) {
  DepthCheck c;
  c.Add(RgbdFrame());
  EXPECT_NE(c.Problem().find("none of the 1 frames has a depth image"), std::string::npos) << c.Problem();
}

}  // namespace
}  // namespace mmvo
