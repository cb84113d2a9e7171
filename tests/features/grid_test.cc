// The homogeneous-distribution grid (grid.h): caps per cell, the relative threshold, per-octave
// budgets, and its effect through FeatureExtractor on an image whose texture is all in one corner.
#include "mmvo/features/grid.h"

#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "features/synthetic_views.h"
#include "mmvo/features/extractor.h"

namespace mmvo {
namespace {

const cv::Size kSize(640, 480);

cv::KeyPoint At(float x, float y, float response, int octave = 0) {
  return cv::KeyPoint({x, y}, 31.f, -1.f, response, octave);
}

TEST(GridSelection, CapsDenseCellsAndAppliesTheRelativeThreshold) {
  GridOptions o;
  o.relative_threshold = 0.5;
  // Cell (0, 0) holds 6 candidates, 1.0 .. 0.3; cells (10, 10) .. (13, 10) one each.
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 6; ++i) kps.push_back(At(1.f + i, 2.f, 1.f - 0.14f * i));
  for (int i = 0; i < 4; ++i) kps.push_back(At(105.f + 10 * i, 105.f, 0.01f));
  // Budget 6 over 5 occupied cells, share 2: cap = ceil(2 * 6 / 5) = 3.
  std::vector<cv::KeyPoint> all = kps;
  const GridSelection s = SelectOnGrid(kSize, 6, o, &kps);
  ASSERT_EQ(s.levels.size(), 1u);
  EXPECT_EQ(s.levels[0].occupied_cells, 5);
  EXPECT_EQ(s.levels[0].cap, 3);
  ASSERT_EQ(kps.size(), 6u);
  // Rank by rank: the five cell bests first (strongest first), then the dense cell's second.
  EXPECT_FLOAT_EQ(kps[0].response, 1.f);
  for (int i = 1; i < 5; ++i) EXPECT_FLOAT_EQ(kps[i].response, 0.01f) << i;
  EXPECT_FLOAT_EQ(kps[5].response, 0.86f);
  // Budget 20 for 10 candidates counts as 10: cap ceil(2 * 10 / 5) = 4, and the relative threshold
  // 0.5 leaves 1.0, 0.86, 0.72, 0.58 in the dense cell.
  const GridSelection big = SelectOnGrid(kSize, 20, o, &all);
  EXPECT_EQ(big.levels[0].cap, 4);
  EXPECT_EQ(all.size(), 8u);
  // relative_threshold 0.9 drops the second (0.86 < 0.9); the budget is then not filled.
  o.relative_threshold = 0.9;
  std::vector<cv::KeyPoint> again;
  for (int i = 0; i < 6; ++i) again.push_back(At(1.f + i, 2.f, 1.f - 0.14f * i));
  SelectOnGrid(kSize, 5, o, &again);
  EXPECT_EQ(again.size(), 1u);
  // max_per_cell bounds the share.
  o = GridOptions{};
  o.max_per_cell = 1;
  std::vector<cv::KeyPoint> capped;
  for (int i = 0; i < 6; ++i) capped.push_back(At(1.f + i, 2.f, 1.f));
  EXPECT_EQ(SelectOnGrid(kSize, 10, o, &capped).levels[0].cap, 1);
  EXPECT_EQ(capped.size(), 1u);
  EXPECT_EQ(capped[0].pt.x, 1.f);  // ties keep the detector's order
}

TEST(GridSelection, SplitsTheBudgetByOctave) {
  // 30 candidates at octave 0, 10 at octave 2, all at distinct cells: budget 8 -> 6 + 2.
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 30; ++i) kps.push_back(At(5.f + 20 * i, 100.f, 1.f + i, 0));
  for (int i = 0; i < 10; ++i) kps.push_back(At(5.f + 20 * i, 300.f, 100.f + i, 2));
  const GridSelection s = SelectOnGrid(kSize, 8, GridOptions{}, &kps);
  ASSERT_EQ(s.levels.size(), 2u);
  EXPECT_EQ(s.levels[0].octave, 0);
  EXPECT_EQ(s.levels[0].budget, 6);
  EXPECT_EQ(s.levels[1].octave, 2);
  EXPECT_EQ(s.levels[1].budget, 2);
  ASSERT_EQ(kps.size(), 8u);
  int coarse = 0;
  for (const auto& k : kps) coarse += k.octave == 2;
  EXPECT_EQ(coarse, 2);  // the stronger coarse responses do not take the fine octave's share
}

