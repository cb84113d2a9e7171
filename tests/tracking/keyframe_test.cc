// Back-projection of keyframe features with depth: line segments (3D endpoints for CME's line term)
// on a plane, across a depth step and on an occluding edge.
#include "tracking/keyframe.h"

#include <gtest/gtest.h>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

// 640 x 480 depth: `left_m` for x < edge_x, `right_m` from edge_x on (TUM scale 5000 / m).
RgbdFrame StepFrame(double left_m, double right_m, int edge_x) {
  RgbdFrame f;
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(128));
  f.depth_raw = cv::Mat(480, 640, CV_16UC1);
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      f.depth_raw.at<uint16_t>(y, x) = static_cast<uint16_t>((x < edge_x ? left_m : right_m) * 5000.0);
  f.depth_scale = 5000.0;
  return f;
}

FrameFeatures OneLine(float x0, float y0, float x1, float y1) {
  FrameFeatures f;
  LineFeatures l;
  l.detector = "lsd";
  cv::line_descriptor::KeyLine k;
  k.startPointX = x0;
  k.startPointY = y0;
  k.endPointX = x1;
  k.endPointY = y1;
  l.keylines.push_back(k);
  l.widths_px.push_back(2.f);
  f.lines.push_back(l);
  return f;
}

Segment3 Only(const FrameFeatures& f, const RgbdFrame& frame) {
  int valid = -1;
  const auto out = BackProjectLines(f, frame, PinholeCamera(), DepthOptions{}, &valid);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].size(), 1u);
  EXPECT_EQ(valid, out[0][0].valid ? 1 : 0);
  return out[0][0];
}

TEST(BackProjectLines, SegmentOnAPlaneLiesOnItsViewingRays) {
  const RgbdFrame frame = StepFrame(2.0, 2.0, 640);
  const Segment3 s = Only(OneLine(100, 100, 400, 300), frame);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.start.z(), 2.0, 1e-3);
  EXPECT_NEAR(s.end.z(), 2.0, 1e-3);
  // Outermost samples sit at t = 1/18 and 17/18 of the segment (9 samples at bin centres).
  const PinholeCamera cam;
  Vec2 a, b;
  ASSERT_TRUE(cam.Project(s.start, &a));
  ASSERT_TRUE(cam.Project(s.end, &b));
  EXPECT_NEAR(a.x(), 100 + 300.0 / 18, 0.6);
  EXPECT_NEAR(a.y(), 100 + 200.0 / 18, 0.6);
  EXPECT_NEAR(b.x(), 100 + 300.0 * 17 / 18, 0.6);
  EXPECT_NEAR(b.y(), 100 + 200.0 * 17 / 18, 0.6);
}

TEST(BackProjectLines, SegmentAcrossADepthStepIsNotOneLine) {
  const RgbdFrame frame = StepFrame(1.0, 3.0, 320);
  EXPECT_FALSE(Only(OneLine(200, 240, 440, 240), frame).valid);
}

TEST(BackProjectLines, OccludingEdgeTakesTheNearerSide) {
  // A vertical segment exactly on the step: the 3x3 test rejects the on-edge depth, the 2 px side
  // lookups see 1 m and 3 m, the edge belongs to the 1 m surface.
  const RgbdFrame frame = StepFrame(1.0, 3.0, 320);
  const Segment3 s = Only(OneLine(320, 100, 320, 380), frame);
  ASSERT_TRUE(s.valid);
  EXPECT_NEAR(s.start.z(), 1.0, 1e-3);
  EXPECT_NEAR(s.end.z(), 1.0, 1e-3);
}

TEST(BackProjectLines, TooFewSamplesWithDepthOrNoDepthImage) {
  RgbdFrame frame = StepFrame(2.0, 2.0, 640);
  // Depth only on the first fifth of the segment's span.
  frame.depth_raw.colRange(160, 640).setTo(0);
  EXPECT_FALSE(Only(OneLine(100, 240, 400, 240), frame).valid);
  frame.depth_raw = cv::Mat();
  int valid = -1;
  const auto out = BackProjectLines(OneLine(100, 240, 400, 240), frame, PinholeCamera(), DepthOptions{}, &valid);
  EXPECT_EQ(valid, 0);
}

TEST(DepthOptions, LineSampleCountsAreChecked) {
  DepthOptions o;
  o.line_min_samples = 12;
  try {
    o.Validate();
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.depth.line_min_samples"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
