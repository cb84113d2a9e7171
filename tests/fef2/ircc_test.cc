#include "mmvo/fef2/ircc.h"

#include <gtest/gtest.h>

#include "fef2/test_frames.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::Kl;
using test::Kp;
using test::Lines;
using test::Points;

TEST(IrccBaselines, ShortestQuarterOfTheFramesSegmentsNeverBecomeBaselines) {
  FrameFeatures f;  // lengths: set 0 = 10, 50, 30, 80; set 1 = 20, 70, 40, 60
  f.lines.push_back(Lines({Kl(0, 0, 10, 0), Kl(0, 10, 50, 10), Kl(0, 20, 30, 20), Kl(0, 30, 80, 30)}));
  f.lines.push_back(Lines({Kl(0, 40, 0, 60), Kl(0, 50, 70, 50), Kl(0, 60, 40, 60), Kl(0, 70, 60, 70)}));
  const auto b = SelectBaselines(f, 0.25);
  // 8 segments: the 2 shortest (10 in set 0, 20 in set 1) are dropped, across sets.
  const std::vector<std::pair<int, int>> expected{{0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}};
  EXPECT_EQ(b, expected);
  EXPECT_EQ(SelectBaselines(f, 0.0).size(), 8u);
}

TEST(IrccBaselines, DropCountRoundsDownAndTiesGoByOrder) {
  FrameFeatures f;  // 5 segments: 25 % is 1.25 -> only the shortest one is dropped
  f.lines.push_back(Lines({Kl(0, 0, 40, 0), Kl(0, 1, 10, 1), Kl(0, 2, 20, 2), Kl(0, 3, 30, 3), Kl(0, 4, 50, 4)}));
  const std::vector<std::pair<int, int>> five{{0, 0}, {0, 2}, {0, 3}, {0, 4}};
  EXPECT_EQ(SelectBaselines(f, 0.25), five);
  FrameFeatures t;  // three equal shortest segments, half dropped (2 of 4): the first two
  t.lines.push_back(Lines({Kl(0, 0, 10, 0), Kl(0, 1, 10, 1), Kl(0, 2, 50, 2), Kl(0, 3, 10, 3)}));
  const std::vector<std::pair<int, int>> ties{{0, 2}, {0, 3}};
  EXPECT_EQ(SelectBaselines(t, 0.5), ties);
}

// Segment (100, 100) -> (200, 100) with region width 10: along [-5, 105], across [-5, 5].
TEST(IrccRegion, ExactBoundariesOfTheRectangle) {
  const cv::Point2f a(100, 100), b(200, 100);
  const float w = 10.f;
  EXPECT_TRUE(InClusterRegion(a, b, w, {150, 100}));
  EXPECT_TRUE(InClusterRegion(a, b, w, {95, 100}));  // half the width before the start
  EXPECT_FALSE(InClusterRegion(a, b, w, {94.9f, 100}));
  EXPECT_TRUE(InClusterRegion(a, b, w, {205, 100}));  // half the width beyond the end
  EXPECT_FALSE(InClusterRegion(a, b, w, {205.1f, 100}));
  EXPECT_TRUE(InClusterRegion(a, b, w, {150, 105}));  // half the width across
  EXPECT_TRUE(InClusterRegion(a, b, w, {150, 95}));
  EXPECT_FALSE(InClusterRegion(a, b, w, {150, 105.1f}));
  EXPECT_FALSE(InClusterRegion(a, b, w, {150, 94.9f}));
  EXPECT_TRUE(InClusterRegion(a, b, w, {95, 95}));  // corners
  EXPECT_TRUE(InClusterRegion(a, b, w, {205, 105}));
  EXPECT_FALSE(InClusterRegion(a, b, w, {205.1f, 105.1f}));
  EXPECT_TRUE(InClusterRegion(b, a, w, {95, 100}));  // direction does not matter
}

TEST(IrccRegion, DiagonalSegment) {
  // (0, 0) -> (30, 40): length 50, direction (0.6, 0.8), normal (-0.8, 0.6); width 10.
  const cv::Point2f a(0, 0), b(30, 40);
  auto at = [](double along, double across) {
    return cv::Point2f(static_cast<float>(0.6 * along - 0.8 * across), static_cast<float>(0.8 * along + 0.6 * across));
  };
  EXPECT_TRUE(InClusterRegion(a, b, 10.f, at(-4.99, 4.99)));
  EXPECT_TRUE(InClusterRegion(a, b, 10.f, at(54.99, -4.99)));
  EXPECT_FALSE(InClusterRegion(a, b, 10.f, at(-5.01, 0)));
  EXPECT_FALSE(InClusterRegion(a, b, 10.f, at(55.01, 0)));
  EXPECT_FALSE(InClusterRegion(a, b, 10.f, at(25, 5.01)));
  EXPECT_FALSE(InClusterRegion(a, b, 10.f, at(25, -5.01)));
}

