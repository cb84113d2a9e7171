#include "mmvo/fef2/iacc.h"

#include <gtest/gtest.h>

#include "fef2/test_frames.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::Kp;
using test::Points;

// 640 x 480 with the default 32 x 24 grid: 20 px cells.
TEST(ScoringGrid, CellsOfTwentyPixelsClampedAtTheBorder) {
  const ScoringGrid g(640, 480, 32, 24);
  EXPECT_EQ(g.Cell({0.f, 0.f}), 0);
  EXPECT_EQ(g.Cell({19.99f, 19.99f}), 0);
  EXPECT_EQ(g.Cell({20.f, 0.f}), 1);
  EXPECT_EQ(g.Cell({0.f, 20.f}), 32);
  EXPECT_EQ(g.Cell({639.9f, 479.9f}), 32 * 24 - 1);
  EXPECT_EQ(g.Cell({700.f, 500.f}), 32 * 24 - 1);  // outside the image -> border cell
  EXPECT_EQ(g.Cell({-3.f, -1.f}), 0);
  EXPECT_THROW(ScoringGrid(0, 480, 32, 24), InvalidInput);
}

TEST(Iacc, DetectorWeightsFromOptionsAndUnknownNameIsConfigError) {
  Fef2Options o;
  EXPECT_DOUBLE_EQ(DetectorWeight(o, "orb"), 4.0);
  EXPECT_DOUBLE_EQ(DetectorWeight(o, "censure"), 2.0);
  EXPECT_DOUBLE_EQ(DetectorWeight(o, "gftt"), 1.0);
  try {
    DetectorWeight(o, "sift");
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.scoring.fef2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'sift'"), std::string::npos) << e.what();
  }
}

TEST(Iacc, ResponsesNormalisedWithinEachCollectionByItsMaximum) {
  // Same ranks, responses five orders of magnitude apart: the same normalised values.
  const auto a = NormalisedResponses({Kp(0, 0, 10.f), Kp(0, 0, 5.f), Kp(0, 0, 2.5f)});
  const auto b = NormalisedResponses({Kp(0, 0, 1e-4f), Kp(0, 0, 5e-5f), Kp(0, 0, 2.5e-5f)});
  ASSERT_EQ(a.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 1e-6);
  EXPECT_NEAR(a[0], 1.0, 1e-12);
  EXPECT_NEAR(a[1], 0.5, 1e-12);
  EXPECT_NEAR(a[2], 0.25, 1e-12);
  // Signed (CenSurE polarity): by magnitude.
  const auto c = NormalisedResponses({Kp(0, 0, -8.f), Kp(0, 0, 2.f)});
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 0.25, 1e-12);
  // A detector that does not rank: everyone 1.
  const auto z = NormalisedResponses({Kp(0, 0, 0.f), Kp(0, 0, 0.f)});
  EXPECT_EQ(z, (std::vector<double>{1.0, 1.0}));
}

// Cell 0 holds oFAST (r~ 0.25, 0.5), CenSurE (0.5) and GFTT (1.0); cell (15, 15) one oFAST (1.0).
FrameFeatures HandFrame() {
  FrameFeatures f;
  f.points.push_back(Points("orb", {Kp(5, 5, 2.f), Kp(15, 15, 4.f), Kp(305, 305, 8.f)}));
  f.points.push_back(Points("censure", {Kp(10, 10, -3.f), Kp(500, 400, 6.f)}));
  f.points.push_back(Points("gftt", {Kp(12, 3, 0.7f)}));
  return f;
}

TEST(Iacc, HandComputedCellScore) {
  const Fef2Options o;
  const auto s = ComputeIaccScores(HandFrame(), 640, 480, o);
  ASSERT_EQ(s.size(), 3u);
  // S_c0 = 4 * mean(0.25, 0.5) * 2 + 2 * 0.5 * 1 + 1 * 1.0 * 1 = 3 + 1 + 1 = 5.
  EXPECT_NEAR(s[0][0], 5.0, 1e-9);
  EXPECT_NEAR(s[0][1], 5.0, 1e-9);
  EXPECT_NEAR(s[1][0], 5.0, 1e-9);
  EXPECT_NEAR(s[2][0], 5.0, 1e-9);
  // Single-detector cells: 4 * 1.0 and 2 * 1.0.
  EXPECT_NEAR(s[0][2], 4.0, 1e-9);
  EXPECT_NEAR(s[1][1], 2.0, 1e-9);
  EXPECT_GT(s[0][0], s[0][2]);  // three detectors agree > the strongest feature alone
}

