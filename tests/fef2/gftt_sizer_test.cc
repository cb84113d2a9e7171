// FEF²'s GFTT size approximation as an extraction step: sizes from the oFAST keypoints around each
// GFTT keypoint become the pyramid level rBRIEF describes it at, fallbacks are flagged, and the
// extractor keeps keypoints, flags and descriptors in step.
#include "mmvo/fef2/gftt_sizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "fef2/test_frames.h"
#include "mmvo/features/frame_images.h"

namespace mmvo {
namespace {

using test::Kp;
using test::Points;

cv::Mat Texture(int w, int h) {
  cv::Mat img(h, w, CV_8UC1);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<uint8_t>(y, x) = static_cast<uint8_t>(u(rng));
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  return img;
}

Fef2Options Options640() {
  return Fef2Options{};  // 32 x 24 cells of 20 px on 640 x 480
}

TEST(GfttSizer, CellSizeBecomesThePyramidLevelAndFallbacksAreFlagged) {
  const cv::Mat gray = Texture(640, 480);
  const OrbOptions orb;  // scale 1.2, 8 levels, patch 31, edge 19
  const FrameImages images(gray, orb.scale_factor, orb.levels);
  GfttSizer sizer(Options640(), orb);
  // oFAST in cell (10, 10) = [200, 220) x [200, 220): sizes 31*1.2^2 and 31*1.2^4 -> mean 55.0 px.
  const float s2 = static_cast<float>(31 * std::pow(1.2, 2)), s4 = static_cast<float>(31 * std::pow(1.2, 4));
  std::vector<PointFeatures> sets{Points("orb", {Kp(205, 205, 1, s2), Kp(215, 215, 1, s4)}),
                                  Points("gftt", {Kp(210, 210), Kp(500, 400)})};
  sets[1].keypoints[0].octave = 0;
  sets[1].keypoints[1].octave = 0;
  sizer.AssignSizes(images, &sets);
  const auto& g = sets[1];
  ASSERT_EQ(g.size_fallback.size(), 2u);
  // mean 55.0 px = 31 * 1.2^3.15 -> level 3, reported with that level's patch size.
  EXPECT_EQ(g.keypoints[0].octave, 3);
  EXPECT_NEAR(g.keypoints[0].size, 31 * std::pow(1.2, 3), 1e-3);
  EXPECT_EQ(g.size_fallback[0], 0);
  EXPECT_LT(g.keypoints[0].angle, 0.f);  // moved to another level: to be re-oriented there
  // Far from every oFAST keypoint, no previous frame: the default size (31 px -> level 0), flagged.
  EXPECT_EQ(g.keypoints[1].octave, 0);
  EXPECT_EQ(g.size_fallback[1], 1);

  // Next frame without oFAST near the GFTT keypoint: the previous frame's oFAST mean (55 px).
  std::vector<PointFeatures> next{Points("orb", {Kp(600, 50, 1, s4)}), Points("gftt", {Kp(100, 400)})};
  sizer.AssignSizes(images, &next);
  EXPECT_EQ(next[1].keypoints[0].octave, 3);
  EXPECT_EQ(next[1].size_fallback[0], 1);
}

TEST(GfttSizer, LevelIsLoweredUntilTheKeypointCanBeDescribed) {
  const cv::Mat gray = Texture(640, 480);
  const OrbOptions orb;
  const FrameImages images(gray, orb.scale_factor, orb.levels);
  GfttSizer sizer(Options640(), orb);
  // At level 7 (scale 3.58) a point 60 px from the border is 16.8 level px inside: < 19 + 1.
  const float big = static_cast<float>(31 * std::pow(1.2, 7));
  const int octave = sizer.OctaveFor(big, cv::Point2f(60, 240), images);
  EXPECT_LT(octave, 7);
  EXPECT_TRUE(images.InsideLevel(cv::Point2f(60, 240), octave, orb.edge_threshold + 1));
  EXPECT_FALSE(images.InsideLevel(cv::Point2f(60, 240), octave + 1, orb.edge_threshold + 1));
  EXPECT_EQ(sizer.OctaveFor(big, cv::Point2f(320, 240), images), 7);
}

TEST(GfttSizer, ExtractorKeepsFlagsAndDescriptorsInStep) {
  FeatureOptions fo;
  fo.detectors = {"orb", "gftt"};
  FeatureExtractor extractor(fo);
  GfttSizer sizer(Options640(), fo.orb);
  const cv::Mat gray = Texture(640, 480);
  std::map<std::string, double> ms;
  const FrameFeatures f = extractor.Extract(gray, &ms, &sizer);
  ASSERT_EQ(f.points.size(), 2u);
  const PointFeatures& g = f.points[1];
  ASSERT_GT(g.keypoints.size(), 100u);
  EXPECT_EQ(g.size_fallback.size(), g.keypoints.size());
  EXPECT_EQ(g.descriptors.rows, static_cast<int>(g.keypoints.size()));
  EXPECT_TRUE(f.points[0].size_fallback.empty());
  EXPECT_TRUE(ms.count("sizes"));
  int above_level0 = 0;
  for (const auto& k : g.keypoints) {
    EXPECT_GE(k.angle, 0.f);
    above_level0 += k.octave > 0 ? 1 : 0;
  }
  EXPECT_GT(above_level0, 0) << "oFAST finds features above level 0 on this texture";
}

}  // namespace
}  // namespace mmvo