TEST(IrccClusters, RegionIsFiveTimesTheDetectedWidthAndPointsMayShareClusters) {
  FrameFeatures f;
  f.lines.push_back(Lines({Kl(100, 100, 200, 100), Kl(150, 50, 150, 150)}, 2.f));  // regions 10 px wide
  f.points.push_back(Points("orb", {Kp(150, 102), Kp(120, 104.9f), Kp(150, 60), Kp(300, 300), Kp(120, 105.2f)}));
  f.points.push_back(Points("gftt", {Kp(205, 100), Kp(150, 44.9f)}));
  const LineClusters c = BuildLineClusters(f, Fef2Options{});
  ASSERT_EQ(c.clusters.size(), 2u);
  EXPECT_FLOAT_EQ(c.clusters[0].region_width_px, 10.f);
  ASSERT_EQ(c.clusters[0].members.size(), 3u);  // (150, 102), (120, 104.9), gftt (205, 100)
  EXPECT_EQ(c.clusters[0].NumMembers(), 4);
  ASSERT_EQ(c.clusters[1].members.size(), 2u);            // (150, 102), (150, 60)
  EXPECT_EQ(c.of_point[0][0], (std::vector<int>{0, 1}));  // at the crossing: both clusters
  EXPECT_EQ(c.of_point[0][1], (std::vector<int>{0}));
  EXPECT_EQ(c.of_point[0][2], (std::vector<int>{1}));
  EXPECT_TRUE(c.of_point[0][3].empty());
  EXPECT_TRUE(c.of_point[0][4].empty());
  EXPECT_EQ(c.of_point[1][0], (std::vector<int>{0}));
  EXPECT_TRUE(c.of_point[1][1].empty());
  EXPECT_EQ(c.of_line[0], (std::vector<int>{0, 1}));
}

TEST(IrccClusters, MissingWidthsAreInvalidInputNamingTheLineSet) {
  FrameFeatures f;
  f.lines.push_back(Lines({Kl(0, 0, 10, 0), Kl(0, 5, 20, 5)}));
  f.lines[0].widths_px.pop_back();
  try {
    BuildLineClusters(f, Fef2Options{});
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'lsd'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 widths_px for 2 keylines"), std::string::npos) << e.what();
  }
}

// Source: one baseline with 3 points (4 members). Target: the same shifted by 50 px down, and a
// second cluster at y = 300; t4 lies outside both.
class Correspondence : public ::testing::Test {
 protected:
  void SetUp() override {
    source_.lines.push_back(Lines({Kl(100, 100, 200, 100)}));
    source_.points.push_back(Points("orb", {Kp(110, 100), Kp(130, 100), Kp(150, 100), Kp(170, 101)}));
    target_.lines.push_back(Lines({Kl(100, 150, 200, 150), Kl(100, 300, 200, 300)}));
    target_.points.push_back(
        Points("orb", {Kp(110, 150), Kp(130, 150), Kp(150, 150), Kp(150, 300), Kp(400, 400), Kp(170, 151)}));
  }
  std::vector<int> Run(std::vector<FeatureMatch> points, std::vector<FeatureMatch> lines,
                       const Fef2Options& o = Fef2Options{}) {
    matches_.points = {std::move(points)};
    matches_.lines = {std::move(lines)};
    sc_ = BuildLineClusters(source_, o);
    tc_ = BuildLineClusters(target_, o);
    return CorrespondClusters(sc_, tc_, matches_, o);
  }
  FrameFeatures source_, target_;
  FrameMatches matches_;
  LineClusters sc_, tc_;
};

TEST_F(Correspondence, MoreThanHalfOfTheMembersMatchedIntoOneCluster) {
  // 3 of 5 members (4 points + baseline) into target cluster 0: 60 % > 50 %.
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 2}, {3, 4}}, {}), (std::vector<int>{0}));
  EXPECT_EQ(sc_.clusters[0].NumMembers(), 5);
}

TEST_F(Correspondence, ExactlyHalfIsNotEnough) {
  source_.points[0].keypoints.pop_back();                                // 3 points + baseline = 4 members
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 4}}, {}), (std::vector<int>{-1}));  // 2 / 4
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 2}}, {}), (std::vector<int>{0}));   // 3 / 4
  Fef2Options o;
  o.cluster_match_share = 0.4;
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 4}}, {}, o), (std::vector<int>{0}));  // 2 / 4 > 40 %
}

TEST_F(Correspondence, TheBaselineCountsThroughTheLineMatches) {
  source_.points[0].keypoints.pop_back();                                     // 4 members
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 4}}, {{0, 0}}), (std::vector<int>{0}));  // 2 points + baseline: 3 / 4
  EXPECT_EQ(Run({{0, 0}, {2, 4}}, {{0, 0}}), (std::vector<int>{-1}));         // 1 point + baseline: 2 / 4
  // The baseline matched into the other cluster does not help cluster 0.
  EXPECT_EQ(Run({{0, 0}, {1, 1}, {2, 4}}, {{0, 1}}), (std::vector<int>{-1}));
}