TEST(Iacc, ThreeDetectorCellBeatsOneDetectorCellWithTheSameCount) {
  FrameFeatures f;  // cell 0: one feature of each detector; cell 1: three oFAST; equal responses
  f.points.push_back(Points("orb", {Kp(5, 5), Kp(25, 5), Kp(26, 6), Kp(27, 7)}));
  f.points.push_back(Points("censure", {Kp(6, 6)}));
  f.points.push_back(Points("gftt", {Kp(7, 7)}));
  Fef2Options o;
  o.weight_orb = o.weight_censure = o.weight_gftt = 1.0;  // only the count and mix differ
  auto s = ComputeIaccScores(f, 640, 480, o);
  EXPECT_NEAR(s[0][0], 3.0, 1e-9);
  EXPECT_NEAR(s[0][1], 3.0, 1e-9);
  // With the thesis's weights the mix matters: cell 0 = 4 + 2 + 1 = 7 < cell 1 = 12 (three oFAST);
  // and a cell with one oFAST (4) is below cell 0.
  s = ComputeIaccScores(f, 640, 480, Fef2Options{});
  EXPECT_NEAR(s[0][0], 7.0, 1e-9);
  EXPECT_NEAR(s[0][1], 12.0, 1e-9);
  FrameFeatures one;
  one.points.push_back(Points("orb", {Kp(5, 5)}));
  EXPECT_NEAR(ComputeIaccScores(one, 640, 480, Fef2Options{})[0][0], 4.0, 1e-9);
}

TEST(Iacc, UnknownDetectorInFrameThrows) {
  FrameFeatures f;
  f.points.push_back(Points("brisk", {Kp(5, 5)}));
  EXPECT_THROW(ComputeIaccScores(f, 640, 480, Fef2Options{}), ConfigError);
}

// ---- GFTT size approximation ------------------------------------------------------------------

class GfttSize : public ::testing::Test {
 protected:
  // Cell (2, 2) = [40, 60) x [40, 60): sizes 10 and 20; cell (4, 2): size 30 (1 feature).
  std::vector<cv::KeyPoint> orb_{Kp(45, 45, 1, 10), Kp(50, 50, 1, 20), Kp(85, 45, 1, 30)};
  Fef2Options o_;
  void SetUp() override { o_.size_min_orb = 2; }
};

TEST_F(GfttSize, FromTheCellsOfastMean) {
  const GfttSizes r = ApproximateGfttSizes(orb_, {Kp(55, 55)}, 640, 480, o_, GfttSizePrior{});
  ASSERT_EQ(r.sizes_px.size(), 1u);
  EXPECT_NEAR(r.sizes_px[0], 15.0, 1e-5);
  EXPECT_EQ(r.sources[0], SizeSource::kCell);
  EXPECT_FALSE(r.not_for_mapping[0]);
  EXPECT_TRUE(r.next.valid);
  EXPECT_NEAR(r.next.mean_size_px, 20.0, 1e-9);  // (10 + 20 + 30) / 3 for the next frame
}

TEST_F(GfttSize, FromTheEightNeighboursWhenTheCellHasTooFewAndFlagged) {
  // Cell (3, 2) holds no oFAST; neighbours (2, 2) and (4, 2) pool 10, 20, 30.
  const GfttSizes r = ApproximateGfttSizes(orb_, {Kp(65, 45)}, 640, 480, o_, GfttSizePrior{});
  EXPECT_NEAR(r.sizes_px[0], 20.0, 1e-5);
  EXPECT_EQ(r.sources[0], SizeSource::kNeighbours);
  EXPECT_TRUE(r.not_for_mapping[0]);
  // Cell (4, 2) holds one oFAST (< size_min_orb 2) and its neighbours (columns 3..5) none: the
  // cell's own single feature is not pooled with the neighbours -> previous frame.
  const GfttSizes r2 = ApproximateGfttSizes(orb_, {Kp(86, 46)}, 640, 480, o_, GfttSizePrior{true, 12.0});
  EXPECT_NEAR(r2.sizes_px[0], 12.0, 1e-5);
  EXPECT_EQ(r2.sources[0], SizeSource::kPreviousFrame);
}

TEST_F(GfttSize, FromThePreviousFrameWhenNeitherAndFlagged) {
  const GfttSizes r = ApproximateGfttSizes(orb_, {Kp(300, 300)}, 640, 480, o_, GfttSizePrior{true, 12.0});
  EXPECT_NEAR(r.sizes_px[0], 12.0, 1e-5);
  EXPECT_EQ(r.sources[0], SizeSource::kPreviousFrame);
  EXPECT_TRUE(r.not_for_mapping[0]);
  EXPECT_NEAR(r.next.mean_size_px, 20.0, 1e-9);  // this frame's mean replaces the prior
  // No prior either: the configured default.
  const GfttSizes d = ApproximateGfttSizes(orb_, {Kp(300, 300)}, 640, 480, o_, GfttSizePrior{});
  EXPECT_NEAR(d.sizes_px[0], 31.0, 1e-5);
  EXPECT_EQ(d.sources[0], SizeSource::kDefault);
  EXPECT_TRUE(d.not_for_mapping[0]);
}

TEST_F(GfttSize, FrameWithoutOfastKeepsThePrior) {
  const GfttSizes r = ApproximateGfttSizes({}, {Kp(55, 55)}, 640, 480, o_, GfttSizePrior{true, 9.0});
  EXPECT_NEAR(r.sizes_px[0], 9.0, 1e-5);
  EXPECT_TRUE(r.next.valid);
  EXPECT_NEAR(r.next.mean_size_px, 9.0, 1e-12);
}

}  // namespace
}  // namespace mmvo