TEST(GridSelection, CellOfClampsToTheImage) {
  const GridOptions o;
  EXPECT_EQ(GridCell({0.f, 0.f}, kSize, o), 0);
  EXPECT_EQ(GridCell({639.9f, 479.9f}, kSize, o), 64 * 48 - 1);
  EXPECT_EQ(GridCell({15.f, 25.f}, kSize, o), 2 * 64 + 1);
  EXPECT_EQ(GridCell({-3.f, 900.f}, kSize, o), 47 * 64);
}

// All texture in the top-left 200 x 150 px corner, the rest flat.
cv::Mat CornerTextured() {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(110));
  test::MakeTexturedImage(7)(cv::Rect(0, 0, 200, 150)).copyTo(img(cv::Rect(0, 0, 200, 150)));
  return img;
}

class GridOnDetector : public ::testing::TestWithParam<std::string> {};

TEST_P(GridOnDetector, NoCellExceedsItsShareAndTextureIsCovered) {
  const cv::Mat img = CornerTextured();
  FeatureOptions o;
  o.detectors = {GetParam()};
  const GridOptions& grid = o.grid;
  // What the extractor will do, replayed to know each octave's cap.
  auto detector = CreateDetector(GetParam(), o);
  std::vector<cv::KeyPoint> candidates;
  const FrameImages images(img, 1.2, 8);
  detector->Detect(images, static_cast<int>(std::ceil(grid.candidate_factor * 500)), &candidates);
  std::vector<cv::KeyPoint> replay = candidates;
  const GridSelection selection = SelectOnGrid(img.size(), 500, grid, &replay);
  std::map<int, int> cap;
  for (const GridLevel& l : selection.levels) cap[l.octave] = l.cap;

  const PointFeatures f = FeatureExtractor(o).Extract(img).points[0];
  std::map<std::pair<int, int>, int> per_cell;  // (octave, cell) -> count
  std::set<int> cells;
  for (const cv::KeyPoint& k : f.keypoints) {
    ++per_cell[{k.octave, GridCell(k.pt, img.size(), grid)}];
    cells.insert(GridCell(k.pt, img.size(), grid));
  }
  int worst = 0, worst_cap = 0;
  for (const auto& [key, n] : per_cell) {
    ASSERT_TRUE(cap.count(key.first)) << "octave " << key.first;
    EXPECT_LE(n, cap.at(key.first)) << "octave " << key.first << " cell " << key.second;
    if (n > worst) worst = n, worst_cap = cap.at(key.first);
  }
  // Cells with texture: those that contain any candidate of the detector at octave 0.
  std::set<int> textured;
  for (const cv::KeyPoint& k : candidates) textured.insert(GridCell(k.pt, img.size(), grid));
  std::printf("%s: %zu keypoints in %zu cells (%zu with candidates); fullest cell %d (cap %d)\n", GetParam().c_str(),
              f.keypoints.size(), cells.size(), textured.size(), worst, worst_cap);
  // The corner spans 20 x 15 = 300 cells; the features cover most cells that had candidates.
  EXPECT_GE(cells.size(), 0.6 * textured.size());
  for (const cv::KeyPoint& k : f.keypoints) {
    EXPECT_LT(k.pt.x, 215.f);
    EXPECT_LT(k.pt.y, 165.f);
  }
  // Without the grid the same budget piles up more per cell.
  o.grid.enabled = false;
  const PointFeatures plain = FeatureExtractor(o).Extract(img).points[0];
  std::map<std::pair<int, int>, int> plain_cell;
  int plain_worst = 0;
  for (const cv::KeyPoint& k : plain.keypoints) {
    plain_worst = std::max(plain_worst, ++plain_cell[{k.octave, GridCell(k.pt, img.size(), grid)}]);
  }
  std::printf("%s without grid: fullest cell %d\n", GetParam().c_str(), plain_worst);
  EXPECT_GE(plain_worst, worst);
}

INSTANTIATE_TEST_SUITE_P(Detectors, GridOnDetector, ::testing::Values("orb", "gftt", "censure"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace mmvo