TEST_F(Correspondence, MembersPointingIntoAnotherClusterAreOutliers) {
  // p0..p2 and the baseline into cluster 0, p3 into cluster 1 (t3 at y = 300).
  const std::vector<int> corr = Run({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {{0, 0}});
  ASSERT_EQ(corr, (std::vector<int>{0}));
  const auto v = JudgeMatches(sc_, tc_, corr, matches_);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], (std::vector<IrccVerdict>{IrccVerdict::kAgree, IrccVerdict::kAgree, IrccVerdict::kAgree,
                                            IrccVerdict::kDisagree}));
  const Fef2Options o;
  EXPECT_DOUBLE_EQ(IrccScore(v[0][0], 3.5, o), 3.5);
  EXPECT_DOUBLE_EQ(IrccScore(v[0][3], 3.5, o), -3.5);
  EXPECT_DOUBLE_EQ(IrccScore(IrccVerdict::kNoVerdict, 3.5, o), 0.0);
}

TEST_F(Correspondence, NoVerdictOutsideClustersOrWithoutCorrespondence) {
  source_.points[0].keypoints.push_back(Kp(400, 30));  // p4: outside every source cluster
  // Cluster has no correspondence (2 / 5): nobody in it is judged.
  std::vector<int> corr = Run({{0, 0}, {1, 3}, {4, 2}}, {});
  ASSERT_EQ(corr, (std::vector<int>{-1}));
  auto v = JudgeMatches(sc_, tc_, corr, matches_);
  for (IrccVerdict x : v[0]) EXPECT_EQ(x, IrccVerdict::kNoVerdict);
  // With a correspondence, p4 (outside) is still not judged, whatever its target.
  corr = Run({{0, 0}, {1, 1}, {2, 2}, {4, 3}}, {{0, 0}});
  ASSERT_EQ(corr, (std::vector<int>{0}));
  v = JudgeMatches(sc_, tc_, corr, matches_);
  EXPECT_EQ(v[0][3], IrccVerdict::kNoVerdict);
  Fef2Options o;
  o.outside_cluster_score = 0.25;
  EXPECT_DOUBLE_EQ(IrccScore(v[0][3], 3.5, o), 0.25);
}

TEST_F(Correspondence, EachMemberCountsOncePerTargetCluster) {
  source_.points[0].keypoints.pop_back();  // 4 members
  // p0 has two matches, both into target cluster 0: one vote. With p1: 2 / 4, not more than half.
  EXPECT_EQ(Run({{0, 0}, {0, 2}, {1, 1}}, {}), (std::vector<int>{-1}));
}

TEST(IrccVerdicts, APointInSeveralClustersNeedsOneToAgree) {
  // Source: parallel baselines at y = 100 and y = 106 (regions 10 wide overlap in 101..105); s at
  // (180, 103) belongs to both. Target: the lines at y = 200 and y = 300, s' only near the second.
  FrameFeatures source, target;
  source.lines.push_back(Lines({Kl(100, 100, 200, 100), Kl(100, 106, 200, 106)}));
  source.points.push_back(
      Points("orb", {Kp(120, 100), Kp(140, 100), Kp(160, 99), Kp(120, 107), Kp(140, 108), Kp(160, 108), Kp(180, 103)}));
  target.lines.push_back(Lines({Kl(100, 200, 200, 200), Kl(100, 300, 200, 300)}));
  target.points.push_back(Points(
      "orb", {Kp(120, 200), Kp(140, 200), Kp(160, 199), Kp(120, 301), Kp(140, 302), Kp(160, 302), Kp(180, 300)}));
  const Fef2Options o;
  const LineClusters sc = BuildLineClusters(source, o), tc = BuildLineClusters(target, o);
  ASSERT_EQ(sc.of_point[0][6], (std::vector<int>{0, 1}));
  ASSERT_EQ(tc.of_point[0][6], (std::vector<int>{1}));
  FrameMatches m;
  m.points.resize(1);
  for (int i = 0; i < 7; ++i) m.points[0].push_back({i, i, 0.f});
  m.lines = {{{0, 0, 0.f}, {1, 1, 0.f}}};
  const std::vector<int> corr = CorrespondClusters(sc, tc, m, o);
  ASSERT_EQ(corr, (std::vector<int>{0, 1}));  // 4 / 5 and 5 / 5
  const auto v = JudgeMatches(sc, tc, corr, m);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(v[0][i], IrccVerdict::kAgree) << i;  // s agrees through cluster 1
  // s matched to a target point outside every target cluster: it agrees with neither -> outlier.
  target.points[0].keypoints[0] = Kp(120, 250);
  m.points[0][6].target = 0;
  const LineClusters tc2 = BuildLineClusters(target, o);
  const auto v2 = JudgeMatches(sc, tc2, corr, m);
  EXPECT_EQ(v2[0][6], IrccVerdict::kDisagree);
}

TEST_F(Correspondence, OutOfRangeMatchIsInvalidInput) { EXPECT_THROW(Run({{0, 17}}, {}), InvalidInput); }

}  // namespace
}  // namespace mmvo
